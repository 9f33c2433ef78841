// Model Predictive Path Integral control (Williams, Drews, Goldfain, Rehg & Theodorou,
// "Information-Theoretic Model Predictive Control: Theory and Applications to Autonomous
// Driving", IEEE T-RO 2018 / ICRA 2017), configured as Nav2's nav2_mppi_controller, a peer
// baseline for OFMPC in the same harness.
//
// Each control step (Nav2's Optimizer::evalControl, iteration_count times):
//   1. Noise: eps ~ N(0, diag(vx_std^2, wz_std^2)), batch x time_steps, from the controller's
//      own seeded generator (vectorised Box-Muller over xoshiro256** uniforms).
//   2. Noised controls u + eps around the warm-started sequence u, clamped to [vx_min, v_max]
//      and |omega| <= omega_max ("bounded noise"), rolled out with the unicycle model: the
//      applied velocities follow the controls within the acceleration limits and the robot's
//      velocity limits (v >= v_min: no reversing), starting from the previous command,
//      and the pose is integrated every model_dt along the mid-step heading (the exact chord
//      direction of each arc; Nav2 integrates with the heading at the start of the step).
//   3. The critics (control/mppi_critics.hpp) add up the batch cost S.
//   4. Path-integral update: S += gamma / std^2 * sum_t u_t (u_t + eps_t - u_t) per axis
//      (the control-cost term), w = softmax(-(S - min S) / temperature), u = sum_b w_b (u + eps)_b,
//      smoothed by Nav2's 9-point Savitzky-Golay filter over the previous four commands and the
//      sequence, then constrained (velocity box, acceleration chain from the previous command).
// The command is u_0; the sequence is then shifted one step for the next cycle (warm start),
// which assumes the control period equals model_dt (the constructor checks it; Nav2 shifts
// only in that case too).
// Failure: when every trajectory collides (the obstacles critic's fail flag), or the optimised
// sequence itself, rolled out on exact arcs, would collide within collision_lookahead_time_s
// (Nav2's DefaultOptimalTrajectoryValidator: the softmax average of collision-free samples
// need not be collision-free), the sequence is reset and the optimisation retried
// retry_attempt_limit times; then the robot brakes as hard as the limits allow (Nav2 throws,
// and its controller server stops the robot).
// Inside goal_tolerance_m of the goal the command is zero (Nav2's goal checker).
//
// Defaults are Nav2's documented configuration (docs.nav2.org, "MPPI Controller"): batch 1000,
// 56 steps, model_dt 0.05 s, temperature 0.3, gamma 0.015, vx_std 0.2, wz_std 0.4, one
// iteration, one retry, and the critics' weights of its example configuration. The velocity
// and acceleration limits are the robot's (UnicycleLimits), not Nav2's 0.5 m/s and 1.9 rad/s.
// The local path is 3 m long (Nav2 prunes its plan at 1.7 m, which covers its horizon at its
// default 0.5 m/s; at the paper's 1 m/s the horizon is 2.8 m) and sampled every 0.05 m.
//
// Performance: no allocation per step (every array is sized in the constructor); the rollout,
// noise and most critics are Eigen array expressions over the batch.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string_view>

#include "ofnav/common/parameters.hpp"
#include "ofnav/control/controller.hpp"
#include "ofnav/control/mppi_critics.hpp"
#include "ofnav/random/rng.hpp"

namespace ofnav {

struct MppiParams {
  int batch_size = 1000;  // Nav2 recommends 1000-2000
  int time_steps = 56;
  double model_dt = 0.05;
  double temperature = 0.3;
  double gamma = 0.015;
  double vx_std = 0.2;
  double wz_std = 0.4;
  /// Nav2's vx_min. The robot does not reverse (UnicycleLimits::v_min = 0): a control below
  /// v_min is applied as braking to v_min. Bounding the controls at 0 instead biases them
  /// upward (the clipped noise averages 0.08 m/s at u = 0), and the robot could never stop.
  double vx_min = -0.35;
  int iteration_count = 1;
  int retry_attempt_limit = 1;
  bool savitzky_golay = true;
  bool validate_optimal_trajectory = true;
  double collision_lookahead_time_s = 2.0;
  double local_path_length_m = 3.0;
  double path_spacing_m = 0.05;
  double goal_tolerance_m = 0.2;

  mppi::ConstraintCriticParams constraint{};
  mppi::GoalCriticParams goal{};
  mppi::PathFollowCriticParams path_follow{};
  mppi::PathAlignCriticParams path_align{};
  mppi::PathAngleCriticParams path_angle{};
  mppi::ObstaclesCriticParams obstacles{};
  mppi::PreferForwardCriticParams prefer_forward{};

