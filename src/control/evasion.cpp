#include "ofnav/control/evasion.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ofnav {

namespace {

/// How far beyond the robot's disc a static check measures exactly [m]: a bound this much larger
/// than needed lets the next few steps (0.05 m each at 1 m/s) go without a check.
constexpr double kTraceReach = 0.3;

int wholeSteps(double seconds, double dt) {
  return std::max(1, static_cast<int>(std::lround(seconds / dt)));
}

/// Pure pursuit to the path point `lookahead` beyond progress s, at speed v at most, slowed so
/// that the curvature is reachable within omega_max (OFMPC's step 1 without its turn in place).
UnicycleCommand pursue(const Pose2& pose, double s, double v, const EvasionContext& c) {
  const Vec2 target = c.path.pointAt(s + c.lookahead_m);
  const double dx = target.x() - pose.x, dy = target.y() - pose.y;
  const double dist = std::hypot(dx, dy);
  if (dist < 1e-9) return {0.0, 0.0};
  const double alpha = std::remainder(std::atan2(dy, dx) - pose.yaw, 2.0 * M_PI);
  const double curvature = 2.0 * std::sin(alpha) / dist;
  double speed = v;
  if (std::abs(curvature) * speed > c.limits.omega_max) {
    speed = c.limits.omega_max / std::abs(curvature);
  }
  // Facing away (|alpha| > 90 deg): turn on the spot first.
  if (std::cos(alpha) < 0.0) return {0.0, std::copysign(c.limits.omega_max, alpha)};
  return {speed, speed * curvature};
}

}  // namespace

void EvasionParams::validate() const {
  validateTable(*this, "evasion");
  if (hold_s > horizon_s) {
    throw std::invalid_argument("evasion.hold_s = " + std::to_string(hold_s) +
                                " is longer than horizon_s = " + std::to_string(horizon_s));
  }
}

void TurnParams::validate() const {
  validateTable(*this, "evasion");
}

int bestManeuver(std::span<const Maneuver> maneuvers, const Pose2& pose, double s,
                 const UnicycleCommand& previous, const ObstaclePrediction& prediction,
                 const EvasionContext& context, ManeuverOutcome& best,
                 std::span<ManeuverOutcome> outcomes) {
  int chosen = -1;
  for (std::size_t i = 0; i < maneuvers.size(); ++i) {
    const ManeuverOutcome o = rollOut(maneuvers[i], pose, s, previous, prediction, context);
    if (i < outcomes.size()) outcomes[i] = o;
    if (betterOutcome(o, best)) {
      best = o;
      chosen = static_cast<int>(i);
    }
  }
  return chosen;
}

int horizonSteps(const EvasionParams& params, double dt) {
  return wholeSteps(params.horizon_s, dt);
}

int holdSteps(const EvasionParams& params, double dt) {
  return wholeSteps(params.hold_s, dt);
}

void TurnRateEstimator::reset() {
  count_ = 0;
  std::fill(filled_.begin(), filled_.end(), -1);
}

void TurnRateEstimator::update(std::span<const ObstacleState> obstacles, double dt, int window) {
  constexpr double kMinSpeed = 0.05;    // [m/s] below it a heading is noise
  constexpr double kMaxStepTurn = 0.5;  // [rad] more in one step is a bounce or a new track
  const std::size_t n = obstacles.size();
  window = std::max(window, 1);
  if (window != window_) {
    window_ = window;
    std::fill(filled_.begin(), filled_.end(), -1);
  }
  if (n > heading_.size()) {
    heading_.resize(n, 0.0);
    filled_.resize(n, -1);
    next_.resize(n, 0);
    rates_.resize(n, 0.0);
  }
  const std::size_t w = static_cast<std::size_t>(window_);
  if (ring_.size() < n * w) ring_.resize(n * w, 0.0);
  for (std::size_t i = count_; i < n; ++i) filled_[i] = -1;  // newly perceived
  count_ = n;
  for (std::size_t i = 0; i < n; ++i) {
    const ObstacleState& o = obstacles[i];
    rates_[i] = 0.0;
    if (!o.present || !(o.velocity.norm() > kMinSpeed)) {
      filled_[i] = -1;  // no heading
      continue;
    }
    const double heading = std::atan2(o.velocity.y(), o.velocity.x());
    const double turn = std::remainder(heading - heading_[i], 2.0 * M_PI);
    heading_[i] = heading;
    if (filled_[i] < 0 || std::abs(turn) > kMaxStepTurn) {
      filled_[i] = 0;  // a heading, the window starts here
      continue;
    }
    // filled_ counts the changes in the window (at most w); the ring keeps the last w.
    if (filled_[i] == 0) next_[i] = 0;
    double* ring = ring_.data() + i * w;
    ring[static_cast<std::size_t>(next_[i])] = turn;
    next_[i] = (next_[i] + 1) % window_;
    filled_[i] = std::min(filled_[i] + 1, window_);
    if (filled_[i] == window_ && window_ >= 2) {
      // Mean turn per step, shrunk towards 0 by one standard error: a turn is predicted to go
      // on only when the window shows it above the noise of the perceived headings.
      double sum = 0.0;
      for (std::size_t k = 0; k < w; ++k) sum += ring[k];
      const double mean = sum / window_;
      double ss = 0.0;
      for (std::size_t k = 0; k < w; ++k) ss += (ring[k] - mean) * (ring[k] - mean);
      const double se = std::sqrt(ss / (window_ - 1) / window_);
      const double shrunk = std::max(0.0, std::abs(mean) - 1.0 * se);
      rates_[i] = std::copysign(shrunk, mean) / dt;
    }
  }
}

