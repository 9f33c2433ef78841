#include "ofnav/io/scenario_loader.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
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
using Reader = detail::YamlReader;

MapSpec readMap(const Reader& r, const YAML::Node& node) {
  if (!node.IsDefined()) r.fail("map", node, "missing: give map.file or map.generator");
  detail::checkParamKeys<MapSpec>(r, node, "map");
  if (node["file"].IsDefined() == node["generator"].IsDefined()) {
    r.fail("map", node, "give exactly one of 'file' and 'generator'");
  }
  MapSpec m;
  detail::readParamValues(r, node, "map", m);
  if (m.generator) {
    try {
      m.generator->validate();
    } catch (const std::invalid_argument& e) {
      r.fail("map.generator", node["generator"], e.what());
    }
  }
  return m;
}

/// The keys of every variant of a table whose rows depend on one choice (an obstacle group's
/// model, start_goal's mode), and which variants each applies to.
struct VariantKeys {
  std::vector<std::string_view> all;
  std::vector<std::vector<std::string_view>> variants;  ///< per key of `all`
  /// "linear", "linear or random_walk", "linear, random_walk or waypoints".
  std::string variantsOf(std::size_t key) const {
    std::string out;
    const auto& m = variants[key];
    for (std::size_t i = 0; i < m.size(); ++i) {
      out += (i == 0 ? "" : i + 1 == m.size() ? " or " : ", ") + std::string(m[i]);
    }
    return out;
  }
};

template <class Spec>
std::vector<std::string_view> tableKeys(Spec spec) {
  detail::ParamKeys visit;
  spec.describe(visit);
  return visit.keys;
}

/// `make(choice)` is the spec of one variant.
template <class E, class Make>
VariantKeys variantKeys(std::span<const ParamChoice<E>> choices, Make make) {
  VariantKeys k;
  for (const auto& c : choices) {
    for (std::string_view key : tableKeys(make(c.value))) {
      const auto it = std::find(k.all.begin(), k.all.end(), key);
      if (it == k.all.end()) {
        k.all.push_back(key);
        k.variants.push_back({c.name});
      } else {
        k.variants[static_cast<std::size_t>(it - k.all.begin())].push_back(c.name);
      }
    }
  }
  return k;
}

/// Reads the choice `selector` of a table whose rows depend on it, after rejecting keys of no
/// variant; a key of another variant's rows is an error naming the variants it applies to
/// ("only applies to model: linear (this group is random_walk)"). Returns the defaults of the
/// chosen variant (`make(choice)`), whose values the caller then reads.
template <class E, class Make>
auto readVariant(const Reader& r, const YAML::Node& node, const std::string& p,
                 const VariantKeys& keys, std::span<const ParamChoice<E>> choices,
                 const ParamInfo& selector, E value, Make make, std::string_view noun) {
  r.checkKeys(node, p, keys.all);
  detail::ParamReader(r, node, p).choice(selector, value, choices);
  auto spec = make(value);
  const std::vector<std::string_view> own = tableKeys(spec);
  for (std::size_t k = 0; k < keys.all.size(); ++k) {
    const YAML::Node n = Reader::child(node, keys.all[k]);
    if (n.IsDefined() && std::find(own.begin(), own.end(), keys.all[k]) == own.end()) {
      r.fail(p + "." + std::string(keys.all[k]), n,
             "only applies to " + std::string(selector.name) + ": " + keys.variantsOf(k) +
                 " (this " + std::string(noun) + " is " + std::string(choiceName(value, choices)) +
                 ")");
    }
  }
  return spec;
}

void readRobot(const Reader& r, const YAML::Node& node, ScenarioSpec& s) {
  RobotBlock robot{s.robot_radius_m, s.limits};
  detail::readParams(r, node, "robot", robot);
  s.robot_radius_m = robot.radius_m;
  s.limits = robot.limits;
}

void readStartGoal(const Reader& r, const YAML::Node& node, ScenarioSpec& s) {
  const auto modes = std::span<const ParamChoice<StartGoalMode>>(StartGoalSpec::kModes);
  static const VariantKeys keys = variantKeys(modes, StartGoalSpec::forMode);
  const std::string p = "start_goal";
  s.start_goal = readVariant(r, node, p, keys, modes, {"mode", "", 0, 0, ""},
                             StartGoalMode::Sampled, StartGoalSpec::forMode, "block");
  detail::readParamValues(r, node, p, s.start_goal);
}

/// One obstacle group, through the table of its model (ObstacleGroupSpec::describe).
ObstacleGroupSpec readGroup(const Reader& r, const YAML::Node& node, std::size_t index) {
  const auto models = std::span<const ParamChoice<MotionModel>>(kMotionModels);
  static const VariantKeys keys = variantKeys(models, ObstacleGroupSpec::forModel);
  const std::string p = "obstacles[" + std::to_string(index) + "]";
  if (!node.IsMap()) r.fail(p, node, "expected a map describing a group, got " + describe(node));
  ObstacleGroupSpec g = readVariant(r, node, p, keys, models, {"model", "", 0, 0, "", true},
                                    MotionModel::Linear, ObstacleGroupSpec::forModel, "group");
  g.name = "group" + std::to_string(index);
  detail::readParamValues(r, node, p, g);
  try {
    g.validate();
  } catch (const std::invalid_argument& e) {
    r.fail(p, node, e.what());
  }
  return g;
}

void readPlanner(const Reader& r, const YAML::Node& node, ScenarioSpec& s) {
  PlannerBlock planner{s.planner, s.plan_limits};
  detail::readParams(r, node, "planner", planner);
  s.planner = planner.settings;
  s.plan_limits = planner.limits;
}

/// Runs each group's validate(), naming the group's file, path and line on failure.
class ValidateGroups {
 public:
  ValidateGroups(const Reader& r, const YAML::Node& node, std::string path)
      : r_(r), node_(node), path_(std::move(path)) {}
  template <class P>
  void group(const ParamInfo& info, P& params) {
    try {
      params.validate();
    } catch (const std::invalid_argument& e) {
      r_.fail(Reader::join(path_, info.name), Reader::child(node_, info.name), e.what());
    }
  }

 private:
  const Reader& r_;
  YAML::Node node_;
  std::string path_;
};

/// `controller.<name>`: each controller's parameters through its table (ControllerSettings),
/// under the factory's name; each struct's validate() then checks what spans fields.
void readController(const Reader& r, const YAML::Node& node, ScenarioSpec& s) {
  detail::readParams(r, node, "controller", s.controller);
  ValidateGroups validate(r, node, "controller");
  s.controller.describe(validate);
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
  // The scalar keys (ScenarioSpec's table), then one block per table.
  std::vector<std::string_view> keys = detail::paramKeys<ScenarioSpec>();
  for (std::string_view block : {"map", "robot", "start_goal", "obstacles", "perception", "planner",
                                 "controller", "recovery"}) {
    keys.push_back(block);
  }
  r.checkKeys(doc, "", keys);
  ScenarioSpec s;
  s.name = file.stem().string();
  detail::readParamValues(r, doc, "", s);
  s.map = readMap(r, doc["map"]);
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
