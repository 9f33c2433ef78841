// Recovery from a blocked robot: replan the global path around obstacles that stand in its way.
//
// Beyond the paper, which plans once (§VII). A robot that has stood still for a while next to
// obstacles that stand too (a yielding pedestrian waiting for the robot, which waits for it:
// docs/simulation.md, "Receding obstacles") never gets out on the original path. Nav2's
// navigator handles this by replanning on a costmap that holds the obstacles it perceives; this
// does the same, once the robot is blocked: the standing obstacles near it are marked occupied
// on a copy of the map, and the episode's planner plans again from the robot to the goal.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ofnav/common/parameters.hpp"
#include "ofnav/planning/planner.hpp"
#include "ofnav/planning/planner_factory.hpp"
#include "ofnav/planning/planning_map.hpp"
#include "ofnav/world/dynamic_obstacles.hpp"

namespace ofnav {

struct RecoveryOptions {
  bool enabled = false;  ///< off by default: the paper plans once
  /// The robot counts as blocked once its commanded speed has stayed at or below
  /// `stopped_speed_mps` for this long [s] (turning in place counts as stopped, as in Nav2's
  /// progress checker: only translation is progress). Must stay below the robot's v_max
  /// (EpisodeConfig::validate).
  double blocked_after_s = 2.0;
  double stopped_speed_mps = 0.01;
  /// An obstacle is marked when it is slower than this [m/s] (>= 1 mm/s) and its disc is within
  /// `near_m` of the robot's disc. OFMPC comes to rest before a disc standing ahead once its
  /// nominal arc's 10 steps (0.5 m at 1 m/s) end within d_safe(1 m/s) = 1.07 m of it: 1.57 m
  /// between centres, a gap of 1.2 m. 1.5 m covers that.
  double standing_speed_mps = 0.05;
  double near_m = 1.5;
  /// Added to a marked obstacle's radius [m]: room for it to shift while the robot passes.
  double mark_margin_m = 0.1;
  int max_replans = 20;  ///< per episode

  template <class V>
  void describe(V& v) {
    v.flag({"enabled", "", 0, 1, "replan around obstacles standing next to a blocked robot"},
           enabled);
    v.number({"blocked_after_s", "s", 0.0, 1e6,
              "how long the commanded speed stays at or below stopped_speed_mps before the "
              "robot counts as blocked"},
             blocked_after_s);
    v.number({"stopped_speed_mps", "m/s", 0.0, 100.0,
              "speed at or below which the robot counts as stopped (below v_max)"},
             stopped_speed_mps);
    // 0 would mark nothing (an obstacle is marked when strictly slower): at least 1 mm/s.
    v.number({"standing_speed_mps", "m/s", 1e-3, 100.0,
              "an obstacle slower than this counts as standing"},
             standing_speed_mps);
    v.number({"near_m", "m", 0.0, 100.0,
              "a standing obstacle whose disc is this close to the robot's is marked"},
             near_m);
    v.number({"mark_margin_m", "m", 0.0, 100.0, "added to a marked obstacle's radius"},
             mark_margin_m);
    v.integer({"max_replans", "", 0, 1e6, "replans per episode at most"}, max_replans);
  }
  /// Throws std::invalid_argument naming the field, the value and the allowed range.
  void validate() const;
  /// validate(), and (when enabled) stopped_speed_mps below the robot's `v_max`: otherwise the
  /// robot would always count as stopped.
  void validateFor(double v_max) const;
};

/// Builds a planner on a map (the episode's planner type, with its settings).
using PlannerOnMap = std::function<std::unique_ptr<GlobalPlanner>(const PlanningMap&)>;

/// The factory's planner `name` with `settings`, on whatever map it is given: what a harness
/// passes to runEpisode so the recovery replans with the episode's own kind of planner.
PlannerOnMap plannerOnMap(std::string name, PlannerSettings settings);

/// The grid with every cell whose centre lies within (radius + margin) of an obstacle's centre
/// marked occupied (cells outside the map ignored).
OccupancyGrid markObstacles(const OccupancyGrid& grid, std::span<const ObstacleState> obstacles,
                            double margin_m);

/// Watches one episode and replans when the robot is blocked (RecoveryOptions).
class BlockedRecovery {
 public:
  /// Throws std::invalid_argument for invalid options, or when they are enabled and
  /// `planner_on_map` is empty.
  BlockedRecovery(const PlanningMap& map, PlannerOnMap planner_on_map, RecoveryOptions options,
                  double robot_radius_m);

  /// Called once per control step after the command is known: returns a new path (from the
  /// robot's position to `goal`) when the robot is blocked next to standing obstacles and a
  /// path around them exists; nullopt otherwise.
  std::optional<Path> update(double t, const Pose2& pose, double commanded_speed,
                             std::span<const ObstacleState> obstacles, const Vec2& goal,
                             const PlanLimits& limits, std::uint64_t seed);

  int replans() const { return replans_; }    ///< new paths returned
  int attempts() const { return attempts_; }  ///< blocked next to standing obstacles
  /// Wall-clock time of every attempt (marking the map, building the planner, planning) [s].
  double timeS() const { return time_s_; }

 private:
  const PlanningMap& map_;
  PlannerOnMap planner_on_map_;
  RecoveryOptions options_;
  double robot_radius_m_;
  double stopped_since_ = -1.0;  ///< < 0 while the robot moves
  int replans_ = 0;
  int attempts_ = 0;
  double time_s_ = 0.0;
};

}  // namespace ofnav