void ObstaclePrediction::reserve(std::size_t obstacles, int steps) {
  positions_.reserve(static_cast<std::size_t>(steps + 1) * obstacles);
  radius_.reserve(obstacles);
}

void ObstaclePrediction::predict(std::span<const ObstacleState> obstacles,
                                 const DistanceField& field, double dt, int steps,
                                 const PredictionScope& scope, const TurnPrediction& turns) {
  const double horizon = steps * dt;
  const auto inScope = [&](const ObstacleState& o) {
    return o.present && (o.position - scope.center).norm() - o.radius - scope.reach_m <=
                            o.velocity.norm() * horizon;
  };
  // Which obstacles can come within reach: the rest are left out.
  count_ = 0;
  for (const ObstacleState& o : obstacles) count_ += inScope(o) ? 1 : 0;
  steps_ = steps;
  // Room for every perceived obstacle, so that allocation happens only when more are perceived
  // than ever before, not whenever one more comes within reach.
  reserve(obstacles.size(), steps);
  positions_.resize(static_cast<std::size_t>(steps + 1) * static_cast<std::size_t>(count_));
  radius_.resize(static_cast<std::size_t>(count_));
  const double fade = turns.fade_s > 0.0 ? std::exp(-dt / turns.fade_s) : 0.0;
  int i = 0;
  for (std::size_t j = 0; j < obstacles.size(); ++j) {
    const ObstacleState& o = obstacles[j];
    if (!inScope(o)) continue;
    radius_[static_cast<std::size_t>(i)] = o.radius;
    // p(k) = origin + v (k - k0) dt between turns off walls, as eq. 3 writes it. A perceived
    // turn rotates v by delta each step, delta fading by `fade` per step (the closed form's
    // increments: w fade_s (1 - fade) fade^k), small enough for sin and cos to fourth order.
    Vec2 origin = o.position, v = o.velocity, p = origin;
    int k0 = 0;
    double delta = 0.0;
    if (j < turns.rates.size() && turns.fade_s > 0.0) {
      delta = turns.rates[j] * turns.fade_s * (1.0 - fade);
    }
    const double speed = v.norm();
    // Free flight is certain while the disc is further from the walls than it can travel:
    // checks are needed only once that budget runs out (sphere tracing on the field's O(1)
    // lower bound; the exact distance costs more the further the walls are).
    double budget = field.distanceLowerBound(p, 0.0) - o.radius;
    for (int k = 0; k <= steps; ++k) {
      positions_[static_cast<std::size_t>(k) * static_cast<std::size_t>(count_) +
                 static_cast<std::size_t>(i)] = p;
      if (k == steps) break;
      if (std::abs(delta) > 1e-6) {
        const double d2 = delta * delta;
        const double c = 1.0 - 0.5 * d2 * (1.0 - d2 / 12.0), sn = delta * (1.0 - d2 / 6.0);
        v = Vec2(c * v.x() - sn * v.y(), sn * v.x() + c * v.y());
        delta *= fade;
        origin = p;
        k0 = k;
      }
      Vec2 next = origin + v * ((k + 1 - k0) * dt);
      budget -= speed * dt;
      if (budget < 0.0) {
        if (!field.isClear(next, o.radius)) {
          // The outward normal from the field's slope (central differences, half a cell).
          const double h = 0.5 * field.resolution();
          const Vec2 n(
              field.obstacleDistance(p + Vec2(h, 0)) - field.obstacleDistance(p - Vec2(h, 0)),
              field.obstacleDistance(p + Vec2(0, h)) - field.obstacleDistance(p - Vec2(0, h)));
          const double nn = n.norm();
          const Vec2 normal = nn > 1e-12 ? Vec2(n / nn) : Vec2(0.0, 0.0);
          if (nn > 1e-12 && v.dot(normal) < 0.0) {
            v -= 2.0 * v.dot(normal) * normal;
          } else {
            v = -v;
          }
          next = p + v * dt;
          if (!field.isClear(next, o.radius)) {  // wedged: it stands
            v = Vec2(0.0, 0.0);
            next = p;
          }
          origin = next;
          k0 = k + 1;
        }
        budget = field.distanceLowerBound(next, 0.0) - o.radius;
      }
      p = next;
    }
    ++i;
  }
}

