// The 15 input features of the Neural-OFMPC residual policy (paper §V-C), computed from what
// OFMPC already knows at a control step (its diagnostics, the robot state, the reference path).
//
// The paper names the feature groups but not their definitions; this is ofnav's choice, each
// entry normalised to about [-1, 1] (docs/neural_ofmpc.md lists them with their scales):
//
// clang-format off
//   #   feature                                           normalisation
//   0   imminent-collision flag (1-3 step horizon)        0 / 1
//   1   risk flag d_min <= d_safe + delta (10 steps)      0 / 1
//   2   time to closest approach of the critical obst.    clamp(t_ca / tca_scale_s, 0, 1);
//                                                         1 if none
//   3   predicted clearance (d_min - d_safe) / guard      clamp to [-1, 1]; 1 if none
//   4-5 critical obstacle's velocity relative to the      R(-yaw) (v_o - v_r) /
//       robot, in the robot frame (x ahead, y left)       relative_speed_scale, each clamped
//                                                         to [-1, 1]; 0 if none
//   6   heading error to the path tangent / pi            in [-1, 1]
//   7   signed lateral deviation (left of the path > 0)   / lateral_scale_m, clamped to [-1, 1]
//   8   v / v_max (the command applied last step)         [0, 1]
//   9   omega / omega_max (idem)                          [-1, 1]
//   10  goal distance                                     / goal_scale_m, clamped to [0, 1]
//   11  goal-proximity flag                               goal distance < goal_proximity_m
//   12-13 bearing of the critical obstacle in the robot   sin, cos; (0, 0) if none
//       frame
//   14  static clearance along OFMPC's predicted motion   / static_clearance_scale_m, clamp [0, 1]
// clang-format on
//
// The "most critical obstacle" is the one with the smallest predicted clearance on the long
// horizon (OfmpcDiagnostics::critical_obstacle). Entry 14 replaces the paper's "binary episode
// outcome indicator", which is not known while an episode runs.
//
// FeatureSet::Lookahead (the default, chosen by measurement in
// docs/experiments/neural_ofmpc_study.md) replaces the two flags that repeat other entries, 0
// (imminent: OFMPC's stop, already implied by 3) and 11 (goal proximity: a threshold on 10),
// with what the hybrid expert's go-or-wait decision depends on and the critical-obstacle
// entries cannot show, because it involves every obstacle:
//   0   stop gap: the smallest contact gap (distance - r_r - r_o) to any obstacle over
//       lookahead_steps while the robot brakes at a_max from its current speed and stays
//       stopped, / contact_gap_scale_m, clamped to [-1, 1]; 1 if none
//   11  go gap: the same while the robot accelerates at a_max to OFMPC's nominal speed and
//       holds it (turn rate: OFMPC's nominal), / contact_gap_scale_m, clamped; 1 if none
// Obstacles are predicted at constant velocity, as everywhere in OFMPC.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>

#include "ofnav/control/controller.hpp"
#include "ofnav/control/ofmpc.hpp"

namespace ofnav {

constexpr int kFeatureCount = 15;
using FeatureVector = Eigen::Matrix<float, kFeatureCount, 1>;

/// Which definition of entries 0 and 11 (above). Stored in the model file, so a model is
/// always fed the features it was trained on.
enum class FeatureSet : std::uint8_t {
  Table = 1,      ///< the issue's table: imminent flag, goal-proximity flag
  Lookahead = 2,  ///< stop gap and go gap over lookahead_steps
};

inline constexpr ParamChoice<FeatureSet> kFeatureSets[] = {{"table", FeatureSet::Table},
                                                           {"lookahead", FeatureSet::Lookahead}};

/// The features' scales. They are the model's: a policy is fed the ones it was trained on.
struct FeatureOptions {
  FeatureSet set = FeatureSet::Lookahead;
  double tca_scale_s = 5.0;
  double relative_speed_scale = 1.5;
  double lateral_scale_m = 0.5;
  double goal_scale_m = 10.0;
  double goal_proximity_m = 1.0;
  double static_clearance_scale_m = 1.0;
  int lookahead_steps = 20;
  double contact_gap_scale_m = 0.5;

  /// The parameter table (common/parameters.hpp).
  template <class V>
  void describe(V& v) {
    v.choice({"set", "", 0, 0, "features 0 and 11: lookahead (stop and go gaps) or table"}, set,
             std::span<const ParamChoice<FeatureSet>>(kFeatureSets));
    v.number({"tca_scale_s", "s", 1e-3, 1e3, "feature 2's scale"}, tca_scale_s);
    v.number({"relative_speed_scale", "m/s", 1e-3, 1e3,
              "features 4-5's scale: v_max + the fastest obstacles"},
             relative_speed_scale);
    v.number({"lateral_scale_m", "m", 1e-3, 1e3, "feature 7's scale"}, lateral_scale_m);
    v.number({"goal_scale_m", "m", 1e-3, 1e6, "feature 10's scale"}, goal_scale_m);
    v.number({"goal_proximity_m", "m", 0.0, 1e6, "feature 11's goal proximity (table set)"},
             goal_proximity_m);
    v.number({"static_clearance_scale_m", "m", 1e-3, 1e3, "feature 14's scale"},
             static_clearance_scale_m);
    v.integer({"lookahead_steps", "steps", 1, 400,
               "features 0 and 11 (lookahead set): the expert's horizon"},
              lookahead_steps);
    v.number({"contact_gap_scale_m", "m", 1e-3, 1e3,
              "features 0 and 11 (lookahead set): OFMPC's guard zone"},
             contact_gap_scale_m);
  }
  void validate() const;
};

/// What the features are computed against: the robot, its limits, OFMPC's parameters.
struct FeatureContext {
  UnicycleLimits limits{};
  OfmpcParams ofmpc{};
  double robot_radius_m = 0.12;
  double dt = 0.05;  ///< control period [s]
  FeatureOptions options{};
};

/// The features for the step OFMPC has just computed: `diag` is Ofmpc::diagnostics() after
/// compute(input), `path` the reference it tracks. Deterministic and allocation-free.
FeatureVector computeFeatures(const OfmpcDiagnostics& diag, const ControlInput& input,
                              const ReferencePath& path, const FeatureContext& context);

/// Lookahead entries 0 and 11: the smallest contact gap (centre distance - r_r - r_o) to any
/// present obstacle over `steps` steps of dt, the robot starting at `pose` with speed v0 and
/// moving toward v_target at acceleration a_max (either way) with turn rate omega. +inf with no
/// obstacles.
double lookaheadContactGap(const Pose2& pose, double v0, double v_target, double omega,
                           std::span<const ObstacleState> obstacles, double robot_radius_m,
                           double a_max, double dt, int steps);

}  // namespace ofnav
