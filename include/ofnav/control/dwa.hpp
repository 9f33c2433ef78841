// The Dynamic Window Approach (Fox, Burgard & Thrun, "The Dynamic Window Approach to Collision
// Avoidance", IEEE Robotics & Automation Magazine 1997), a peer baseline for OFMPC in the same
// harness.
//
// Each step:
//   1. The dynamic window: the (v, omega) reachable within one control period from the previous
//      command under the acceleration limits, intersected with the command limits, sampled on a
//      v_samples x omega_samples grid (both ends included).
//   2. Each sample is held for horizon_s and rolled out on exact arcs every rollout_dt until the
//      robot disc (grown by safety_margin_m) first touches a static obstacle (exact distance field
//      test) or an obstacle disc predicted at constant velocity. It is discarded when it is not
//      admissible in Fox's sense: the robot could not brake to a stop (at a_max) before that
//      contact, v > sqrt(2 a_max dist(v, omega)) with dist the arc length to it, or the contact
//      comes within the first rollout step. A contact beyond the stopping distance does not discard
//      the sample (Fox's rule; discarding every arc that meets a wall within 2.5 s leaves no
//      forward motion in a narrow passage at 20 deg/s).
//   3. The survivors are scored (Fox's G = alpha heading + beta dist + gamma velocity; as in
//      Fox, each term is normalised to [0, 1] over the admissible samples, min to max, so a
//      term that varies little inside the small window still counts):
//        heading   = 1 - |angle between the heading at the end of the rollout and the direction
//                    from there to the path point lookahead_m beyond its projection| / pi
//        clearance = min(smallest gap to any static or dynamic obstacle along the rollout
//                    before the contact, clearance_cap_m) / clearance_cap_m (static gaps from
//                    the field's cheap bilinear clearance: scoring only)
//        velocity  = v / v_max
//      plus (ofnav's addition, weight w_path, default 0.5) 1 - min(distance of the rollout's end
//      from the path, path_scale_m) / path_scale_m, which keeps the robot on the global plan in
//      clutter (the ROS dwa_local_planner's path-distance term plays the same role).
//   4. The best score wins; ties go to the first sample in (v, omega) order. With no admissible
//      sample the robot brakes as hard as the limits allow, holding its turn rate (the arc the
//      previous step's admissibility was checked on).
//   Oscillation (Nav2 DWB's OscillationCritic, applied to the turn rate): once the chosen turn
//      direction has flipped, samples turning back the other way are skipped until the robot
//      has moved oscillation_reset_dist_m or turned oscillation_reset_angle_rad since the flip.
//      Without it the robot, at rest with the path behind it, alternated between turning left
//      and right and never came round (docs/experiments/controller_studies.md).
//   5. Escape (ofnav's addition): when the robot is at rest and no sample that moves is
//      admissible, it turns on the spot at the window's edge toward the nearer heading from
//      which it can drive forward again, until a moving sample wins. Without it the robot stood
//      nose to the wall it had braked at until the run timed out
//      (docs/experiments/controller_studies.md).
// Contact tests use the smaller of safety_margin_m and the gap the robot has now, so a robot
// already inside the margin may keep or widen its gap (otherwise turning on the spot would be
// a "contact in the first step" too).
// Inside goal_tolerance_m of the goal the command is zero.
#pragma once

#include <array>
#include <string_view>
#include <vector>

#include "ofnav/common/parameters.hpp"
#include "ofnav/control/controller.hpp"

namespace ofnav {

struct DwaParams {
  int v_samples = 20;
  int omega_samples = 20;
  double horizon_s = 2.5;
  double rollout_dt = 0.1;
  double lookahead_m = 1.0;
  double clearance_cap_m = 1.0;
  double path_scale_m = 0.5;
  double w_heading = 2.0;
  double w_clearance = 0.2;
  double w_velocity = 1.0;
  double w_path = 0.5;
  double goal_tolerance_m = 0.2;
  /// Admissibility brakes the robot to a stop right at the contact it predicts, so without a
  /// margin it ends touching.
  double safety_margin_m = 0.05;
  double oscillation_reset_dist_m = 0.05;    // DWB's OscillationCritic default
  double oscillation_reset_angle_rad = 0.2;  // DWB's default; at most pi (wrapped)

