// Regulated Pure Pursuit (Macenski, Singh, Martín, Ginés, "Regulated Pure Pursuit for Robot Path
// Tracking", Autonomous Robots 2023; Nav2's nav2_regulated_pure_pursuit_controller), a peer
// baseline for OFMPC in the same harness.
//
// Each step, as Nav2 does it:
//   1. Look-ahead distance L = clamp(|v| * lookahead_time, min, max) (velocity-scaled), or the
//      fixed lookahead_dist; the carrot is the path point L ahead of the robot's progress along
//      the path (Nav2 takes the first plan pose at Euclidean distance >= L; on the smooth
//      paths here the arc-length point differs from it by under a centimetre).
//   2. Rotate to heading: when the carrot lies more than rotate_to_heading_min_angle off the
//      heading, turn in place at rotate_to_heading_angular_vel.
//   3. Otherwise pure pursuit, curvature kappa = 2 y / (x^2 + y^2) to the carrot in the robot
//      frame, at desired_linear_vel regulated by
//        - curvature: v *= r / regulated_linear_scaling_min_radius when the turn radius r is
//          smaller (Nav2's curvature heuristic),
//        - proximity: v *= cost_scaling_gain * d / cost_scaling_dist when the robot disc is
//          closer than cost_scaling_dist to a static obstacle (Nav2 reads the inflated
//          costmap; here the exact distance field),
//        - never below regulated_linear_scaling_min_speed from those two heuristics,
//        - approach: v *= d_goal / approach_velocity_scaling_dist near the goal, not below
//          min_approach_linear_velocity;
//      then omega = v * kappa. With omega_max = 20 deg/s the curvature is often not reachable
//      at that speed; v is lowered to omega_max / |kappa| so the robot still follows the arc
//      (Nav2 leaves this to its velocity smoother).
//   4. Collision check: the command is projected forward for
//      max_allowed_time_to_collision_up_to_carrot (1 s). If the robot disc would touch a static
//      obstacle or (ofnav's addition, `check_dynamic_obstacles`) an obstacle disc predicted at
//      constant velocity, the robot stops (Nav2 reports "collision ahead" and the stack
//      stops it).
//   5. The acceleration limits (eq. 8).
// Defaults are Nav2's, except desired_linear_vel = the paper's v_max (Nav2: 0.5 m/s), the
// velocity-scaled look-ahead on (Nav2: off; the issue asks for the adaptive look-ahead) and
// the rotate-to-heading rate capped at omega_max.
#pragma once

#include <array>
#include <string_view>

#include "ofnav/common/parameters.hpp"
#include "ofnav/control/controller.hpp"

namespace ofnav {

struct RegulatedPurePursuitParams {
  double desired_linear_vel = 1.0;  // Nav2 0.5; the paper's v_max
  double lookahead_dist = 0.6;
  double min_lookahead_dist = 0.3;
  double max_lookahead_dist = 0.9;
  double lookahead_time = 1.5;
  bool use_velocity_scaled_lookahead_dist = true;
  bool use_rotate_to_heading = true;
  double rotate_to_heading_min_angle = 0.785;
  double rotate_to_heading_angular_vel = 1.8;
  bool use_regulated_linear_velocity_scaling = true;
  double regulated_linear_scaling_min_radius = 0.9;
  double regulated_linear_scaling_min_speed = 0.25;
  bool use_cost_regulated_linear_velocity_scaling = true;
  double cost_scaling_dist = 0.6;
  double cost_scaling_gain = 1.0;
  double approach_velocity_scaling_dist = 0.6;
  double min_approach_linear_velocity = 0.05;
  double max_allowed_time_to_collision_up_to_carrot = 1.0;
  bool check_dynamic_obstacles = true;
  double goal_tolerance_m = 0.2;

