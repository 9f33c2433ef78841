// Escapes: what a robot can do over the next few seconds when standing still is not safe.
//
// Obstacles that do not react to the robot walk into a robot that stops in their way. A stop is
// only safe if nothing is predicted to reach the place where the robot comes to rest. So a
// plan is judged over a horizon long enough for an obstacle to get there (an obstacle at
// 0.5 m/s covers 1.5 m in 3 s), not over the 3 steps of OFMPC's imminent check (paper §IV-B).
//
// A maneuver holds a target for `hold_s` and then brakes to rest and stands until the horizon,
// each control step through the robot's limits (applyLimits, eq. 8) and exact arcs, as the
// episode executes it. The target is a fixed (v, omega), or pure pursuit along the reference
// path at speed v (go on past a crossing). A maneuver is clear when its disc stays
// `static_margin_m` off the static obstacles and `margin_m` off every obstacle disc predicted at
// constant velocity (eq. 3's model), the closest approach taken exactly between steps.
#pragma once

#include <limits>
#include <span>

#include "ofnav/common/parameters.hpp"
#include "ofnav/control/reference_path.hpp"
#include "ofnav/map/distance_field.hpp"
#include "ofnav/world/dynamic_obstacles.hpp"
#include "ofnav/world/unicycle.hpp"

namespace ofnav {

struct EvasionParams {
  double horizon_s = 3.0;
  double hold_s = 1.0;
  double margin_m = 0.05;
  double static_margin_m = 0.02;
  int speed_levels = 3;  ///< target speeds evenly across [v_min, v_max] (and the path's)
  int turn_levels = 5;   ///< target turn rates evenly across [-omega_max, omega_max]

  template <class V>
  void describe(V& v) {
    v.number({"horizon_s", "s", 0.2, 30.0,
              "a plan, its stop included, must stay clear of the predicted obstacles this long"},
             horizon_s);
    v.number({"hold_s", "s", 0.05, 30.0, "an escape holds its target this long, then brakes"},
             hold_s);
    v.number({"margin_m", "m", 0.0, 2.0, "gap kept from every predicted obstacle disc"}, margin_m);
    v.number({"static_margin_m", "m", 0.0, 2.0, "gap kept from static obstacles"}, static_margin_m);
    v.integer({"speed_levels", "", 2, 11, "target speeds of the escapes"}, speed_levels);
    v.integer({"turn_levels", "", 1, 21, "target turn rates of the escapes (odd keeps 0)"},
              turn_levels);
  }
  /// Throws std::invalid_argument naming the field, the value and the allowed range.
  void validate() const;
};

/// What the robot does over the horizon.
struct Maneuver {
  enum class Kind : unsigned char { Hold, FollowPath };
  Kind kind = Kind::Hold;
  double v = 0.0;      ///< target speed [m/s]
  double omega = 0.0;  ///< target turn rate [rad/s] (Hold)
};

/// How a maneuver ends up against the predictions.
struct ManeuverOutcome {
  bool static_clear = true;  ///< the disc stays static_margin_m off the static obstacles
  /// First time an obstacle disc is predicted within margin_m [s]; +inf: none in the horizon.
  double contact_s = std::numeric_limits<double>::infinity();
  /// Smallest predicted gap (distance - r_r - r_o) up to the contact [m]; +inf without obstacles.
  double min_gap_m = std::numeric_limits<double>::infinity();
  double progress_m = 0.0;  ///< arc length gained along the path at the end [m]
  UnicycleCommand first{};  ///< the command of its first step
  bool clear() const {
    return static_clear && contact_s == std::numeric_limits<double>::infinity();
  }
};

/// Everything a rollout needs besides the maneuver and the state.
struct EvasionContext {
  const DistanceField& field;
  const ReferencePath& path;
  UnicycleLimits limits{};
  double robot_radius_m = 0.12;
  double dt = 0.05;
  double lookahead_m = 0.6;  ///< pure pursuit's look-ahead (FollowPath)
  EvasionParams params{};
};

/// Rolls `maneuver` out from `pose` (path progress `s`, command `previous`). No allocation.
ManeuverOutcome rollOut(const Maneuver& maneuver, const Pose2& pose, double s,
                        const UnicycleCommand& previous, std::span<const ObstacleState> obstacles,
                        const EvasionContext& context);

/// True when `a` is the better outcome: clear beats not clear; among clear ones, more progress
/// (then the larger gap); among the others, static clearance, then the later contact, then the
/// larger gap.
bool betterOutcome(const ManeuverOutcome& a, const ManeuverOutcome& b);

/// The escape set: FollowPath at each target speed above 0, then Hold at every (speed, turn)
/// of the lattice (speeds evenly across [v_min, v_max], turns across [-omega_max, omega_max]).
/// Its size is speedLevels - 1 + speedLevels * turnLevels (at most 11 * 22).
inline constexpr int kMaxManeuvers = 10 + 11 * 21;
int escapeManeuvers(const EvasionContext& context, std::span<Maneuver, kMaxManeuvers> out);

}  // namespace ofnav
