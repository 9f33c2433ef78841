#include "ofnav/control/evasion.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ofnav {

namespace {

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

ManeuverOutcome rollOut(const Maneuver& maneuver, const Pose2& pose, double s,
                        const UnicycleCommand& previous, std::span<const ObstacleState> obstacles,
                        const EvasionContext& c) {
  const EvasionParams& p = c.params;
  const int steps = wholeSteps(p.horizon_s, c.dt);
  const int hold = wholeSteps(p.hold_s, c.dt);
  const double static_radius = c.robot_radius_m + p.static_margin_m;
  ManeuverOutcome out;
  Pose2 x = pose;
  UnicycleCommand u = previous;
  double s_now = s;
  Vec2 before(x.x, x.y);
  for (int k = 1; k <= steps; ++k) {
    UnicycleCommand desired{0.0, 0.0};  // after the hold: brake to rest and stand
    if (k <= hold) {
      desired = maneuver.kind == Maneuver::Kind::Hold ? UnicycleCommand{maneuver.v, maneuver.omega}
                                                      : pursue(x, s_now, maneuver.v, c);
    }
    u = applyLimits(desired, u, c.limits, c.dt);
    if (k == 1) out.first = u;
    x = integrateArc(x, u, c.dt);
    const Vec2 now(x.x, x.y);
    // The robot moves at most v_max dt a step: a window around the last progress suffices.
    s_now = std::max(s_now, c.path.project(now, s_now - 0.2, s_now + 0.5).s);
    const double t0 = (k - 1) * c.dt, t1 = k * c.dt;
    if (!c.field.isClear(now, static_radius)) {
      out.static_clear = false;
      out.contact_s = t1;
      break;
    }
    // Robot and obstacle both move on a straight chord within the step: the relative position
    // is linear in time, so its closest approach on [t0, t1] is exact.
    for (const ObstacleState& o : obstacles) {
      if (!o.present) continue;
      const Vec2 d0 = before - (o.position + o.velocity * t0);
      const Vec2 d1 = now - (o.position + o.velocity * t1);
      const Vec2 e = d1 - d0;
      const double ee = e.squaredNorm();
      const double f = ee > 1e-18 ? std::clamp(-d0.dot(e) / ee, 0.0, 1.0) : 0.0;
      const double reach = c.robot_radius_m + o.radius;
      const double gap = (d0 + f * e).norm() - reach;
      out.min_gap_m = std::min(out.min_gap_m, gap);
      const double margin = p.margin_m;
      if (gap < margin) {
        // The first time within the margin: |d0 + e g| = reach + margin, g in [0, f].
        const double r = reach + margin;
        const double b = d0.dot(e), cc = d0.squaredNorm() - r * r;
        const double g =
            cc <= 0.0 || ee <= 1e-18 ? 0.0 : (-b - std::sqrt(std::max(0.0, b * b - ee * cc))) / ee;
        out.contact_s = std::min(out.contact_s, t0 + std::clamp(g, 0.0, f) * c.dt);
      }
    }
    if (out.contact_s < std::numeric_limits<double>::infinity()) break;
    before = now;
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
  if (a.contact_s != b.contact_s) return a.contact_s > b.contact_s;
  return a.min_gap_m > b.min_gap_m;
}

int escapeManeuvers(const EvasionContext& c, std::span<Maneuver, kMaxManeuvers> out) {
  const int ns = c.params.speed_levels, nt = c.params.turn_levels;
  const auto speed = [&](int i) {
    return c.limits.v_min + (c.limits.v_max - c.limits.v_min) * i / (ns - 1);
  };
  int n = 0;
  for (int i = 0; i < ns; ++i) {
    if (speed(i) > 0.0) out[n++] = {Maneuver::Kind::FollowPath, speed(i), 0.0};
  }
  for (int i = 0; i < ns; ++i) {
    for (int j = 0; j < nt; ++j) {
      const double w = nt == 1 ? 0.0 : c.limits.omega_max * (2.0 * j / (nt - 1) - 1.0);
      out[n++] = {Maneuver::Kind::Hold, speed(i), w};
    }
  }
  return n;
}

}  // namespace ofnav