ManeuverOutcome rollOut(const Maneuver& maneuver, const Pose2& pose, double s,
                        const UnicycleCommand& previous, const ObstaclePrediction& prediction,
                        const EvasionContext& c) {
  const EvasionParams& p = c.params;
  const int steps = std::min(horizonSteps(p, c.dt), prediction.steps());
  const int full = holdSteps(p, c.dt);
  const int hold = maneuver.hold_steps > 0 ? maneuver.hold_steps : full;
  const double static_radius = c.robot_radius_m + p.static_margin_m;
  ManeuverOutcome out;
  Pose2 x = pose;
  UnicycleCommand u = previous;
  double s_now = s;
  Vec2 before(x.x, x.y);
  // The static check, sphere-traced: a lower bound on the clearance at the last point checked
  // covers every point within (bound - static_radius) of it (triangle inequality), so the field
  // is read again only when the robot has moved further than that.
  Vec2 checked = before;
  double bound = -1.0;
  double unprojected_m = 0.0;
  for (int k = 1; k <= steps; ++k) {
    UnicycleCommand desired{0.0, 0.0};  // after the hold: brake to rest and stand
    if (k <= hold) {
      desired = maneuver.kind == Maneuver::Kind::Hold ? UnicycleCommand{maneuver.v, maneuver.omega}
                                                      : pursue(x, s_now, maneuver.v, c);
    } else if (maneuver.second && k <= hold + full) {
      desired = {maneuver.v2, maneuver.omega2};
    }
    u = applyLimits(desired, u, c.limits, c.dt);
    if (k == 1) out.first = u;
    x = integrateArc(x, u, c.dt);
    const Vec2 now(x.x, x.y);
    // Progress is needed each step only while pure pursuit steers by it; otherwise once, at
    // the end, over a window as long as the distance driven since.
    unprojected_m += (now - before).norm();
    if (maneuver.kind == Maneuver::Kind::FollowPath && k <= hold && unprojected_m > 0.0) {
      // The robot moves at most v_max dt a step: a window around the last progress suffices.
      s_now = std::max(s_now, c.path.project(now, s_now - 0.2, s_now + 0.5).s);
      unprojected_m = 0.0;
    }
    const double t0 = (k - 1) * c.dt, t1 = k * c.dt;
    if ((now - checked).norm() + static_radius > bound) {
      checked = now;
      bound = c.field.distanceLowerBound(now, static_radius + kTraceReach);
      if (bound < static_radius) {
        out.static_clear = false;
        out.contact_s = std::min(out.contact_s, t1);
        break;
      }
    }
    // Robot and obstacle both move on a straight chord within the step: the relative position
    // is linear in time, so its closest approach on [t0, t1] is exact.
    for (int i = 0; i < prediction.count(); ++i) {
      const Vec2 d0 = before - prediction.at(i, k - 1);
      const Vec2 d1 = now - prediction.at(i, k);
      const Vec2 e = d1 - d0;
      const double ee = e.squaredNorm();
      const double f = ee > 1e-18 ? std::clamp(-d0.dot(e) / ee, 0.0, 1.0) : 0.0;
      const double reach = c.robot_radius_m + prediction.radius(i);
      const double gap = (d0 + f * e).norm() - reach;
      out.min_gap_m = std::min(out.min_gap_m, gap);
      // The first time within `extra` of touching on this step: |d0 + e g| = reach + extra,
      // g in [0, f].
      const auto firstWithin = [&](double extra) {
        const double r = reach + extra;
        const double b = d0.dot(e), cc = d0.squaredNorm() - r * r;
        const double g =
            cc <= 0.0 || ee <= 1e-18 ? 0.0 : (-b - std::sqrt(std::max(0.0, b * b - ee * cc))) / ee;
        return t0 + std::clamp(g, 0.0, f) * c.dt;
      };
      if (gap < p.margin_m) out.contact_s = std::min(out.contact_s, firstWithin(p.margin_m));
      if (gap < 0.0) {
        const double t_hit = firstWithin(0.0);
        if (t_hit < out.hit_s) {
          out.hit_s = t_hit;
          out.hit_moving = std::abs(u.v) > kAtRestSpeedMps;
        }
      }
    }
    if (out.hit_s < std::numeric_limits<double>::infinity()) break;
    before = now;
  }
  if (unprojected_m > 0.0 && out.clear()) {  // progress only ranks clear maneuvers
    s_now = std::max(s_now, c.path.project(before, s_now - 0.2, s_now + unprojected_m + 0.5).s);
  }
  out.progress_m = s_now - s;
  return out;
}