  /// The parameter table (common/parameters.hpp).
  template <class V>
  void describe(V& v) {
    v.integer({"v_samples", "", 1, 1000, "samples of v across the window"}, v_samples);
    v.integer({"omega_samples", "", 1, 1000, "samples of omega across the window"}, omega_samples);
    v.number({"horizon_s", "s", 1e-3, 100.0, "rollout horizon"}, horizon_s);
    v.number({"rollout_dt", "s", 1e-3, 100.0, "rollout step (at most horizon_s)"}, rollout_dt);
    v.number({"lookahead_m", "m", 0.0, 100.0, "heading target beyond the rollout's projection"},
             lookahead_m);
    v.number({"clearance_cap_m", "m", 1e-3, 100.0, "clearances beyond it score the same"},
             clearance_cap_m);
    v.number({"path_scale_m", "m", 1e-3, 100.0, "scale of the path-distance term"}, path_scale_m);
    v.number({"w_heading", "", 0.0, 1e6, "Fox's alpha: heading term weight"}, w_heading);
    v.number({"w_clearance", "", 0.0, 1e6, "Fox's beta: clearance term weight"}, w_clearance);
    v.number({"w_velocity", "", 0.0, 1e6, "Fox's gamma: velocity term weight"}, w_velocity);
    v.number({"w_path", "", 0.0, 1e6, "ofnav's path-distance term weight"}, w_path);
    v.number({"goal_tolerance_m", "m", 0.0, 100.0, "inside it the command is zero"},
             goal_tolerance_m);
    v.number({"safety_margin_m", "m", 0.0, 10.0, "a contact is within this of the robot disc"},
             safety_margin_m);
    v.number({"oscillation_reset_dist_m", "m", 0.0, 100.0,
              "motion that lifts the oscillation rule's turn lock"},
             oscillation_reset_dist_m);
    v.number({"oscillation_reset_angle_rad", "rad", 0.0, 3.14159265358979323846,
              "turn that lifts the oscillation rule's turn lock"},
             oscillation_reset_angle_rad);
  }
  /// Throws std::invalid_argument naming the field, the value and the allowed range.
  void validate() const;
};

class Dwa final : public Controller {
 public:
  /// `field` must outlive the controller. Throws std::invalid_argument on invalid parameters.
  Dwa(const DistanceField& field, UnicycleLimits limits, double robot_radius, double dt,
      DwaParams params = {});

  std::string_view name() const override { return "dwa"; }

  /// What the last step decided, for tests.
  struct StepInfo {
    int admissible = 0;         ///< samples that survived step 2
    int admissible_moving = 0;  ///< of those, samples with v != 0
    double score = 0.0;         ///< the winner's
    bool escaping = false;      ///< step 5 turned the robot on the spot
    bool turn_locked = false;   ///< the oscillation rule kept the turn direction
    bool at_goal = false;       ///< within goal_tolerance_m: braking to rest
  };
  const StepInfo& lastStep() const { return last_; }

 private:
  void doReset(const ReferencePath& path) override;
  ControlResult doCompute(const ControlInput& input) override;
  /// The command of one step; doCompute() adds the status and the diagnostics.
  UnicycleCommand step(const ControlInput& input);
  /// Step 1: the velocities reachable in one control period, within the limits.
  struct Window {
    double v_lo, v_hi, w_lo, w_hi;
  };
  Window dynamicWindow(const UnicycleCommand& previous) const;
  /// The contact margins of this step (static, returned; per obstacle, in obstacle_margin_).
  double contactMargins(const Vec2& p, const ControlInput& input);
  /// The oscillation rule: is the turn direction still locked after a flip?
  bool turnLocked(const Vec2& p, double yaw);
  /// Steps 2-3: rolls out every sample of the window and keeps the admissible ones, with their
  /// score terms, in candidates_[0, last_.admissible).
  void rolloutSamples(const ControlInput& input, const Window& window, double static_margin,
                      double progress_s, bool turn_locked);
  /// Step 4: the best admissible sample after Fox's normalisation of each term.
  UnicycleCommand bestSample();
  /// Remembers the chosen turn direction for the oscillation rule.
  void recordTurn(const UnicycleCommand& chosen, const Vec2& p, double yaw);
  /// Step 5's direction: +1 (left) or -1 (right).
  int escapeDirection(const Pose2& pose, double static_margin, double progress_s) const;

  const DistanceField& field_;
  UnicycleLimits limits_;
  double robot_radius_;
  double dt_;
  DwaParams params_;
  ReferencePath path_{std::vector<Vec2>{Vec2(0, 0)}};
  PathProgress progress_;
  StepInfo last_;
  std::array<Diagnostic, 4> values_{};  ///< doCompute()'s view of last_
  int escape_turn_ = 0;  ///< step 5's turn direction while it lasts (+1 left, -1 right, 0 none)
  int turn_sign_ = 0;    ///< the last chosen turn direction (+1, -1; 0 before any)
  bool turn_flipped_ = false;     ///< it flipped, and the robot has not moved or turned enough
  Vec2 turn_anchor_{0.0, 0.0};    ///< where it flipped
  double turn_anchor_yaw_ = 0.0;  ///< the heading it flipped at
  struct Candidate {
    UnicycleCommand command{};
    std::array<double, 4> terms{};  ///< heading, clearance, velocity, path
  };
  std::vector<double> obstacle_margin_;  ///< per obstacle: the contact margin this step
  std::vector<Candidate> candidates_;    ///< v_samples x omega_samples, reused every step
};

}  // namespace ofnav
