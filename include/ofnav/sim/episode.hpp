// One episode: plan once, then run the control loop in the dynamic world until the robot
// reaches the goal, collides, or runs out of steps (paper §VIII).
#pragma once

#include <cstddef>
#include <limits>
#include <memory>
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

/// Runs one episode. The planner plans from config.start to config.goal (timed); the controller
/// tracks the dense reference. Each step: perceive (the controller gets the obstacles' true
/// states, plus config.perception noise when enabled), compute (timed on a steady clock), move the
/// robot exactly along the arc, move the obstacles (which see the robot's new disc, for those
/// that react to it: ObstacleReaction), then check for collisions (exact distance to
/// static obstacles; disc overlap with present obstacles) and for the goal. With
/// config.recovery enabled, `replanner` builds the planner a blocked robot replans with
/// (sim/recovery.hpp); throws std::invalid_argument when it is enabled and `replanner` is empty,
/// or when keep_trace asks for more than kMaxTracedObstacleStates; throws Cancelled when
/// config.stop is triggered (checked before planning and at every step).
EpisodeResult runEpisode(const PlanningMap& map, GlobalPlanner& planner, Controller& controller,
                         std::vector<std::unique_ptr<ObstacleMotion>>& obstacles,
                         const EpisodeConfig& config, bool keep_trace = false,
                         const PlannerOnMap& replanner = {});

}  // namespace ofnav
