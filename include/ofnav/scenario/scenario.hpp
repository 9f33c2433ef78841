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

#include "ofnav/common/limits.hpp"
#include "ofnav/common/parameters.hpp"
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
inline constexpr ParamChoice<MotionModel> kMotionModels[] = {
    {"linear", MotionModel::Linear},
    {"random_walk", MotionModel::RandomWalk},
    {"waypoints", MotionModel::Waypoints},
    {"recorded", MotionModel::Recorded}};

/// How a linear obstacle's heading is drawn.
enum class HeadingMode : std::uint8_t {
  Uniform,   ///< uniform in [0, 2 pi)
  Crossing,  ///< perpendicular to the start->goal line (either side), +- crossing_spread_rad
};
inline constexpr ParamChoice<HeadingMode> kHeadingModes[] = {{"uniform", HeadingMode::Uniform},
                                                             {"crossing", HeadingMode::Crossing}};

inline constexpr ParamChoice<ObstacleReaction> kObstacleReactions[] = {
    {"none", ObstacleReaction::None},
    {"reflect", ObstacleReaction::Reflect},
    {"yield", ObstacleReaction::Yield}};

/// Where the obstacles of a group are placed at t = 0.
struct SpawnSpec {
  SpawnRegion region{};       ///< axis-aligned box [m]; empty (default) = the whole map
  double near_route_m = 0.0;  ///< > 0: only within this distance of the start->goal segment
  double keep_out_m = 1.5;    ///< clearance from the robot's start and goal (beyond the radii)
  double separation_m = 0.1;  ///< gap between obstacles of the scenario at t = 0

  template <class V>
  void describe(V& v) {
    v.box({"region", "m", -1e9, 1e9, "[x_min, y_min, x_max, y_max] to spawn in (absent: the map)"},
          region);
    v.number({"near_route_m", "m", 0.0, 1e6,
              "> 0: only within this distance of the straight start-goal segment"},
             near_route_m);
    v.number({"keep_out_m", "m", 0.0, 1e6, "gap from the robot's start and goal discs"},
             keep_out_m);
    v.number({"separation_m", "m", 0.0, 1e6, "gap between obstacle discs at t = 0"}, separation_m);
  }
};

/// Options of the `recorded` model (ETH/UCY rows `frame_id track_id x y`).
struct RecordedSpec {
  std::string file;  ///< resolved against the scenario file's directory by the loader
  double seconds_per_frame_id = 0.4;
  RecordedTransform transform{};
  double start_time_min_s = 0.0;  ///< the recording time at sim time 0 is drawn uniformly
  double start_time_max_s = 0.0;  ///< from [min, max] per run
  double max_gap_s = 1.0;

  template <class V>
  void describe(V& v) {
    v.file({"file", "", 0, 0, "ETH/UCY rows `frame_id track_id x y`, relative to the scenario file",
            true},
           file);
    v.number({"seconds_per_frame_id", "s", 1e-6, 1e6, "time per frame-id unit"},
             seconds_per_frame_id);
    v.point({"offset", "m", -1e9, 1e9, "map-frame transform p' = offset + scale R p: offset"},
            transform.offset);
    v.angle({"rotation_deg", "deg", -360.0, 360.0, "the transform's rotation R"},
            transform.rotation);
    v.number({"scale", "", 1e-6, 1e6, "the transform's scale"}, transform.scale);
    v.range({"start_time_s", "s", 0.0, 1e9,
             "recording time at sim time 0: a number, or [lo, hi] drawn per run"},
            start_time_min_s, start_time_max_s);
    v.number({"max_gap_s", "s", 0.0, 1e9, "a track is absent across gaps longer than this"},
             max_gap_s);
  }
};

/// A group of dynamic obstacles sharing a motion model. Its table's rows depend on the model:
/// each key applies to the models whose rows hold it.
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

  /// The defaults of a group of `model` (a recorded group replays every track: count 0).
  static ObstacleGroupSpec forModel(MotionModel model);

  template <class V>
  void describe(V& v) {
    v.text({"name", "", 0, 0, "used in messages (default group<i>)"}, name);
    v.choice({"model", "", 0, 0, "how the discs move", true}, model,
             std::span<const ParamChoice<MotionModel>>(kMotionModels));
    const bool replayed = model == MotionModel::Recorded;
    v.integer({"count", "", replayed ? 0.0 : 1.0, 10000,
               replayed ? "tracks replayed: 0 every one, N a seeded subset of N" : "discs"},
              count);
    if (!replayed) {
      // Random walks keep their speed in the range, within RandomWalkParams' 10 m/s; a route
      // needs a speed to move along it.
      v.range({"speed_mps", "m/s", model == MotionModel::Waypoints ? 1e-3 : 0.0,
               model == MotionModel::RandomWalk ? 10.0 : 20.0,
               "a number or [lo, hi]: each disc's speed is drawn uniformly"},
              speed_min_mps, speed_max_mps);
    }
    v.number({"radius_m", "m", 0.01, 10.0, "disc radius r_o"}, radius_m);
    if (!replayed) v.group({"spawn", "", 0, 0, "where the discs start"}, spawn);
    if (model == MotionModel::Linear) {
      v.choice({"heading", "", 0, 0,
                "uniform, or crossing: perpendicular to the start-goal line (either side)"},
               heading, std::span<const ParamChoice<HeadingMode>>(kHeadingModes));
      v.angle({"crossing_spread_deg", "deg", 0.0, 180.0,
               "crossing: heading spread around the perpendicular"},
              crossing_spread_rad);
    }
    if (model == MotionModel::Linear || model == MotionModel::RandomWalk) {
      v.choice({"reaction", "", 0, 0, "how the discs respond to the robot (simulation.md)"},
               reaction, std::span<const ParamChoice<ObstacleReaction>>(kObstacleReactions));
    }
    if (model == MotionModel::RandomWalk) {
      v.group({"random_walk", "", 0, 0, "the Ornstein-Uhlenbeck turn rate and speed"}, random_walk);
    }
    if (model == MotionModel::Waypoints) {
      v.points({"waypoints", "m", -1e9, 1e9,
                "the route [[x, y], ...]: at least two distinct points on the map; each disc "
                "starts at a random point of the back-and-forth loop",
                true},
               waypoints);
    }
    if (replayed) {
      v.group({"recorded", "", 0, 0, "the recording and its map-frame transform", true}, recorded);
    }
  }

  void validate() const;  ///< names "obstacles[<name>].<field>"
};

