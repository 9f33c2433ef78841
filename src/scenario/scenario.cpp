#include "ofnav/scenario/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "ofnav/common/validation.hpp"

namespace ofnav {

namespace {

/// 0.2, 1e+05: the form requireInRange's messages use.
std::string shortNumber(double v) {
  std::ostringstream out;
  out.precision(6);
  out << v;
  return out.str();
}

constexpr double kPi = 3.14159265358979323846;
constexpr int kSpawnAttempts = 20000;

double distanceToSegment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

/// The spawn box: the group's region (or the map's bounding box) intersected with the route's
/// bounding box grown by near_route_m.
SpawnRegion spawnBox(const SpawnSpec& spawn, const Vec2& start, const Vec2& goal) {
  SpawnRegion box = spawn.region;
  if (spawn.near_route_m > 0.0) {
    const Vec2 lo = start.cwiseMin(goal).array() - spawn.near_route_m;
    const Vec2 hi = start.cwiseMax(goal).array() + spawn.near_route_m;
    const bool empty = !(box.max.x() >= box.min.x() && box.max.y() >= box.min.y());
    box.min = empty ? lo : Vec2(box.min.cwiseMax(lo));
    box.max = empty ? hi : Vec2(box.max.cwiseMin(hi));
    // An empty intersection stays empty in a way sampleSpawnPoint reads as "whole map"; make it
    // a degenerate box instead so no point is found and the caller reports NoSpawnPoint.
    if (!(box.max.x() >= box.min.x() && box.max.y() >= box.min.y())) box.max = box.min;
  }
  return box;
}

/// A spawn point in `box`, clear of static obstacles, for which `acceptable` holds; nullopt after
/// kSpawnAttempts draws.
template <class Predicate>
std::optional<Vec2> drawSpawnPoint(const PlanningMap& map, const SpawnRegion& box, double radius,
                                   const Predicate& acceptable, Rng& rng) {
  for (int attempt = 0; attempt < kSpawnAttempts; ++attempt) {
    const std::optional<Vec2> p = sampleSpawnPoint(map, box, radius, {}, 0.0, rng, 1);
    if (p && acceptable(*p)) return p;
  }
  return std::nullopt;
}

}  // namespace

std::string_view toString(MotionModel model) {
  switch (model) {
    case MotionModel::Linear:
      return "linear";
    case MotionModel::RandomWalk:
      return "random_walk";
    case MotionModel::Waypoints:
      return "waypoints";
    case MotionModel::Recorded:
      return "recorded";
  }
  return "linear";
}

std::optional<MotionModel> motionModelFromString(std::string_view name) {
  for (MotionModel m : {MotionModel::Linear, MotionModel::RandomWalk, MotionModel::Waypoints,
                        MotionModel::Recorded}) {
    if (toString(m) == name) return m;
  }
  return std::nullopt;
}

std::string_view toString(InstanceStatus status) {
  switch (status) {
    case InstanceStatus::Ok:
      return "ok";
    case InstanceStatus::NoStartGoal:
      return "no_start_goal";
    case InstanceStatus::NoSpawnPoint:
      return "no_spawn_point";
  }
  return "ok";
}

ObstacleGroupSpec ObstacleGroupSpec::forModel(MotionModel model) {
  ObstacleGroupSpec g;
  g.model = model;
  if (model == MotionModel::Recorded) g.count = 0;
  return g;
}

void ObstacleGroupSpec::validate() const {
  const std::string g = "obstacles[" + name + "]";
  validateTable(*this, g);  // the rows of this group's model
  try {
    checkedReaction(reaction);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(g + "." + e.what());
  }
  if (reaction != ObstacleReaction::None && model != MotionModel::Linear &&
      model != MotionModel::RandomWalk) {
    throw std::invalid_argument(g + ".reaction: '" + std::string(toString(reaction)) +
                                "' applies to linear and random_walk groups only (this group is " +
                                std::string(toString(model)) + ", replayed as given)");
  }
  if (model == MotionModel::RandomWalk) {
    RandomWalkParams p = random_walk;
    p.speed_min = speed_min_mps;
    p.speed_max = speed_max_mps;
    p.validate();
  }
  if (model == MotionModel::Waypoints) {
    if (waypoints.size() < 2) {
      throw std::invalid_argument(g + ".waypoints: a route needs at least 2 points, got " +
                                  std::to_string(waypoints.size()));
    }
    bool moves = false;
    for (const Vec2& w : waypoints) moves = moves || (w - waypoints.front()).norm() > 1e-9;
    if (!moves) {
      throw std::invalid_argument(g + ".waypoints: every point is the same; a route must move");
    }
  }
  if (model == MotionModel::Recorded && recorded.file.empty()) {
    throw std::invalid_argument(g + ".recorded.file: missing");
  }
}

void ScenarioSpec::validate() const {
  validateTable(*this, "");
  validateTable(RobotBlock{robot_radius_m, limits}, "robot");
  limits.validate();
  if (map.file.empty() == !map.generator.has_value()) {
    throw std::invalid_argument("map: give exactly one of 'file' and 'generator'");
  }
  if (map.generator) map.generator->validate();
  if (start_goal.mode == StartGoalMode::Sampled) start_goal.sampling.validate();
  std::size_t discs = 0;
  for (const ObstacleGroupSpec& g : obstacles) {
    g.validate();
    if (g.model != MotionModel::Recorded) discs += static_cast<std::size_t>(g.count);
  }
  if (discs > kMaxScenarioObstacles) {
    throw std::invalid_argument("obstacles: " + std::to_string(discs) +
                                " obstacles in all exceed the limit of " +
                                std::to_string(kMaxScenarioObstacles));
  }
  perception.validate();
  planner.validate();
  validateTable(plan_limits, "planner");
  controller.ofmpc.validate();
  controller.neural.validate();
  controller.dwa.validate();
  controller.rpp.validate();
  controller.mppi.validate();
  controller.oracle.validate();
  controller.ofnav_mpc.validate();
  recovery.validateFor(limits.v_max);
}

Scenario::Scenario(ScenarioSpec spec, OccupancyGrid grid,
                   std::vector<std::vector<RecordedTrack>> recorded_tracks)
    : spec_(std::move(spec)), recorded_(std::move(recorded_tracks)) {
  spec_.validate();
  if (recorded_.size() > spec_.obstacles.size()) {
    throw std::invalid_argument("Scenario: more recorded track lists than obstacle groups");
  }
  recorded_.resize(spec_.obstacles.size());
  std::size_t discs = 0;
  for (std::size_t g = 0; g < recorded_.size(); ++g) {
    const bool is_recorded = spec_.obstacles[g].model == MotionModel::Recorded;
    const int n = spec_.obstacles[g].count;
    discs += !is_recorded ? static_cast<std::size_t>(n)
             : n > 0      ? static_cast<std::size_t>(n)
                          : recorded_[g].size();
    if (!is_recorded && !recorded_[g].empty()) {
      throw std::invalid_argument("Scenario: group '" + spec_.obstacles[g].name +
                                  "' is not `recorded` but was given tracks");
    }
    if (is_recorded && recorded_[g].empty()) {
      throw std::invalid_argument("Scenario: recorded group '" + spec_.obstacles[g].name +
                                  "' has no tracks");
    }
    // Asking for more tracks than the file has ran with fewer obstacles than the file says.
    const int count = spec_.obstacles[g].count;
    if (is_recorded && count > static_cast<int>(recorded_[g].size())) {
      throw std::invalid_argument(
          "obstacles[" + std::to_string(g) + "].count: " + std::to_string(count) +
          " tracks asked for, but the recorded file " + spec_.obstacles[g].recorded.file + " has " +
          std::to_string(recorded_[g].size()) + " (count 0 takes every track)");
    }
  }
  if (discs > kMaxScenarioObstacles) {
    throw std::invalid_argument("obstacles: " + std::to_string(discs) +
                                " obstacles in all (the recorded groups' tracks counted) exceed "
                                "the limit of " +
                                std::to_string(kMaxScenarioObstacles));
  }
  PlanningMapOptions mo;
  mo.unknown = spec_.map.unknown;
  mo.inflation_radius_m = spec_.robot_radius_m;
  map_ = std::make_unique<PlanningMap>(std::move(grid), mo);
  world_ = std::make_unique<StaticWorld>(map_->distanceField());
  if (spec_.start_goal.mode == StartGoalMode::Sampled) {
    sampler_ = std::make_unique<StartGoalSampler>(*map_);
  }
  // What only the map can check. A fixed start or goal in a wall, or a route off the map, is a
  // mistake in the file, not an outcome to report run after run as a planning failure.
  const OccupancyGrid& g = map_->grid();
  const auto where = [](const Vec2& p) {
    return "(" + shortNumber(p.x()) + ", " + shortNumber(p.y()) + ")";
  };
  if (spec_.start_goal.mode == StartGoalMode::Fixed) {
    const std::pair<const char*, Vec2> ends[] = {
        {"start", Vec2(spec_.start_goal.start.x, spec_.start_goal.start.y)},
        {"goal", spec_.start_goal.goal}};
    for (const auto& [name, p] : ends) {
      if (!g.worldToCell(p)) {
        throw std::invalid_argument(std::string("start_goal.") + name + ": " + where(p) +
                                    " is outside the map");
      }
      if (!map_->distanceField().isClear(p, spec_.robot_radius_m)) {
        throw std::invalid_argument(std::string("start_goal.") + name + ": " + where(p) +
                                    " is within the robot radius (" +
                                    shortNumber(spec_.robot_radius_m) + " m) of an obstacle");
      }
    }
  }
  for (std::size_t i = 0; i < spec_.obstacles.size(); ++i) {
    const ObstacleGroupSpec& group = spec_.obstacles[i];
    if (group.model != MotionModel::Waypoints) continue;
    for (std::size_t k = 0; k < group.waypoints.size(); ++k) {
      if (!g.worldToCell(group.waypoints[k])) {
        throw std::invalid_argument("obstacles[" + std::to_string(i) + "].waypoints[" +
                                    std::to_string(k) + "]: " + where(group.waypoints[k]) +
                                    " is outside the map");
      }
    }
  }
}

const std::vector<RecordedTrack>& Scenario::recordedTracks(std::size_t group) const {
  return recorded_.at(group);
}

PlannerSettings Scenario::plannerSettings() const {
  PlannerSettings s = spec_.planner;
  s.key_turning_nodes.robot_radius_m = spec_.robot_radius_m;
  return s;
}

namespace {

/// Places one run's obstacles, group by group, from the placement stream; a disc present at
/// t = 0 keeps clear of the robot's start and goal and of every disc placed before it.
class ObstaclePlacer {
 public:
  ObstaclePlacer(const PlanningMap& map, const StaticWorld& world, const Rng& root,
                 const EpisodeConfig& c, std::vector<std::unique_ptr<ObstacleMotion>>& out)
      : map_(map),
        world_(world),
        root_(root),
        placement_(root.split(1)),
        c_(c),
        start_(c.start.x, c.start.y),
        out_(out) {}

