// The deterministic safety shield of Neural-OFMPC (paper eq. 13-14).
//
// A candidate command u is forward-simulated at constant command over `horizon_steps` control
// periods (exact arcs) against the obstacles predicted at constant velocity and the distance
// field. It is accepted only if
//   - v_min <= v <= v_max and |omega| <= omega_max,
//   - at every predicted step, every present obstacle is at least d_safe(v) away (eq. 5), and
//   - the robot disc stays at least static_margin_m clear of static obstacles, and
//   - (ofnav's addition, `check_braking`) from the end of the horizon the robot can still brake
//     to a stop at a_max, holding omega, without touching a static obstacle or an obstacle disc.
//     The paper's d_safe (eq. 5) gives obstacles a braking distance but static obstacles none;
//     without this, a short horizon accepts speeds from which the fallback cannot stop before
//     a wall (measured: static collisions during training with a 3-step horizon).
// Otherwise the caller falls back to the OFMPC command, which keeps its own stop overrides.
#pragma once

#include <limits>
#include <span>

#include "ofnav/control/ofmpc.hpp"

namespace ofnav {

struct ShieldParams {
  int horizon_steps = 3;
  double static_margin_m = 0.0;
  bool check_braking = true;
  bool allow_evasion = true;
  /// The hybrid expert sets it from ExpertParams::dwell_steps; Neural-OFMPC's shield keeps 0.
  int dwell_steps = 0;

  /// The parameter table (common/parameters.hpp).
  template <class V>
  void describe(V& v) {
    v.integer({"horizon_steps", "steps", 1, 100,
               "the short horizon of OFMPC's imminent check (paper §IV-B)"},
              horizon_steps);
    v.number({"static_margin_m", "m", 0.0, 10.0, "extra clearance from static obstacles"},
             static_margin_m);
    v.flag({"check_braking", "", 0, 1, "also require a collision-free stop after the horizon"},
           check_braking);
    v.flag({"allow_evasion", "", 0, 1, "accept evasive commands that beat the fallback"},
           allow_evasion);
    v.integer({"dwell_steps", "steps", 0, 1000,
               "predictSeparation: steps the robot stands after its braking tail (0: none)"},
              dwell_steps);
  }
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

/// What a command leads to over the shield's horizon and its braking tail.
struct PredictedSeparation {
  bool static_clear = true;  ///< never within static_margin_m of a static obstacle
  /// min over steps and present obstacles of (distance - r_r - r_o): > 0 means no contact
  /// predicted; +inf without obstacles.
  double contact_gap_m = std::numeric_limits<double>::infinity();
  /// The same minimum over the `dwell_steps` after the robot has come to rest at the end of
  /// the braking tail (+inf when not checked, or when the robot is still moving there). A stop
  /// is only a safe place to wait if no obstacle walks into it: by default obstacles do not react
  /// (ObstacleReaction::None), and the prediction assumes they keep their velocity.
  double standing_gap_m = std::numeric_limits<double>::infinity();

  /// The smaller of the two gaps: how close the command, its stop and the wait come.
  double overallGap() const {
    return contact_gap_m < standing_gap_m ? contact_gap_m : standing_gap_m;
  }
};
PredictedSeparation predictSeparation(const UnicycleCommand& command, const Pose2& pose,
                                      std::span<const ObstacleState> obstacles,
                                      const ShieldContext& context, const ShieldParams& params);

/// The evasion rule (ofnav's addition, `ShieldParams::allow_evasion`): when an obstacle is
/// already closing in, every command, stopping included, violates d >= d_safe, and the
/// literal shield would fall back to a stop that the obstacle then walks into. A command that
/// fails the literal check is still accepted when it stays clear of static obstacles, predicts
/// no contact before it stops, and keeps a strictly larger overall gap (contact, then standing
/// for `dwell_steps`) than the fallback command.
bool shieldAcceptsEvasion(const UnicycleCommand& command, const UnicycleCommand& fallback,
                          const Pose2& pose, std::span<const ObstacleState> obstacles,
                          const ShieldContext& context, const ShieldParams& params);

}  // namespace ofnav
