// Optimization-Free Model Predictive Control (paper §IV), deterministic and closed-form.
//
// Each step:
//  1. Nominal command by pure pursuit to a look-ahead point on the reference path. The speed is
//     capped so the pure-pursuit curvature is reachable with |omega| <= omega_max (at 20 deg/s
//     the robot cannot turn tightly at speed), lowered on approach to the goal, and the robot
//     turns in place when the heading error exceeds a threshold.
//  2. Collision prediction: the robot under the nominal command and every obstacle at constant
//     velocity are forward-simulated over the short horizon (steps 1..3) and the long one
//     (steps 1..10). d_min is the minimum predicted separation (eq. 3); a risk is predicted when
//     d_min <= d_safe + delta (eq. 4) with d_safe = r_r + r_o + v t_r + v^2 / (2 a_emg)
//     (eq. 5). The time to closest approach (eq. 6) makes the response time-aware.
//  3. Speed modulation v = alpha(d_min, t_ca) * v_nom (eq. 7), alpha piecewise in [0, 1].
//  4. Stop overrides: an imminent collision on the short horizon, or a blocked corridor (the
//     predicted short-horizon motion comes within the robot radius of a static obstacle), force
//     a full stop. Finally the acceleration limits (eq. 8).
//  5. Braking check (ofnav's addition, `braking_check`): the command of step 4 must leave room
//     to brake. Its braking tail (the command, then the speed falling by a_max dt per step to
//     rest, along its arc) is tested against the static obstacles; if the robot disc would come
//     within static_stop_margin_m of one, the corridor counts as blocked and the robot brakes.
//     The paper's static check covers only the short horizon (0.15 m at 1 m/s) while braking
//     from 1 m/s takes 0.5 m, so without it OFMPC drives into a wall placed across its path
//     (the controller conformance suite's wall case). Each accepted command's tail was
//     clear, so braking is always safe on the next step (the DWA admissibility argument).
#pragma once

#include <array>
#include <limits>
#include <string_view>
#include <vector>

#include "ofnav/common/parameters.hpp"
#include "ofnav/control/controller.hpp"

namespace ofnav {

struct OfmpcParams {
  // --- nominal pure pursuit ---
  double lookahead_m = 0.6;
  double turn_in_place_rad = 1.0472;  // 60 deg
  double heading_gain = 1.5;
  double goal_decel = 0.5;
  double goal_tolerance_m = 0.2;
  // --- prediction and safety (paper §IV-B, §VIII) ---
  int short_horizon_steps = 3;
  int long_horizon_steps = 10;
  double reaction_time_s = 0.2;
  double emergency_decel = 1.0;
  double safe_margin_m = 0.2;
  double guard_zone_m = 0.5;
  // --- the closed-form speed law alpha(d_min, t_ca) of eq. (7) ---
  double alpha_at_risk_edge = 0.5;
  double tca_horizon_s = 3.0;
  double alpha_min_tca = 0.3;
  double static_stop_margin_m = 0.0;
  bool braking_check = true;