bool betterOutcome(const ManeuverOutcome& a, const ManeuverOutcome& b) {
  if (a.clear() != b.clear()) return a.clear();
  if (a.clear()) {
    if (a.progress_m != b.progress_m) return a.progress_m > b.progress_m;
    return a.min_gap_m > b.min_gap_m;
  }
  if (a.static_clear != b.static_clear) return a.static_clear;
  const bool a_hit = a.hit_s < std::numeric_limits<double>::infinity();
  const bool b_hit = b.hit_s < std::numeric_limits<double>::infinity();
  if (a_hit != b_hit) return !a_hit;
  if (a_hit) {
    // Where no maneuver is clear, standing when the obstacle arrives is the one that keeps the
    // robot passively safe (it does not drive into anything); then as late as possible.
    if (a.hit_moving != b.hit_moving) return !a.hit_moving;
    if (a.hit_s != b.hit_s) return a.hit_s > b.hit_s;
  }
  if (a.contact_s != b.contact_s) return a.contact_s > b.contact_s;
  return a.min_gap_m > b.min_gap_m;
}

Maneuver remainderOf(const Maneuver& m, int elapsed, int hold) {
  const int first = m.hold_steps > 0 ? m.hold_steps : hold;
  Maneuver rest = m;
  if (elapsed < first) {
    rest.hold_steps = first - elapsed;
  } else if (m.second && elapsed < first + hold) {
    rest = {Maneuver::Kind::Hold, m.v2, m.omega2, first + hold - elapsed};
  } else {
    rest = {Maneuver::Kind::Hold, 0.0, 0.0, 1};  // braking: a stop held for a step is the same
  }
  return rest;
}

std::vector<Maneuver> twoSegmentManeuvers(std::span<const Maneuver> escapes) {
  std::vector<Maneuver> out;
  for (const Maneuver& a : escapes) {
    for (const Maneuver& b : escapes) {
      if (b.kind != Maneuver::Kind::Hold || b.second) continue;
      Maneuver m = a;
      m.second = true;
      m.v2 = b.v;
      m.omega2 = b.omega;
      out.push_back(m);
    }
  }
  return out;
}

int escapeManeuvers(const EvasionContext& c, std::span<Maneuver, kMaxManeuvers> out) {
  const int ns = c.params.speed_levels, nt = c.params.turn_levels;
  // Forward speeds evenly across [0, v_max]; a robot that can reverse adds v_min.
  const auto speed = [&](int i) { return c.limits.v_max * i / (ns - 1); };
  int n = 0;
  for (int i = 1; i < ns; ++i) out[n++] = {Maneuver::Kind::FollowPath, speed(i), 0.0};
  const auto turn = [&](int j) {
    return nt == 1 ? 0.0 : c.limits.omega_max * (2.0 * j / (nt - 1) - 1.0);
  };
  if (c.limits.v_min < 0.0) {
    for (int j = 0; j < nt; ++j) out[n++] = {Maneuver::Kind::Hold, c.limits.v_min, turn(j)};
  }
  for (int i = 0; i < ns; ++i) {
    for (int j = 0; j < nt; ++j) out[n++] = {Maneuver::Kind::Hold, speed(i), turn(j)};
  }
  return n;
}

}  // namespace ofnav
