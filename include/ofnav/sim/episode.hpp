// One episode: plan once, then run the control loop in the dynamic world until the robot
// reaches the goal, collides, or runs out of steps (paper §VIII).
#pragma once

#include <cstddef>
#include <limits>
#include <memory>
#include <optional>
#include <stop_token>
#include <string_view>
#include <vector>

#include "ofnav/common/cancellation.hpp"
#include "ofnav/common/limits.hpp"
#include "ofnav/control/controller.hpp"
#include "ofnav/planning/planner.hpp"
#include "ofnav/planning/planning_map.hpp"
#include "ofnav/sim/recovery.hpp"
#include "ofnav/world/dynamic_obstacles.hpp"
#include "ofnav/world/sampling.hpp"
#include "ofnav/world/unicycle.hpp"

namespace ofnav {

enum class EpisodeOutcome { Success, CollisionStatic, CollisionDynamic, Timeout, PlanningFailed };
std::string_view toString(EpisodeOutcome outcome);

struct EpisodeConfig {
  double dt = 0.05;       ///< control period [s]: 20 Hz
  int max_steps = 12000;  ///< the paper's step limit (Table I)
  double goal_tolerance_m = 0.2;
  double robot_radius_m = 0.12;  ///< paper §VIII
  UnicycleLimits limits{};
  Pose2 start{};
  Vec2 goal{0.0, 0.0};
  PlanLimits plan_limits{};
  std::uint64_t plan_seed = 0;        ///< PlanRequest::seed of the one plan (randomised planners)
  PerceptionNoise perception{};       ///< none by default: the paper assumes perfect perception
  std::uint64_t perception_seed = 0;  ///< seeds the perception noise stream
  RecoveryOptions recovery{};  ///< replanning when blocked; off by default (sim/recovery.hpp)
  /// Checked every control step: runEpisode throws Cancelled once a stop is requested.
  std::stop_token stop{};

  void validate() const;
};

/// Per-step record, kept when a trace is requested: the state at time t and the command the
/// controller chose from it. `obstacles` are the world's true states (not the perceived ones).
struct TraceStep {
  double t = 0.0;
  Pose2 pose{};
  UnicycleCommand command{};
  std::vector<ObstacleState> obstacles;
  ControlStatus status = ControlStatus::Ok;  ///< what the controller reported for `command`
  /// The controller's own values of the step (ControlResult::diagnostics, copied), in its
  /// fixed order: OFMPC's risk and blocked flags, the shield's decision, the escape taken, ...
  std::vector<Diagnostic> diagnostics;
};

struct EpisodeMetrics {
  EpisodeOutcome outcome = EpisodeOutcome::Timeout;
  PlanStatus plan_status = PlanStatus::NoPath;
  int steps = 0;
  double sim_time_s = 0.0;
  double planning_time_s = 0.0;
  double controller_time_s = 0.0;    ///< sum of the per-step controller calls [s]
  std::vector<double> step_times_s;  ///< each controller call [s]
  double mean_speed_mps = 0.0;       ///< mean commanded v over all steps
  double path_length_m = 0.0;        ///< executed
  double tracking_error_m = 0.0;     ///< mean distance from the robot to the reference polyline
  double min_separation_m = std::numeric_limits<double>::infinity();  ///< to obstacle discs
  double min_static_clearance_m = std::numeric_limits<double>::infinity();
  /// The commanded speed of the step that ended in a collision [m/s] (0 otherwise). A dynamic
  /// collision at 0 m/s is passive: a non-reactive obstacle walked into the stopped robot.
  double collision_speed_mps = 0.0;
  /// The controller's counters over the whole episode (steps by status, its own counters).
  ControllerStats controller{};
  /// Its safety-shield counters (Neural-OFMPC's shield_checks, ...; zero for the others).
  std::size_t shield_checks = 0;
  std::size_t shield_interventions = 0;
  std::size_t shield_evasions = 0;  ///< accepted under the evasion rule (safety_shield.hpp)
  int replans = 0;  ///< new global paths taken by the recovery (EpisodeConfig::recovery)
  double replanning_time_s = 0.0;  ///< the recovery's attempts, wall clock (not in planning_time_s)
};

/// A path the recovery switched to (EpisodeConfig::recovery), from the robot's position then.
struct ReplannedPath {
  double t = 0.0;  ///< simulated time of the switch [s]
  Path path;
};

struct EpisodeResult {
  EpisodeMetrics metrics;
  Path reference;                              ///< the planned path
  std::vector<ReplannedPath> replanned;        ///< the recovery's paths, in order
  std::vector<TraceStep> trace;                ///< empty unless requested
  Pose2 final_pose{};                          ///< the robot's pose when the episode ended
  double final_time_s = 0.0;                   ///< = metrics.sim_time_s
  std::vector<ObstacleState> final_obstacles;  ///< true obstacle states at the end (traced only)
  int collided_obstacle = -1;  ///< index of the obstacle hit (CollisionDynamic), else -1
};

/// One episode advanced a step at a time, for a caller that chooses each command itself (the
/// Python environment); runEpisode() below is this loop with the controller choosing them.
///
/// The constructor plans once (timed) and, when a path was found, resets `controller` on its
/// dense reference. Then, while running(): input() is what a controller sees at this step
/// (perceived obstacles: perception noise is drawn once per step), and advance() applies the
/// command chosen for it: it records the step, lets the recovery replan (resetting
/// `controller` on a new path, as its reference changed), moves the robot exactly along the arc
/// and the obstacles after it (they see its new disc), and checks for collisions (exact
/// distance to static obstacles; disc overlap with present obstacles), the goal and the step
/// limit. finish() completes the metrics (the controller's counters included) and hands the
/// result over, once.
///
/// Throws as runEpisode does: std::invalid_argument for an invalid config, a trace over
/// kMaxTracedObstacleStates, or the recovery on with no replanner. The map, planner, controller
/// and obstacles must outlive the stepper.
class EpisodeStepper {
 public:
  EpisodeStepper(const PlanningMap& map, GlobalPlanner& planner, Controller& controller,
                 std::vector<std::unique_ptr<ObstacleMotion>>& obstacles,
                 const EpisodeConfig& config, bool keep_trace = false,
                 const PlannerOnMap& replanner = {});
  EpisodeStepper(const EpisodeStepper&) = delete;
  EpisodeStepper& operator=(const EpisodeStepper&) = delete;

