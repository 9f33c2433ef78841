#include "ofnav/io/scenario_loader.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

#include "file_text.hpp"
#include "ofnav/io/format_error.hpp"
#include "ofnav/io/map_loader.hpp"
#include "ofnav/io/recorded_trajectories.hpp"
#include "yaml_reader.hpp"

namespace ofnav::io {

namespace {

namespace fs = std::filesystem;
using detail::describe;
using detail::markSuffix;
using detail::parseYamlNumber;
using Reader = detail::YamlReader;

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

constexpr double kBig = 1e9;

MapSpec readMap(const Reader& r, const YAML::Node& node) {
  if (!node.IsDefined()) r.fail("map", node, "missing: give map.file or map.generator");
  r.checkKeys(node, "map", {"file", "generator", "unknown"});
  MapSpec m;
  m.unknown = r.choice(node, "map", "unknown", "occupied", {"occupied", "free"}) == "free"
                  ? UnknownCells::Free
                  : UnknownCells::Occupied;
  const bool has_file = node["file"].IsDefined(), has_gen = node["generator"].IsDefined();
  if (has_file == has_gen) r.fail("map", node, "give exactly one of 'file' and 'generator'");
  if (has_file) {
    m.file = r.file(node, "map", "file").string();
    return m;
  }
  const YAML::Node g = node["generator"];
  const std::string p = "map.generator";
  detail::checkParamKeys<MapGeneratorOptions>(r, g, p);
  if (!g.IsMap()) r.fail(p, g, "expected a map of generator options, got " + describe(g));
  MapGeneratorOptions o;
  detail::readParamValues(r, g, p, o);
  try {
    o.validate();
  } catch (const std::invalid_argument& e) {
    r.fail(p, g, e.what());
  }
  m.generator = o;
  return m;
}

void readRobot(const Reader& r, const YAML::Node& node, ScenarioSpec& s) {
  RobotBlock robot{s.robot_radius_m, s.limits};
  detail::readParams(r, node, "robot", robot);
  s.robot_radius_m = robot.radius_m;
  s.limits = robot.limits;
}

void readStartGoal(const Reader& r, const YAML::Node& node, ScenarioSpec& s) {
  const std::string p = "start_goal";
  const std::vector<std::string_view> sampling = detail::paramKeys<StartGoalSampling>();
  std::vector<std::string_view> keys{"mode", "start", "goal"};
  keys.insert(keys.end(), sampling.begin(), sampling.end());
  r.checkKeys(node, p, keys);
  StartGoalSpec& sg = s.start_goal;
  sg.mode = r.choice(node, p, "mode", "sampled", {"sampled", "fixed"}) == "fixed"
                ? StartGoalMode::Fixed
                : StartGoalMode::Sampled;
  if (sg.mode == StartGoalMode::Fixed) {
    for (std::string_view k : sampling) {
      const YAML::Node n = Reader::child(node, k);
      if (n.IsDefined()) r.fail(p + "." + std::string(k), n, "only applies to mode: sampled");
    }
    const YAML::Node st = node["start"], gl = node["goal"];
    if (!st.IsDefined()) r.fail(p + ".start", node, "missing (mode: fixed needs start and goal)");
    if (!gl.IsDefined()) r.fail(p + ".goal", node, "missing (mode: fixed needs start and goal)");
    sg.goal = r.point(gl, p + ".goal");
    // [x, y] faces the goal; [x, y, yaw_deg] sets the heading.
    if (st.IsSequence() && st.size() == 3) {
      const auto v = r.numbers(st, p + ".start", 3, "[x, y] or [x, y, yaw_deg]");
      sg.start = {v[0], v[1], v[2] * kDegToRad};
    } else {
      if (!st.IsSequence() || st.size() != 2) {
        r.fail(p + ".start", st, "expected [x, y] or [x, y, yaw_deg], got " + describe(st));
      }
      const Vec2 a = r.point(st, p + ".start");
      sg.start = {a.x(), a.y(), std::atan2(sg.goal.y() - a.y(), sg.goal.x() - a.x())};
    }
    return;
  }
  for (const char* k : {"start", "goal"}) {
    if (node[k].IsDefined()) r.fail(p + "." + k, node[k], "only applies to mode: fixed");
  }
  detail::readParamValues(r, node, p, sg.sampling);
}

SpawnRegion readRegion(const Reader& r, const YAML::Node& node, const std::string& p) {
  const auto v = r.numbers(node, p, 4, "[x_min, y_min, x_max, y_max]");
  if (v[2] < v[0] || v[3] < v[1]) {
    r.fail(p, node, "x_max < x_min or y_max < y_min in " + describe(node));
  }
  return {Vec2(v[0], v[1]), Vec2(v[2], v[3])};
}

ObstacleGroupSpec readGroup(const Reader& r, const YAML::Node& node, std::size_t index) {
  const std::string p = "obstacles[" + std::to_string(index) + "]";
  if (!node.IsMap()) r.fail(p, node, "expected a map describing a group, got " + describe(node));
  r.checkKeys(node, p,
              {"name", "model", "count", "speed_mps", "radius_m", "spawn", "heading",
               "crossing_spread_deg", "random_walk", "waypoints", "recorded", "reaction"});
  ObstacleGroupSpec g;
  g.name = r.string(node, p, "name", "group" + std::to_string(index));
  if (!node["model"].IsDefined()) r.fail(p + ".model", node, "missing");
  g.model = *motionModelFromString(
      r.choice(node, p, "model", "linear", {"linear", "random_walk", "waypoints", "recorded"}));
  const bool recorded = g.model == MotionModel::Recorded;
  g.count =
      static_cast<int>(r.integer(node, p, "count", recorded ? 0 : 1, recorded ? 0 : 1, 10000));
  // Random walks share RandomWalkParams' speed limit (10 m/s); the others allow 20 m/s.
  // (Each key below is read only for the models it applies to, so that the resolved
  // configuration, --print-config, reads back.)
  if (!recorded) {
    const auto speed = r.range(node, p, "speed_mps", {g.speed_min_mps, g.speed_max_mps},
                               g.model == MotionModel::Waypoints ? 1e-3 : 0.0,
                               g.model == MotionModel::RandomWalk ? 10.0 : 20.0);
    g.speed_min_mps = speed.first;
    g.speed_max_mps = speed.second;
  }
  g.radius_m = r.number(node, p, "radius_m", g.radius_m, 0.01, 10);

  const auto onlyFor = [&](const char* key, MotionModel model) {
    if (node[key].IsDefined() && g.model != model) {
      r.fail(p + "." + key, node[key],
             "only applies to model: " + std::string(toString(model)) + " (this group is " +
                 std::string(toString(g.model)) + ")");
    }
  };
  onlyFor("heading", MotionModel::Linear);
  onlyFor("crossing_spread_deg", MotionModel::Linear);
  onlyFor("random_walk", MotionModel::RandomWalk);
  onlyFor("waypoints", MotionModel::Waypoints);
  onlyFor("recorded", MotionModel::Recorded);
  if (node["reaction"].IsDefined() &&
      (g.model == MotionModel::Waypoints || g.model == MotionModel::Recorded)) {
    r.fail(p + ".reaction", node["reaction"],
           "only applies to model: linear or random_walk (this group is " +
               std::string(toString(g.model)) + ", replayed as given)");
  }
  if (g.model == MotionModel::Linear || g.model == MotionModel::RandomWalk) {
    g.reaction = *obstacleReactionFromString(
        r.choice(node, p, "reaction", "none", {"none", "reflect", "yield"}));
  }
  if (recorded) {
    for (const char* k : {"speed_mps", "spawn"}) {
      if (node[k].IsDefined()) {
        r.fail(p + "." + k, node[k], "does not apply to model: recorded (the file sets it)");
      }
    }
  }

  const YAML::Node sp = node["spawn"];
  r.checkKeys(sp, p + ".spawn", {"region", "near_route_m", "keep_out_m", "separation_m"});
  if (!recorded) {
    const std::string q = p + ".spawn";
    if (sp.IsDefined() && sp["region"].IsDefined()) {
      g.spawn.region = readRegion(r, sp["region"], q + ".region");
    }
    g.spawn.near_route_m = r.number(sp, q, "near_route_m", g.spawn.near_route_m, 0, kBig);
    g.spawn.keep_out_m = r.number(sp, q, "keep_out_m", g.spawn.keep_out_m, 0, kBig);
    g.spawn.separation_m = r.number(sp, q, "separation_m", g.spawn.separation_m, 0, kBig);
  }
  if (g.model == MotionModel::Linear) {
    g.heading = r.choice(node, p, "heading", "uniform", {"uniform", "crossing"}) == "crossing"
                    ? HeadingMode::Crossing
                    : HeadingMode::Uniform;
    g.crossing_spread_rad =
        r.number(node, p, "crossing_spread_deg", g.crossing_spread_rad / kDegToRad, 0, 180) *
        kDegToRad;
  }

  if (g.model == MotionModel::RandomWalk) {
    detail::readParams(r, Reader::child(node, "random_walk"), p + ".random_walk", g.random_walk);
  }

  if (g.model == MotionModel::Waypoints) {
    const YAML::Node wp = node["waypoints"];
    const std::string q = p + ".waypoints";
    if (!wp.IsDefined()) r.fail(q, node, "missing (model: waypoints needs a route)");
    if (!wp.IsSequence() || wp.size() < 2) {
      r.fail(q, wp, "expected a route of at least 2 points [[x, y], ...], got " + describe(wp));
    }
    for (std::size_t i = 0; i < wp.size(); ++i) {
      g.waypoints.push_back(r.point(wp[i], q + "[" + std::to_string(i) + "]"));
    }
  }

  if (recorded) {
    const YAML::Node rec = node["recorded"];
    const std::string q = p + ".recorded";
    if (!rec.IsDefined()) r.fail(q, node, "missing (model: recorded needs recorded.file)");
    r.checkKeys(rec, q,
                {"file", "seconds_per_frame_id", "offset", "rotation_deg", "scale", "start_time_s",
                 "max_gap_s"});
    RecordedSpec& o = g.recorded;
    o.file = r.file(rec, q, "file").string();
    o.seconds_per_frame_id =
        r.number(rec, q, "seconds_per_frame_id", o.seconds_per_frame_id, 1e-6, 1e6);
    o.transform.offset = r.point(rec, q, "offset", o.transform.offset);
    o.transform.rotation = r.number(rec, q, "rotation_deg", 0.0, -360, 360) * kDegToRad;
    o.transform.scale = r.number(rec, q, "scale", 1.0, 1e-6, 1e6);
    const auto t = r.range(rec, q, "start_time_s", {0.0, 0.0}, 0.0, kBig);
    o.start_time_min_s = t.first;
    o.start_time_max_s = t.second;
    o.max_gap_s = r.number(rec, q, "max_gap_s", o.max_gap_s, 0, kBig);
  }
  try {
    g.validate();
  } catch (const std::invalid_argument& e) {
    r.fail(p, node, e.what());
  }
  return g;
}

void readPlanner(const Reader& r, const YAML::Node& node, ScenarioSpec& s) {
  const std::string p = "planner";
  r.checkKeys(node, p,
              {"connectivity", "dense_spacing_m", "max_time_s", "max_expansions", "sdm",
               "key_turning_nodes", "rrt_star"});
  PlannerSettings& o = s.planner;
  const auto connectivity =
      r.integer(node, p, "connectivity", o.connectivity == Connectivity::Four ? 4 : 8, 4, 8);
  if (connectivity != 4 && connectivity != 8) {
    r.fail(p + ".connectivity", node["connectivity"],
           "expected 4 or 8, got " + describe(node["connectivity"]));
  }
  o.connectivity = connectivity == 4 ? Connectivity::Four : Connectivity::Eight;
  o.dense_spacing_m = r.number(node, p, "dense_spacing_m", o.dense_spacing_m, 1e-3, 100);
  s.plan_limits.max_time_s =
      r.numberOrInfinity(node, p, "max_time_s", s.plan_limits.max_time_s, 1e-6);
  s.plan_limits.max_expansions = static_cast<std::size_t>(
      r.integer(node, p, "max_expansions", static_cast<std::int64_t>(s.plan_limits.max_expansions),
                1, std::int64_t{1} << 50));
  detail::readParams(r, Reader::child(node, "sdm"), p + ".sdm", o.sdm);
  detail::readParams(r, Reader::child(node, "key_turning_nodes"), p + ".key_turning_nodes",
                     o.key_turning_nodes);
  detail::readParams(r, Reader::child(node, "rrt_star"), p + ".rrt_star", o.rrt_star);
}

/// `controller.<name>`: each controller's parameters, read through its table
/// (common/parameters.hpp), under the factory's name; the struct's validate() then checks what
/// spans fields.
void readController(const Reader& r, const YAML::Node& node, ScenarioSpec& s) {
  const std::string p = "controller";
  r.checkKeys(node, p, {"ofmpc", "neural-ofmpc", "dwa", "rpp", "mppi", "oracle"});
  ControllerSettings& c = s.controller;
  const auto read = [&](const char* name, auto& params) {
    const YAML::Node n = Reader::child(node, name);
    const std::string q = p + "." + name;
    detail::readParams(r, n, q, params);
    try {
      params.validate();
    } catch (const std::invalid_argument& e) {
      r.fail(q, n, e.what());
    }
  };
  read("ofmpc", c.ofmpc);
  read("neural-ofmpc", c.neural);
  read("dwa", c.dwa);
  read("rpp", c.rpp);
  read("mppi", c.mppi);
  read("oracle", c.oracle);
}

/// `recovery:` (sim/recovery.hpp): replanning around obstacles standing next to a blocked robot.
void readRecovery(const Reader& r, const YAML::Node& n, ScenarioSpec& s) {
  const std::string q = "recovery";
  detail::checkParamKeys<RecoveryOptions>(r, n, q);
  // A block that configures the recovery must say whether it is on: settings under an omitted
  // `enabled` would otherwise be ignored without a word.
  if (n.IsDefined() && !n.IsNull() && !n["enabled"].IsDefined()) {
    r.fail(q, n, "missing 'enabled: on' or 'enabled: off' (the other keys would be ignored)");
  }
  detail::readParams(r, n, q, s.recovery);
}

}  // namespace

namespace {

ScenarioSpec parseSpec(const fs::path& file, detail::ResolvedConfig* resolved) {
  // `base:` (yaml_layers.hpp): the file may build on another and give only what differs.
  const detail::LayeredYaml layers = detail::loadLayeredYaml(file, "scenario");
  YAML::Node doc = layers.doc;  // non-const: a missing key reads as undefined, not invalid
  Reader r(layers);
  r.recordInto(resolved);
  if (!doc.IsMap()) {
    throw FormatError(file, "", "expected a map of scenario keys, got " + describe(doc));
  }
  r.checkKeys(doc, "",
              {"name", "description", "map", "dt", "max_steps", "goal_tolerance_m", "robot",
               "start_goal", "obstacles", "perception", "planner", "controller", "recovery"});
  ScenarioSpec s;
  s.name = r.string(doc, "", "name", file.stem().string());
  s.description = r.string(doc, "", "description", "");
  s.map = readMap(r, doc["map"]);
  s.dt = r.number(doc, "", "dt", s.dt, 1e-4, 10);
  s.max_steps = static_cast<int>(r.integer(doc, "", "max_steps", s.max_steps, 1, 100'000'000));
  s.goal_tolerance_m = r.number(doc, "", "goal_tolerance_m", s.goal_tolerance_m, 0, 100);
  readRobot(r, doc["robot"], s);
  readStartGoal(r, doc["start_goal"], s);
  const YAML::Node obs = doc["obstacles"];
  if (obs.IsDefined() && !obs.IsNull()) {
    if (!obs.IsSequence()) {
      r.fail("obstacles", obs, "expected a list of obstacle groups, got " + describe(obs));
    }
    for (std::size_t i = 0; i < obs.size(); ++i) s.obstacles.push_back(readGroup(r, obs[i], i));
  }
  detail::readParams(r, doc["perception"], "perception", s.perception);
  readPlanner(r, doc["planner"], s);
  readController(r, doc["controller"], s);
  readRecovery(r, doc["recovery"], s);
  try {
    s.validate();
  } catch (const std::invalid_argument& e) {
    throw FormatError(file, "", e.what());
  }
  return s;
}

}  // namespace

ScenarioSpec parseScenarioSpec(const fs::path& file) {
  return parseSpec(file, nullptr);
}

std::string resolvedScenarioYaml(const fs::path& file) {
  detail::ResolvedConfig resolved;
  parseSpec(file, &resolved);
  return resolved.yaml();
}

Scenario loadScenario(const fs::path& file) {
  ScenarioSpec spec = parseScenarioSpec(file);
  // A broken map or recorded file is named by its own error; the scenario and the field that
  // refer to it go in front, so the user knows which scenario to fix.
  const auto referenced = [&](const std::string& field, auto&& load) {
    try {
      return load();
    } catch (const FormatError& e) {
      throw FormatError(file, "field '" + field + "'", e.what());
    }
  };
  OccupancyGrid grid = spec.map.generator
                           ? generateMap(*spec.map.generator)
                           : referenced("map.file", [&] { return loadMap(spec.map.file); });
  std::vector<std::vector<RecordedTrack>> tracks(spec.obstacles.size());
  for (std::size_t g = 0; g < spec.obstacles.size(); ++g) {
    const ObstacleGroupSpec& group = spec.obstacles[g];
    if (group.model != MotionModel::Recorded) continue;
    tracks[g] = referenced("obstacles[" + std::to_string(g) + "].recorded.file", [&] {
      return loadRecordedTrajectories(group.recorded.file, group.recorded.seconds_per_frame_id,
                                      group.recorded.transform);
    });
  }
  try {
    return Scenario(std::move(spec), std::move(grid), std::move(tracks));
  } catch (const std::invalid_argument& e) {
    throw FormatError(file, "", e.what());
  }
}

}  // namespace ofnav::io
