// Scenarios: everything that defines a family of episodes (map, robot, timing, start/goal rule,
// obstacle groups, perception, planner and controller parameters), and the seeded construction
// of one episode from a run seed.
//
// Pairing: an episode depends only on the scenario and the run seed — never on the planner or
// controller under test — so every configuration evaluated on a run seed meets the same start,
// goal and obstacle motion. Each random quantity draws from its own stream of Rng(run_seed):
//   stream 0: start/goal, stream 1: obstacle placement and initial motion, stream 2: perception
//   noise, stream 3: the global planner's seed (PlanRequest::seed, for rrt-star), stream
//   1000 + i: the motion of obstacle i (random walks).
// Adding an obstacle group therefore does not change the start/goal of a run seed.
//
// The file format (YAML) is read by io::loadScenario and documented in docs/scenarios.md.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ofnav/control/controller_factory.hpp"
#include "ofnav/map/map_generators.hpp"
#include "ofnav/planning/planner_factory.hpp"
#include "ofnav/planning/planning_map.hpp"
#include "ofnav/sim/episode.hpp"
#include "ofnav/world/dynamic_obstacles.hpp"
#include "ofnav/world/recorded_trajectories.hpp"
#include "ofnav/world/sampling.hpp"

namespace ofnav {

enum class MotionModel : std::uint8_t { Linear, RandomWalk, Waypoints, Recorded };
std::string_view toString(MotionModel model);
/// "linear", "random_walk", "waypoints", "recorded"; nullopt otherwise.
std::optional<MotionModel> motionModelFromString(std::string_view name);

/// How a linear obstacle's heading is drawn.
enum class HeadingMode : std::uint8_t {
  Uniform,   ///< uniform in [0, 2 pi)
  Crossing,  ///< perpendicular to the start->goal line (either side), +- crossing_spread_rad
};

/// Where the obstacles of a group are placed at t = 0.
struct SpawnSpec {
  SpawnRegion region{};       ///< axis-aligned box [m]; empty (default) = the whole map
  double near_route_m = 0.0;  ///< > 0: only within this distance of the start->goal segment
  double keep_out_m = 1.5;    ///< clearance from the robot's start and goal (beyond the radii)
  double separation_m = 0.1;  ///< gap between obstacles of the scenario at t = 0
};

/// Options of the `recorded` model (ETH/UCY rows `frame_id track_id x y`).
struct RecordedSpec {
  std::string file;  ///< resolved against the scenario file's directory by the loader
  double seconds_per_frame_id = 0.4;
  RecordedTransform transform{};
  double start_time_min_s = 0.0;  ///< the recording time at sim time 0 is drawn uniformly
  double start_time_max_s = 0.0;  ///< from [min, max] per run
  double max_gap_s = 1.0;
};

struct ObstacleGroupSpec {
  std::string name;  ///< for messages and traces
  MotionModel model = MotionModel::Linear;
  /// Number of discs. For `recorded`, 0 replays every track; N > 0 a seeded subset of N tracks.
  int count = 1;
  double speed_min_mps = 0.2;  ///< paper §VIII: 0.2-0.5 m/s
  double speed_max_mps = 0.5;
  double radius_m = 0.25;
  SpawnSpec spawn{};
  HeadingMode heading = HeadingMode::Uniform;  ///< linear only
  double crossing_spread_rad = 0.5236;         ///< 30 deg
  RandomWalkParams random_walk{};              ///< random_walk only; speeds come from the group
  std::vector<Vec2> waypoints;                 ///< waypoints only: the shared route
  RecordedSpec recorded{};                     ///< recorded only
  /// How the group's discs respond to the robot (linear and random_walk only: recordings and
  /// routes are replayed as given). The paper's setting is not stated; see ObstacleReaction.
  ObstacleReaction reaction = ObstacleReaction::None;