  /// Each place*() returns the index in its group of the obstacle that found no free spawn point
  /// within kSpawnAttempts draws, if one did not.

  /// Recorded tracks: a seeded uniform subset of `count` tracks (all if count is 0), started at
  /// a common seeded time offset.
  std::optional<int> placeRecorded(const ObstacleGroupSpec& g,
                                   const std::vector<RecordedTrack>& tracks) {
    std::vector<std::size_t> chosen(tracks.size());
    std::iota(chosen.begin(), chosen.end(), std::size_t{0});
    if (g.count > 0 && static_cast<std::size_t>(g.count) < chosen.size()) {
      // Seeded partial Fisher-Yates: a uniform subset of `count` tracks, kept in id order.
      for (std::size_t i = 0; i < static_cast<std::size_t>(g.count); ++i) {
        const auto j = static_cast<std::size_t>(placement_.uniformInt(
            static_cast<std::int64_t>(i), static_cast<std::int64_t>(chosen.size()) - 1));
        std::swap(chosen[i], chosen[j]);
      }
      chosen.resize(static_cast<std::size_t>(g.count));
      std::sort(chosen.begin(), chosen.end());
    }
    const double t0 =
        g.recorded.start_time_max_s > g.recorded.start_time_min_s
            ? placement_.uniform(g.recorded.start_time_min_s, g.recorded.start_time_max_s)
            : g.recorded.start_time_min_s;
    for (std::size_t ti : chosen) {
      auto motion =
          std::make_unique<RecordedMotion>(tracks[ti], g.radius_m, t0, g.recorded.max_gap_s);
      // A pedestrian already on the robot's start disc at t = 0 is dropped for this run:
      // obstacles never spawn overlapping the robot.
      const ObstacleState& s = motion->state();
      if (s.present && (s.position - start_).norm() < c_.robot_radius_m + g.radius_m) continue;
      if (s.present) placed_.push_back(s);
      out_.push_back(std::move(motion));
      ++index_;
    }
    return std::nullopt;
  }

