#include "ofnav/control/safety_shield.hpp"

#include <algorithm>
#include <cmath>

#include "ofnav/common/validation.hpp"

namespace ofnav {

void ShieldParams::validate() const {
  validateTable(*this, "shield");
}

bool shieldAccepts(const UnicycleCommand& command, const Pose2& pose,
                   std::span<const ObstacleState> obstacles, const ShieldContext& context,
                   const ShieldParams& params) {
  const UnicycleLimits& l = context.limits;
  // Eq. (14): inside the admissible command set (a small tolerance for the clamps' rounding).
  constexpr double kTol = 1e-9;
  if (!(std::isfinite(command.v) && std::isfinite(command.omega))) return false;
  if (command.v < l.v_min - kTol || command.v > l.v_max + kTol) return false;
  if (std::abs(command.omega) > l.omega_max + kTol) return false;
  // Static clearance over the horizon, then each obstacle along the same arc (rolled out again
  // per obstacle: no buffer, whatever the caller's horizon).
  FixedTurnRollout rollout(pose, command.omega, context.dt);
  for (int k = 1; k <= params.horizon_steps; ++k) {
    if (!context.field.isClear(rollout.step(command.v),
                               context.robot_radius_m + params.static_margin_m)) {
      return false;
    }
  }
  for (const ObstacleState& o : obstacles) {
    if (!o.present) continue;
    const double d_safe = safeDistance(context.robot_radius_m, o.radius, command.v, context.ofmpc);
    // Eq. (13): d_min >= d_safe over the horizon.
    FixedTurnRollout arc(pose, command.omega, context.dt);
    for (int k = 1; k <= params.horizon_steps; ++k) {
      if ((arc.step(command.v) - predictConstantVelocity(o, k * context.dt)).norm() < d_safe) {
        return false;
      }
    }
  }
  if (!params.check_braking) return true;
  // The braking tail: v falls by a_max * dt per step, omega is held; no contact allowed.
  UnicycleCommand u = command;
  const double dv = l.a_max * context.dt;
  for (int k = params.horizon_steps + 1; u.v > 0.0; ++k) {
    u.v = std::max(0.0, u.v - dv);
    const Vec2 r = rollout.step(u.v);
    if (!context.field.isClear(r, context.robot_radius_m + params.static_margin_m)) return false;
    for (const ObstacleState& o : obstacles) {
      if (!o.present) continue;
      if ((r - predictConstantVelocity(o, k * context.dt)).norm() <
          context.robot_radius_m + o.radius) {
        return false;
      }
    }
  }
  return true;
}

PredictedSeparation predictSeparation(const UnicycleCommand& command, const Pose2& pose,
                                      std::span<const ObstacleState> obstacles,
                                      const ShieldContext& context, const ShieldParams& params) {
  PredictedSeparation out;
  FixedTurnRollout rollout(pose, command.omega, context.dt);
  UnicycleCommand u = command;
  const double dv = context.limits.a_max * context.dt;
  const auto gapAt = [&](const Vec2& r, int k, double& gap) {
    for (const ObstacleState& o : obstacles) {
      if (!o.present) continue;
      gap = std::min(gap, (r - predictConstantVelocity(o, k * context.dt)).norm() -
                              context.robot_radius_m - o.radius);
    }
  };
  Vec2 r(pose.x, pose.y);
  int k = 1;
  // The horizon at constant command, then (if checked) the braking tail.
  for (; k <= params.horizon_steps || (params.check_braking && u.v > 0.0); ++k) {
    if (k > params.horizon_steps) u.v = std::max(0.0, u.v - dv);
    r = rollout.step(u.v);
    if (out.static_clear &&
        !context.field.isClear(r, context.robot_radius_m + params.static_margin_m)) {
      out.static_clear = false;
    }
    gapAt(r, k, out.contact_gap_m);
  }
  // Standing at the stop while the obstacles keep their constant velocity (dwell_steps).
  if (u.v != 0.0) return out;  // still moving (or reversing: no braking tail ran)
  for (const int end = k + params.dwell_steps; k < end; ++k) gapAt(r, k, out.standing_gap_m);
  return out;
}

bool shieldAcceptsEvasion(const UnicycleCommand& command, const UnicycleCommand& fallback,
                          const Pose2& pose, std::span<const ObstacleState> obstacles,
                          const ShieldContext& context, const ShieldParams& params) {
  if (!params.allow_evasion) return false;
  const UnicycleLimits& l = context.limits;
  if (!(std::isfinite(command.v) && std::isfinite(command.omega))) return false;
  if (command.v < l.v_min - 1e-9 || command.v > l.v_max + 1e-9 ||
      std::abs(command.omega) > l.omega_max + 1e-9) {
    return false;
  }
  const PredictedSeparation a = predictSeparation(command, pose, obstacles, context, params);
  if (!a.static_clear || !(a.contact_gap_m > 0.0)) return false;
  const PredictedSeparation b = predictSeparation(fallback, pose, obstacles, context, params);
  return a.overallGap() > b.overallGap() + 1e-6;
}

}  // namespace ofnav