  /// Planned, not ended by a collision or the goal, and below max_steps.
  bool running() const { return running_; }
  /// The control step's input (pose, previous command, perceived obstacles, step index);
  /// valid until advance(). Only while running().
  const ControlInput& input();
  /// Applies `control` (chosen for input()) and moves the world one step. `step_time_s` is the
  /// time the caller took to choose it (the metrics' controller time). Only while running().
  void advance(const ControlResult& control, double step_time_s = 0.0);

  /// The metrics so far (outcome: Timeout while running).
  const EpisodeMetrics& metrics() const { return result_.metrics; }
  const Pose2& pose() const { return pose_; }
  const UnicycleCommand& previous() const { return previous_; }
  /// The reference being tracked (the recovery's latest path once it replanned). Only after a
  /// successful plan.
  const ReferencePath& reference() const { return *reference_; }
  const EpisodeConfig& config() const { return config_; }
  /// New paths the recovery switched to so far.
  std::size_t replans() const { return result_.replanned.size(); }
  /// The result; the stepper is spent afterwards.
  EpisodeResult finish();

 private:
  const PlanningMap& map_;
  Controller& controller_;
  std::vector<std::unique_ptr<ObstacleMotion>>& obstacles_;
  const EpisodeConfig& config_;
  bool keep_trace_;
  EpisodeResult result_;
  std::optional<ReferencePath> reference_;
  std::optional<BlockedRecovery> recovery_;
  Pose2 pose_{};
  UnicycleCommand previous_{};
  std::vector<ObstacleState> perceived_;
  Rng perception_rng_;
  ControlInput input_{};
  bool perceived_this_step_ = false;
  bool running_ = false;
  int step_ = 0;
  double speed_sum_ = 0.0;
  double tracking_sum_ = 0.0;
};

/// Runs one episode: an EpisodeStepper whose commands `controller` computes, each call timed on
/// a steady clock. With config.recovery enabled, `replanner` builds the planner a blocked robot
/// replans with (sim/recovery.hpp); throws std::invalid_argument when it is enabled and
/// `replanner` is empty, or when keep_trace asks for more than kMaxTracedObstacleStates; throws
/// Cancelled when config.stop is triggered (checked before planning and at every step).
EpisodeResult runEpisode(const PlanningMap& map, GlobalPlanner& planner, Controller& controller,
                         std::vector<std::unique_ptr<ObstacleMotion>>& obstacles,
                         const EpisodeConfig& config, bool keep_trace = false,
                         const PlannerOnMap& replanner = {});

}  // namespace ofnav