  /// Waypoint routes: each obstacle at a seeded speed and a seeded start along the route
  /// travelled there and back.
  std::optional<int> placeWaypoints(const ObstacleGroupSpec& g) {
    double route = 0.0;
    for (std::size_t i = 1; i < g.waypoints.size(); ++i) {
      route += (g.waypoints[i] - g.waypoints[i - 1]).norm();
    }
    for (int k = 0; k < g.count; ++k) {
      const double speed = placement_.uniform(g.speed_min_mps, g.speed_max_mps);
      std::unique_ptr<WaypointMotion> motion;
      for (int attempt = 0; attempt < kSpawnAttempts && !motion; ++attempt) {
        auto m = std::make_unique<WaypointMotion>(g.waypoints, speed, g.radius_m,
                                                  placement_.uniform(0.0, 2.0 * route));
        if (clearOfOthers(g, m->state().position)) motion = std::move(m);
      }
      if (!motion) return k;
      placed_.push_back(motion->state());
      out_.push_back(std::move(motion));
      ++index_;
    }
    return std::nullopt;
  }

  /// Linear and random-walk obstacles: a free point of the spawn region, a seeded speed and a
  /// seeded heading (uniform, or across the start-goal line for `crossing`).
  std::optional<int> placeSpawned(const ObstacleGroupSpec& g) {
    const SpawnRegion box = spawnBox(g.spawn, start_, c_.goal);
    for (int k = 0; k < g.count; ++k) {
      const auto acceptable = [&](const Vec2& q) {
        return (g.spawn.near_route_m <= 0.0 ||
                distanceToSegment(q, start_, c_.goal) <= g.spawn.near_route_m) &&
               clearOfOthers(g, q);
      };
      const std::optional<Vec2> p = drawSpawnPoint(map_, box, g.radius_m, acceptable, placement_);
      if (!p) return k;
      ObstacleState s;
      s.position = *p;
      s.radius = g.radius_m;
      const double speed = placement_.uniform(g.speed_min_mps, g.speed_max_mps);
      double heading = placement_.uniform(0.0, 2.0 * kPi);
      if (g.model == MotionModel::Linear && g.heading == HeadingMode::Crossing) {
        const Vec2 d = c_.goal - start_;
        const double side = placement_.uniform01() < 0.5 ? 0.5 * kPi : -0.5 * kPi;
        heading = std::atan2(d.y(), d.x()) + side +
                  placement_.uniform(-g.crossing_spread_rad, g.crossing_spread_rad);
      }
      s.velocity = speed * Vec2(std::cos(heading), std::sin(heading));
      placed_.push_back(s);
      if (g.model == MotionModel::Linear) {
        out_.push_back(std::make_unique<LinearMotion>(world_, s, g.reaction));
      } else {
        RandomWalkParams params = g.random_walk;
        params.speed_min = g.speed_min_mps;
        params.speed_max = g.speed_max_mps;
        // Each walker draws from a stream of its own, named by its index in the run.
        out_.push_back(std::make_unique<RandomWalkMotion>(world_, s, params,
                                                          root_.split(1000 + index_), g.reaction));
      }
      ++index_;
    }
    return std::nullopt;
  }