  /// The parameter table (common/parameters.hpp).
  template <class V>
  void describe(V& v) {
    v.number({"lookahead_m", "m", 0.05, 10.0, "look-ahead distance along the path"}, lookahead_m);
    v.number({"turn_in_place_rad", "rad", 0.0, 3.1416,
              "heading error above which the robot turns in place (v_nom = 0)"},
             turn_in_place_rad);
    v.number({"heading_gain", "1/s", 0.01, 100.0, "omega = gain * heading error in place"},
             heading_gain);
    v.number({"goal_decel", "m/s^2", 0.01, 100.0, "v_nom <= sqrt(2 goal_decel d_goal)"},
             goal_decel);
    v.number({"goal_tolerance_m", "m", 0.0, 10.0, "inside it the command is zero"},
             goal_tolerance_m);
    v.integer({"short_horizon_steps", "steps", 1, 10,
               "a in {1, 2, 3} of §IV-B: the imminent-collision horizon"},
              short_horizon_steps);
    v.integer({"long_horizon_steps", "steps", 1, 1000,
               "trajectory evaluation horizon (at least short_horizon_steps)"},
              long_horizon_steps);
    v.number({"reaction_time_s", "s", 0.0, 10.0, "t_r of eq. (5)"}, reaction_time_s);
    v.number({"emergency_decel", "m/s^2", 0.01, 100.0, "a_emg of eq. (5) (the robot's a_max)"},
             emergency_decel);
    v.number({"safe_margin_m", "m", 0.0, 10.0, "delta of eq. (4) (paper §VIII)"}, safe_margin_m);
    v.number(
        {"guard_zone_m", "m", 0.0, 10.0, "early-warning zone beyond d_safe + delta (paper §VIII)"},
        guard_zone_m);
    v.number({"alpha_at_risk_edge", "", 0.0, 1.0, "alpha of eq. (7) where the clearance is delta"},
             alpha_at_risk_edge);
    v.number({"tca_horizon_s", "s", 0.0, 100.0, "approaches sooner than this slow further"},
             tca_horizon_s);
    v.number({"alpha_min_tca", "", 0.0, 1.0, "the floor of eq. (7)'s time factor"}, alpha_min_tca);
    v.number({"static_stop_margin_m", "m", 0.0, 10.0,
              "stop when the predicted static clearance < r_r + margin"},
             static_stop_margin_m);
    v.flag({"braking_check", "", 0, 1, "step 5: the command's braking tail must be clear"},
           braking_check);
  }
  /// Throws std::invalid_argument naming the field, the value and the allowed range.
  void validate() const;
};

/// d_safe of eq. (5) [m].
double safeDistance(double robot_radius, double obstacle_radius, double v, const OfmpcParams& p);

/// Time to closest approach of eq. (6) [s], given relative position p_o - p_r and relative
/// velocity v_o - v_r. Returns +inf when the obstacle is not approaching (receding, or moving
/// in parallel with |v_o - v_r| ~ 0, when the distance does not shrink).
double timeToClosestApproach(const Vec2& relative_position, const Vec2& relative_velocity);

/// alpha of eq. (7), in [0, 1]: 0 at clearance <= 0 (clearance = d_min - d_safe), rising
/// linearly to alpha_at_risk_edge at clearance = delta and to 1 at delta + guard; within the
/// guard and risk zones also scaled by the time factor clamp(t_ca / tca_horizon, alpha_min_tca,
/// 1). Non-decreasing in both clearance and t_ca.
double speedScale(double clearance, double t_ca, const OfmpcParams& p);

/// What OFMPC decided at its last step, for traces, tests and the learned residual's features.
struct OfmpcDiagnostics {
  UnicycleCommand nominal{};
  double alpha = 1.0;
  double d_min = std::numeric_limits<double>::infinity();  ///< long horizon, critical obstacle
  double clearance =
      std::numeric_limits<double>::infinity();  ///< d_min - d_safe, critical obstacle
  double t_ca = std::numeric_limits<double>::infinity();
  int critical_obstacle = -1;
  bool imminent = false;          ///< short-horizon collision predicted (stop override)
  bool risk = false;              ///< eq. (4) on the long horizon
  bool blocked = false;           ///< static obstacle on the short horizon (stop override)
  bool turning_in_place = false;  ///< step 1: heading error > turn_in_place_rad, v_nom = 0
  double static_clearance = std::numeric_limits<double>::infinity();  ///< along the prediction
  double progress_s = 0.0;  ///< arc length reached on the reference path
  double goal_distance = std::numeric_limits<double>::infinity();
};

class Ofmpc final : public Controller {
 public:
  /// `field` must outlive the controller. Throws std::invalid_argument on invalid parameters.
  Ofmpc(const DistanceField& field, UnicycleLimits limits, double robot_radius, double dt,
        OfmpcParams params = {});

  std::string_view name() const override { return "ofmpc"; }

  const OfmpcDiagnostics& diagnostics() const { return diag_; }
  const OfmpcParams& params() const { return params_; }

  /// The nominal pure-pursuit command alone (step 1), for the current pose. It also advances
  /// the path progress and sets diagnostics().progress_s, goal_distance and turning_in_place
  /// (compute() calls it first); the other diagnostics are compute()'s.
  UnicycleCommand nominal(const Pose2& pose);

 private:
  void doReset(const ReferencePath& path) override;
  ControlResult doCompute(const ControlInput& input) override;
  /// The command of one step; doCompute() adds the status and the diagnostics.
  UnicycleCommand step(const ControlInput& input);
  bool brakingTailClear(const Pose2& pose, const UnicycleCommand& command) const;
  const DistanceField& field_;
  UnicycleLimits limits_;
  double robot_radius_;
  double dt_;
  OfmpcParams params_;
  ReferencePath path_{std::vector<Vec2>{Vec2(0, 0)}};  ///< a copy: callers may drop theirs
  PathProgress progress_;
  OfmpcDiagnostics diag_;
  std::array<Diagnostic, 10> values_{};  ///< doCompute()'s view of diag_
};

}  // namespace ofnav