enum class StartGoalMode : std::uint8_t { Fixed, Sampled };

struct StartGoalSpec {
  StartGoalMode mode = StartGoalMode::Sampled;
  Pose2 start{};                 ///< fixed mode
  Vec2 goal{0.0, 0.0};           ///< fixed mode
  StartGoalSampling sampling{};  ///< sampled mode

  /// The defaults of a block in `mode`.
  static StartGoalSpec forMode(StartGoalMode mode) {
    StartGoalSpec sg;
    sg.mode = mode;
    return sg;
  }

  static constexpr ParamChoice<StartGoalMode> kModes[] = {{"sampled", StartGoalMode::Sampled},
                                                          {"fixed", StartGoalMode::Fixed}};
  /// The `start_goal` block; its rows follow the mode (as an obstacle group's its model).
  template <class V>
  void describe(V& v) {
    v.choice({"mode", "", 0, 0, "sampled: drawn per run; fixed: the start and goal given"}, mode,
             std::span<const ParamChoice<StartGoalMode>>(kModes));
    if (mode == StartGoalMode::Fixed) {
      // The goal first: a start given as [x, y] faces it.
      v.point({"goal", "m", -1e9, 1e9, "[x, y], on the map and clear of obstacles", true}, goal);
      v.pose(
          {"start", "m", -1e9, 1e9,
           "[x, y] (facing the goal) or [x, y, yaw_deg], on the map and clear of obstacles", true},
          start, goal);
    } else {
      sampling.describe(v);
    }
  }
};

/// The map: a file (ROS map_server YAML or Moving AI .map) or an inline generator.
struct MapSpec {
  std::string file;                              ///< resolved by the loader; empty = generator
  std::optional<MapGeneratorOptions> generator;  ///< exactly one of file / generator
  UnknownCells unknown = UnknownCells::Occupied;

  static constexpr ParamChoice<UnknownCells> kUnknownCells[] = {
      {"occupied", UnknownCells::Occupied}, {"free", UnknownCells::Free}};
  template <class V>
  void describe(V& v) {
    v.file({"file", "", 0, 0,
            "ROS map_server .yaml or Moving AI .map, relative to the scenario file (or generator)"},
           file);
    v.optional({"generator", "", 0, 0, "an inline generator instead of a file (below)"}, generator);
    v.choice({"unknown", "", 0, 0, "how unknown cells count"}, unknown,
             std::span<const ParamChoice<UnknownCells>>(kUnknownCells));
  }
};

/// The table of a scenario's `planner` block: the planners' settings, then the budget of one
/// plan() call. The loader reads it into ScenarioSpec::planner and ScenarioSpec::plan_limits.
struct PlannerBlock {
  PlannerSettings settings{};
  PlanLimits limits{};
  template <class V>
  void describe(V& v) {
    settings.describe(v);
    limits.describe(v);
  }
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

  /// The top-level keys that hold one value; each block has a table of its own (MapSpec,
  /// RobotBlock, StartGoalSampling, ObstacleGroupSpec, PerceptionNoise, PlannerBlock,
  /// ControllerSettings, RecoveryOptions).
  template <class V>
  void describe(V& v) {
    v.text({"name", "", 0, 0, "used in tables and figures (default: the file's stem)"}, name);
    v.text({"description", "", 0, 0, "free text"}, description);
    v.number({"dt", "s", 1e-4, 10.0, "control period (paper: 0.05 s, 20 Hz)"}, dt);
    v.integer({"max_steps", "steps", 1.0, kMaxEpisodeSteps,
               "step limit, then `timeout` (paper: 12000)"},
              max_steps);
    v.number({"goal_tolerance_m", "m", 0.0, 100.0, "success radius around the goal"},
             goal_tolerance_m);
  }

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
  std::unique_ptr<StartGoalSampler> sampler_;  ///< in start_goal mode `sampled`
  std::vector<std::vector<RecordedTrack>> recorded_;
};

/// The run seed of run `index` of an evaluation with base seed `seed`: a splitmix-style hash, so
/// neighbouring runs get unrelated streams and run i's seed does not depend on the run count.
std::uint64_t runSeed(std::uint64_t seed, std::uint64_t index);

}  // namespace ofnav