  void validate() const;  ///< names "obstacles[<name>].<field>"
};

enum class StartGoalMode : std::uint8_t { Fixed, Sampled };

struct StartGoalSpec {
  StartGoalMode mode = StartGoalMode::Sampled;
  Pose2 start{};                 ///< fixed mode
  Vec2 goal{0.0, 0.0};           ///< fixed mode
  StartGoalSampling sampling{};  ///< sampled mode
};

/// The map: a file (ROS map_server YAML or Moving AI .map) or an inline generator.
struct MapSpec {
  std::string file;                              ///< resolved by the loader; empty = generator
  std::optional<MapGeneratorOptions> generator;  ///< exactly one of file / generator
  UnknownCells unknown = UnknownCells::Occupied;
};

/// The table of a scenario's `robot` block: the disc's radius, then UnicycleLimits' own table.
/// The loader reads it into ScenarioSpec::robot_radius_m and ScenarioSpec::limits.
struct RobotBlock {
  double radius_m = 0.12;  ///< paper §VIII
  UnicycleLimits limits{};
  template <class V>
  void describe(V& v) {
    v.number({"radius_m", "m", 1e-3, 100.0, "radius r_r of the robot's disc (paper: 0.12 m)"},
             radius_m);
    limits.describe(v);
  }
};

struct ScenarioSpec {
  std::string name;
  std::string description;
  MapSpec map;
  double dt = 0.05;  ///< [s]
  int max_steps = 12000;
  double goal_tolerance_m = 0.2;
  double robot_radius_m = RobotBlock{}.radius_m;
  UnicycleLimits limits{};
  StartGoalSpec start_goal{};
  std::vector<ObstacleGroupSpec> obstacles;
  PerceptionNoise perception{};
  PlanLimits plan_limits{};
  PlannerSettings planner{};  ///< overrides; key_turning_nodes.robot_radius_m follows the robot
  /// Every controller's parameters (`controller.<name>` in a scenario file); the model of
  /// neural-ofmpc comes from the caller.
  ControllerSettings controller{};
  RecoveryOptions recovery{};  ///< replanning when blocked (sim/recovery.hpp); off by default

  /// Throws std::invalid_argument naming the field, the value and the allowed range.
  void validate() const;
};

/// One episode drawn from a scenario.
struct EpisodeInstance {
  std::uint64_t run_seed = 0;
  EpisodeConfig config;
  std::vector<std::unique_ptr<ObstacleMotion>> obstacles;
};

/// Why an episode could not be drawn.
enum class InstanceStatus : std::uint8_t { Ok, NoStartGoal, NoSpawnPoint };
std::string_view toString(InstanceStatus status);

struct InstanceResult {
  InstanceStatus status = InstanceStatus::Ok;
  std::string detail;  ///< which group / obstacle, when not Ok
  EpisodeInstance instance;
  bool ok() const { return status == InstanceStatus::Ok; }
};

/// A scenario ready to run: the spec, its planning map (inflated by the robot radius) and the
/// recorded tracks of each group (empty for the other models). Not copyable (obstacles and
/// planners refer to its map); cheap to move.
class Scenario {
 public:
  /// `recorded_tracks[g]` holds group g's tracks (the loader reads them); groups that are not
  /// `recorded` must have none. Throws std::invalid_argument for an invalid spec.
  Scenario(ScenarioSpec spec, OccupancyGrid grid,
           std::vector<std::vector<RecordedTrack>> recorded_tracks = {});

  const ScenarioSpec& spec() const { return spec_; }
  const PlanningMap& map() const { return *map_; }
  const std::vector<RecordedTrack>& recordedTracks(std::size_t group) const;

  /// The planner settings the spec asks for, with the KTN robot radius set to the robot's.
  PlannerSettings plannerSettings() const;

  /// Draws the episode of `run_seed` (see the stream layout at the top of this file). The
  /// obstacles refer to this scenario's map: keep the scenario alive while they run.
  InstanceResult instantiate(std::uint64_t run_seed) const;

 private:
  /// The episode's settings from the spec, with the perception and planner seeds of `root`.
  EpisodeConfig episodeConfig(const Rng& root) const;

  ScenarioSpec spec_;
  std::unique_ptr<PlanningMap> map_;
  std::unique_ptr<StaticWorld> world_;
  std::vector<std::vector<RecordedTrack>> recorded_;
};

/// The run seed of run `index` of an evaluation with base seed `seed`: a splitmix-style hash, so
/// neighbouring runs get unrelated streams and run i's seed does not depend on the run count.
std::uint64_t runSeed(std::uint64_t seed, std::uint64_t index);

}  // namespace ofnav
