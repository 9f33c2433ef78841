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

namespace {

/// One predicted track's state between steps: p(k) = origin + v (k - k0) dt until the next turn
/// or wall.
struct TrackState {
  Vec2 p, origin, v;
  int k0 = 0;
  double delta = 0.0;   ///< heading change of the next step [rad]
  double budget = 0.0;  ///< how far the disc can go before the walls must be checked [m]
};

/// Where a track first meets a wall: the step, and the state it meets it in.
struct WallMeeting {
  int k = -1;
  Vec2 p, v;
  double delta = 0.0;
};

/// Writes positions k..steps of a track (out[k]) from `t`, the state at step k. The first wall
/// met is written to `meeting` when it is given.
void propagate(TrackState t, int k, int steps, double dt, double fade, double radius,
               const DistanceField& field, Vec2* out, WallMeeting* meeting) {
  const double speed = t.v.norm();
  for (;; ++k) {
    out[k] = t.p;
    if (k == steps) break;
    if (std::abs(t.delta) > 1e-6) {
      // A perceived turn rotates v by delta each step, delta fading by `fade` per step (the
      // closed form's increments: w fade_s (1 - fade) fade^k), small enough for sin and cos
      // to fourth order.
      const double d2 = t.delta * t.delta;
      const double c = 1.0 - 0.5 * d2 * (1.0 - d2 / 12.0), sn = t.delta * (1.0 - d2 / 6.0);
      t.v = Vec2(c * t.v.x() - sn * t.v.y(), sn * t.v.x() + c * t.v.y());
      t.delta *= fade;
      t.origin = t.p;
      t.k0 = k;
    }
    Vec2 next = t.origin + t.v * ((k + 1 - t.k0) * dt);
    t.budget -= speed * dt;
    if (t.budget < 0.0) {
      if (!field.isClear(next, radius)) {
        if (meeting && meeting->k < 0) *meeting = {k, t.p, t.v, t.delta};
        // The outward normal from the field's slope (central differences, half a cell).
        const double h = 0.5 * field.resolution();
        const Vec2 n(
            field.obstacleDistance(t.p + Vec2(h, 0)) - field.obstacleDistance(t.p - Vec2(h, 0)),
            field.obstacleDistance(t.p + Vec2(0, h)) - field.obstacleDistance(t.p - Vec2(0, h)));
        const double nn = n.norm();
        const Vec2 normal = nn > 1e-12 ? Vec2(n / nn) : Vec2(0.0, 0.0);
        if (nn > 1e-12 && t.v.dot(normal) < 0.0) {
          t.v -= 2.0 * t.v.dot(normal) * normal;
        } else {
          t.v = -t.v;
        }
        next = t.p + t.v * dt;
        if (!field.isClear(next, radius)) {  // wedged: it stands
          t.v = Vec2(0.0, 0.0);
          next = t.p;
        }
        t.origin = next;
        t.k0 = k + 1;
      }
      t.budget = field.distanceLowerBound(next, 0.0) - radius;
    }
    t.p = next;
  }
}

}  // namespace

void ObstaclePrediction::reserve(std::size_t obstacles, int steps) {
  const std::size_t tracks = obstacles * static_cast<std::size_t>(1 + kMaxWallBranches);
  positions_.reserve(static_cast<std::size_t>(steps + 1) * tracks);
  scratch_.reserve(static_cast<std::size_t>(steps + 1) * tracks);
  radius_.reserve(tracks);
}

void ObstaclePrediction::predict(std::span<const ObstacleState> obstacles,
                                 const DistanceField& field, double dt, int steps,
                                 const PredictionScope& scope, const TurnPrediction& turns) {
  const double horizon = steps * dt;
  const auto inScope = [&](const ObstacleState& o) {
    return o.present && (o.position - scope.center).norm() - o.radius - scope.reach_m <=
                            o.velocity.norm() * horizon;
  };
  steps_ = steps;
  // Room for every perceived obstacle and its branches, so that allocation happens only when
  // more are perceived than ever before, not whenever one more comes within reach.
  reserve(obstacles.size(), steps);
  const std::size_t per = static_cast<std::size_t>(steps + 1);
  // Tracks are written track-major to scratch_, then laid out step-major.
  scratch_.resize(per * obstacles.size() * static_cast<std::size_t>(1 + kMaxWallBranches));
  radius_.clear();
  const double fade = turns.fade_s > 0.0 ? std::exp(-dt / turns.fade_s) : 0.0;
  std::size_t tracks = 0;
  for (std::size_t j = 0; j < obstacles.size(); ++j) {
    const ObstacleState& o = obstacles[j];
    if (!inScope(o)) continue;
    TrackState t{o.position, o.position, o.velocity, 0, 0.0, 0.0};
    if (j < turns.rates.size() && turns.fade_s > 0.0) {
      t.delta = turns.rates[j] * turns.fade_s * (1.0 - fade);
    }
    // Free flight is certain while the disc is further from the walls than it can travel:
    // checks are needed only once that budget runs out (sphere tracing on the field's O(1)
    // lower bound; the exact distance costs more the further the walls are).
    t.budget = field.distanceLowerBound(o.position, 0.0) - o.radius;
    Vec2* primary = scratch_.data() + tracks * per;
    WallMeeting meeting;
    propagate(t, 0, steps, dt, fade, o.radius, field, primary, &meeting);
    radius_.push_back(o.radius);
    ++tracks;
    if (meeting.k < 0) continue;
    // Which way a disc leaves the first wall it meets is uncertain: the field's normal is a
    // smoothed one, and at a corner or a cell's edge either face may turn it. Each way off
    // that is clear and not the mirror's own (x or y mirrored, the faces of the grid's cells,
    // or straight back) is one more track, the same as the first up to the wall.
    const Vec2 w = meeting.v;
    const Vec2 ways[kMaxWallBranches] = {Vec2(-w.x(), w.y()), Vec2(w.x(), -w.y()), -w};
    const Vec2 mirrored = primary[static_cast<std::size_t>(meeting.k) + 1] - meeting.p;
    for (const Vec2& way : ways) {
      const Vec2 next = meeting.p + way * dt;
      if (!field.isClear(next, o.radius)) continue;
      // The same way as the mirror (within ~10 degrees) adds nothing.
      if ((way * dt - mirrored).norm() <= 0.17 * way.norm() * dt) continue;
      Vec2* alt = scratch_.data() + tracks * per;
      std::copy(primary, primary + meeting.k + 1, alt);
      const TrackState off{.p = next,
                           .origin = next,
                           .v = way,
                           .k0 = meeting.k + 1,
                           .delta = meeting.delta,
                           .budget = field.distanceLowerBound(next, 0.0) - o.radius};
      propagate(off, meeting.k + 1, steps, dt, fade, o.radius, field, alt, nullptr);
      radius_.push_back(o.radius);
      ++tracks;
    }
  }
  count_ = static_cast<int>(tracks);
  positions_.resize(per * tracks);
  for (std::size_t i = 0; i < tracks; ++i) {
    for (std::size_t k = 0; k < per; ++k) positions_[k * tracks + i] = scratch_[i * per + k];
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