  /// The parameter table (common/parameters.hpp); the names are Nav2's.
  template <class V>
  void describe(V& v) {
    constexpr double kPi = 3.14159265358979323846;
    v.number({"desired_linear_vel", "m/s", 0.0, 100.0, "cruise speed"}, desired_linear_vel);
    v.number({"lookahead_dist", "m", 1e-3, 100.0, "look-ahead when not velocity-scaled"},
             lookahead_dist);
    v.number({"min_lookahead_dist", "m", 1e-3, 100.0, "velocity-scaled look-ahead's floor"},
             min_lookahead_dist);
    v.number({"max_lookahead_dist", "m", 1e-3, 100.0,
              "velocity-scaled look-ahead's ceiling (at least min_lookahead_dist)"},
             max_lookahead_dist);
    v.number({"lookahead_time", "s", 0.0, 100.0, "look-ahead = |v| * lookahead_time"},
             lookahead_time);
    v.flag({"use_velocity_scaled_lookahead_dist", "", 0, 1, "scale the look-ahead with speed"},
           use_velocity_scaled_lookahead_dist);
    v.flag({"use_rotate_to_heading", "", 0, 1, "turn in place toward a carrot far off heading"},
           use_rotate_to_heading);
    v.number({"rotate_to_heading_min_angle", "rad", 0.0, kPi, "angle that triggers it"},
             rotate_to_heading_min_angle);
    v.number({"rotate_to_heading_angular_vel", "rad/s", 1e-3, 100.0,
              "its turn rate (then capped at omega_max)"},
             rotate_to_heading_angular_vel);
    v.flag({"use_regulated_linear_velocity_scaling", "", 0, 1, "slow down in tight curves"},
           use_regulated_linear_velocity_scaling);
    v.number({"regulated_linear_scaling_min_radius", "m", 0.0, 100.0,
              "curves tighter than this slow the robot"},
             regulated_linear_scaling_min_radius);
    v.number(
        {"regulated_linear_scaling_min_speed", "m/s", 0.0, 100.0, "the regulated speed's floor"},
        regulated_linear_scaling_min_speed);
    v.flag(
        {"use_cost_regulated_linear_velocity_scaling", "", 0, 1, "slow down near static obstacles"},
        use_cost_regulated_linear_velocity_scaling);
    v.number({"cost_scaling_dist", "m", 1e-3, 100.0, "clearance below which it slows"},
             cost_scaling_dist);
    v.number({"cost_scaling_gain", "", 0.0, 100.0, "v scale = gain * clearance / dist"},
             cost_scaling_gain);
    v.number({"approach_velocity_scaling_dist", "m", 0.0, 100.0,
              "remaining path below which it slows for the goal"},
             approach_velocity_scaling_dist);
    v.number({"min_approach_linear_velocity", "m/s", 0.0, 100.0, "the approach speed's floor"},
             min_approach_linear_velocity);
    v.number({"max_allowed_time_to_collision_up_to_carrot", "s", 0.0, 100.0,
              "the collision check's horizon"},
             max_allowed_time_to_collision_up_to_carrot);
    v.flag({"check_dynamic_obstacles", "", 0, 1,
            "ofnav: the collision check also sees predicted obstacles"},
           check_dynamic_obstacles);
    v.number({"goal_tolerance_m", "m", 0.0, 100.0, "inside it the command is zero"},
             goal_tolerance_m);
  }
  /// Throws std::invalid_argument naming the field, the value and the allowed range.
  void validate() const;
};

class RegulatedPurePursuit final : public Controller {
 public:
  /// `field` must outlive the controller. Throws std::invalid_argument on invalid parameters.
  RegulatedPurePursuit(const DistanceField& field, UnicycleLimits limits, double robot_radius,
                       double dt, RegulatedPurePursuitParams params = {});

  std::string_view name() const override { return "rpp"; }

  /// What the last step decided, for tests.
  struct StepInfo {
    double lookahead_m = 0.0;
    Vec2 carrot{0.0, 0.0};
    double curvature = 0.0;
    bool rotating_to_heading = false;
    bool collision_ahead = false;
    bool at_goal = false;  ///< within goal_tolerance_m: braking to rest
  };
  const StepInfo& lastStep() const { return last_; }

 private:
  void doReset(const ReferencePath& path) override;
  ControlResult doCompute(const ControlInput& input) override;
  /// The command of one step; doCompute() adds the status and the diagnostics.
  UnicycleCommand step(const ControlInput& input);
  bool collisionAhead(const ControlInput& input, const UnicycleCommand& u) const;

  const DistanceField& field_;
  UnicycleLimits limits_;
  double robot_radius_;
  double dt_;
  RegulatedPurePursuitParams params_;
  ReferencePath path_{std::vector<Vec2>{Vec2(0, 0)}};
  PathProgress progress_;
  StepInfo last_;
  std::array<Diagnostic, 3> values_{};  ///< doCompute()'s view of last_
};

}  // namespace ofnav
