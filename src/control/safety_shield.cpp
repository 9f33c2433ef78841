#include "ofnav/control/safety_shield.hpp"

#include <cmath>

#include "ofnav/common/validation.hpp"

namespace ofnav {

void ShieldParams::validate() const {
  requireInRange(horizon_steps, 1, 100, "shield", "horizon_steps");
  requireInRange(static_margin_m, 0.0, 10.0, "shield", "static_margin_m");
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
  Pose2 p = pose;
  for (int k = 1; k <= params.horizon_steps; ++k) {
    p = integrateArc(p, command, context.dt);
    const Vec2 r(p.x, p.y);
    if (context.field.obstacleDistance(r) - context.robot_radius_m < params.static_margin_m) {
      return false;
    }
    for (const ObstacleState& o : obstacles) {
      if (!o.present) continue;
      const double d_safe =
          safeDistance(context.robot_radius_m, o.radius, command.v, context.ofmpc);
      // Eq. (13): d_min >= d_safe over the horizon.
      if ((r - predictConstantVelocity(o, k * context.dt)).norm() < d_safe) return false;
    }
  }
  return true;
}

}  // namespace ofnav
