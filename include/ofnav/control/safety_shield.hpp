// The deterministic safety shield of Neural-OFMPC (paper eq. 13-14).
//
// A candidate command u is forward-simulated at constant command over `horizon_steps` control
// periods (exact arcs) against the obstacles predicted at constant velocity and the distance
// field. It is accepted only if
//   - v_min <= v <= v_max and |omega| <= omega_max,
//   - at every predicted step, every present obstacle is at least d_safe(v) away (eq. 5), and
//   - the robot disc stays at least static_margin_m clear of static obstacles.
// Otherwise the caller falls back to the OFMPC command, which keeps its own stop overrides.
#pragma once

#include <span>

#include "ofnav/control/ofmpc.hpp"

namespace ofnav {

struct ShieldParams {
  int horizon_steps = 3;         ///< the short horizon of OFMPC's imminent check (paper §IV-B)
  double static_margin_m = 0.0;  ///< extra clearance from static obstacles [m]

  void validate() const;
};

struct ShieldContext {
  const DistanceField& field;
  UnicycleLimits limits{};
  double robot_radius_m = 0.12;
  double dt = 0.05;
  OfmpcParams ofmpc{};  ///< t_r and a_emg of d_safe (eq. 5)
};

/// True when the shield accepts `command` from `pose` (see above).
bool shieldAccepts(const UnicycleCommand& command, const Pose2& pose,
                   std::span<const ObstacleState> obstacles, const ShieldContext& context,
                   const ShieldParams& params);

}  // namespace ofnav