  /// The parameter table (common/parameters.hpp); the names are Nav2's.
  template <class V>
  void describe(V& v) {
    v.integer({"batch_size", "", 1, 1e6, "sampled trajectories"}, batch_size);
    v.integer({"time_steps", "steps", 2, 10000, "horizon in model steps"}, time_steps);
    v.number({"model_dt", "s", 1e-4, 10.0, "model step; must equal the control period"}, model_dt);
    v.number({"temperature", "", 1e-6, 1e6, "lambda of the softmax"}, temperature);
    v.number({"gamma", "", 0.0, 1e6, "weight of the control-cost term"}, gamma);
    v.number({"vx_std", "m/s", 1e-6, 100.0, "noise on v"}, vx_std);
    v.number({"wz_std", "rad/s", 1e-6, 100.0, "noise on omega"}, wz_std);
    v.number({"vx_min", "m/s", -100.0, 100.0, "lower bound of the sampled v controls"}, vx_min);
    v.integer({"iteration_count", "", 1, 100, "optimisation iterations per control step"},
              iteration_count);
    v.integer({"retry_attempt_limit", "", 0, 100, "retries after every trajectory collided"},
              retry_attempt_limit);
    v.flag({"savitzky_golay", "", 0, 1, "smooth the sequence (Nav2 always does)"}, savitzky_golay);
    v.flag({"validate_optimal_trajectory", "", 0, 1, "Nav2's DefaultOptimalTrajectoryValidator"},
           validate_optimal_trajectory);
    v.number({"collision_lookahead_time_s", "s", 0.0, 1e3,
              "of the optimal trajectory the validator checks"},
             collision_lookahead_time_s);
    v.number({"local_path_length_m", "m", 0.1, 1e4, "reference ahead the critics see"},
             local_path_length_m);
    v.number({"path_spacing_m", "m", 1e-3, 1e4, "its sampling (at most local_path_length_m)"},
             path_spacing_m);
    v.number({"goal_tolerance_m", "m", 0.0, 100.0, "inside it the command is zero"},
             goal_tolerance_m);
    v.group({"constraint", "", 0, 0, "ConstraintCritic"}, constraint);
    v.group({"goal", "", 0, 0, "GoalCritic"}, goal);
    v.group({"path_follow", "", 0, 0, "PathFollowCritic"}, path_follow);
    v.group({"path_align", "", 0, 0, "PathAlignCritic"}, path_align);
    v.group({"path_angle", "", 0, 0, "PathAngleCritic"}, path_angle);
    v.group({"obstacles", "", 0, 0, "ObstaclesCritic"}, obstacles);
    v.group({"prefer_forward", "", 0, 0, "PreferForwardCritic"}, prefer_forward);
  }
  /// Throws std::invalid_argument naming the field, the value and the allowed range.
  void validate() const;
};

class Mppi final : public Controller {
 public:
  /// `field` must outlive the controller. `seed` seeds the sampling noise: the same seed and
  /// inputs give the same commands. Throws std::invalid_argument on invalid parameters or when
  /// dt differs from params.model_dt.
  Mppi(const DistanceField& field, UnicycleLimits limits, double robot_radius, double dt,
       std::uint64_t seed, MppiParams params = {});

  std::string_view name() const override { return "mppi"; }

  /// What the last step did, for tests and diagnostics.
  struct StepInfo {
    int iterations = 0;             ///< optimisation iterations run (retries included)
    bool all_collide = false;       ///< every sampled trajectory collided (last iteration)
    bool optimal_collides = false;  ///< the optimised sequence failed the validator
    bool braking = false;           ///< no valid sequence after the retries: the robot brakes
    double min_cost = 0.0;          ///< the best sample's cost in the last iteration
    bool at_goal = false;           ///< within goal_tolerance_m: braking to rest
  };
  const StepInfo& lastStep() const { return last_; }
  /// The warm start for the next step: the last optimised sequence shifted by one step.
  const Eigen::ArrayXf& sequenceV() const { return seq_v_; }
  const Eigen::ArrayXf& sequenceOmega() const { return seq_w_; }
  /// The sampled trajectories of the last iteration (for tests and figures).
  const mppi::Trajectories& trajectories() const { return traj_; }

 private:
  /// Resets the control sequence, the command history and the noise generator (to the seed).
  void doReset(const ReferencePath& path) override;
  ControlResult doCompute(const ControlInput& input) override;
  /// The command of one step; doCompute() adds the status and the diagnostics.
  UnicycleCommand step(const ControlInput& input);
  void sampleNoise();
  void rollout(const Pose2& pose, const UnicycleCommand& previous);
  void scoreBatch(const Pose2& pose, std::span<const ObstacleState> obstacles);
  bool sequenceCollides(const Pose2& pose, std::span<const ObstacleState> obstacles) const;
  void updateSequence(const UnicycleCommand& previous);
  void constrainSequence(const UnicycleCommand& previous);
  void buildLocalPath(std::span<const ObstacleState> obstacles);
  void resetSequence();
  UnicycleCommand send(const UnicycleCommand& command);  ///< records it in the history

  const DistanceField& field_;
  UnicycleLimits limits_;
  double robot_radius_;
  double dt_;
  std::uint64_t seed_;
  MppiParams params_;
  Rng rng_;
  mppi::ClearanceGrid clearance_;
  ReferencePath path_{std::vector<Vec2>{Vec2(0, 0)}};
  PathProgress progress_;
  StepInfo last_;
  std::array<Diagnostic, 4> values_{};  ///< doCompute()'s view of last_

  // The sequence u (time_steps) and the last four commands sent (Savitzky-Golay history).
  Eigen::ArrayXf seq_v_, seq_w_, smooth_v_, smooth_w_;
  std::array<float, 4> history_v_{}, history_w_{};
  // Batch x time: noise, then noised (bounded) controls, and the rollouts.
  Eigen::ArrayXXf noise_v_, noise_w_, control_v_, control_w_;
  Eigen::ArrayXf uniform_a_, uniform_b_;  ///< Box-Muller inputs (batch * time_steps each)
  mppi::Trajectories traj_;
  Eigen::ArrayXf costs_, weights_;
  mppi::LocalPath local_path_;
  mppi::CriticWorkspace work_;
  double goal_distance_ = 0.0;
  double remaining_path_ = 0.0;
};

}  // namespace ofnav