 private:
  bool clearOfOthers(const ObstacleGroupSpec& g, const Vec2& p) const {
    for (const ObstacleState& o : placed_) {
      if ((p - o.position).norm() < o.radius + g.radius_m + g.spawn.separation_m) return false;
    }
    const double robot_keep = c_.robot_radius_m + g.radius_m + g.spawn.keep_out_m;
    return (p - start_).norm() >= robot_keep && (p - c_.goal).norm() >= robot_keep;
  }

  const PlanningMap& map_;
  const StaticWorld& world_;
  const Rng& root_;
  Rng placement_;
  const EpisodeConfig& c_;
  const Vec2 start_;
  std::vector<std::unique_ptr<ObstacleMotion>>& out_;
  std::vector<ObstacleState> placed_;  // discs present at t = 0, to keep them apart
  std::uint64_t index_ = 0;            // obstacles placed so far, over all groups
};

}  // namespace

EpisodeConfig Scenario::episodeConfig(const Rng& root) const {
  EpisodeConfig c;
  c.dt = spec_.dt;
  c.max_steps = spec_.max_steps;
  c.goal_tolerance_m = spec_.goal_tolerance_m;
  c.robot_radius_m = spec_.robot_radius_m;
  c.limits = spec_.limits;
  c.plan_limits = spec_.plan_limits;
  c.perception = spec_.perception;
  c.perception_seed = root.split(2).next();
  c.recovery = spec_.recovery;
  // A stream of its own, so seeding the planner changes none of the other draws (and the grid
  // planners' runs stay bit-identical).
  c.plan_seed = root.split(3).next();
  return c;
}

InstanceResult Scenario::instantiate(std::uint64_t run_seed) const {
  InstanceResult out;
  EpisodeInstance& inst = out.instance;
  inst.run_seed = run_seed;
  const Rng root(run_seed);
  EpisodeConfig& c = inst.config;
  c = episodeConfig(root);

  if (spec_.start_goal.mode == StartGoalMode::Fixed) {
    c.start = spec_.start_goal.start;
    c.goal = spec_.start_goal.goal;
  } else {
    Rng rng = root.split(0);
    const auto pair = sampler_->sample(spec_.start_goal.sampling, rng);
    if (!pair) {
      out.status = InstanceStatus::NoStartGoal;
      const StartGoalSampling& sg = spec_.start_goal.sampling;
      out.detail = "no start/goal pair satisfies start_goal.min_clearance_m = " +
                   shortNumber(sg.min_clearance_m) +
                   " and min_distance_m = " + shortNumber(sg.min_distance_m) + " in " +
                   std::to_string(sg.max_attempts) + " attempts (max_attempts)";
      return out;
    }
    c.start = pair->first;
    c.goal = pair->second;
  }

  ObstaclePlacer placer(*map_, *world_, root, c, inst.obstacles);
  for (std::size_t gi = 0; gi < spec_.obstacles.size(); ++gi) {
    const ObstacleGroupSpec& g = spec_.obstacles[gi];
    std::optional<int> failed;
    if (g.model == MotionModel::Recorded) {
      failed = placer.placeRecorded(g, recorded_[gi]);
    } else if (g.model == MotionModel::Waypoints) {
      failed = placer.placeWaypoints(g);
    } else {
      failed = placer.placeSpawned(g);
    }
    if (failed) {
      out.status = InstanceStatus::NoSpawnPoint;
      out.detail = "obstacles[" + g.name + "]: no free spawn point for obstacle " +
                   std::to_string(*failed) + " after " + std::to_string(kSpawnAttempts) + " draws";
      inst.obstacles.clear();
      return out;
    }
  }
  return out;
}

std::uint64_t runSeed(std::uint64_t seed, std::uint64_t index) {
  // Two rounds of the splitmix64 finaliser over (seed, index).
  auto mix = [](std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  };
  return mix(mix(seed + 0x9e3779b97f4a7c15ULL) ^ (index * 0xd1b54a32d192ed03ULL + 1));
}

}  // namespace ofnav
