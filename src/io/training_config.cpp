#include "ofnav/io/training_config.hpp"

#include <stdexcept>

#include "file_text.hpp"
#include "yaml_reader.hpp"

namespace ofnav::io {

namespace {

using detail::describe;
using Reader = detail::YamlReader;

TrainingConfigFile loadConfig(const std::filesystem::path& file, detail::ResolvedConfig* resolved) {
  // `base:` (yaml_layers.hpp): the file may build on another and give only what differs.
  const detail::LayeredYaml layers = detail::loadLayeredYaml(file, "training config");
  YAML::Node doc = layers.doc;  // non-const: a missing key reads as undefined, not invalid
  if (!doc.IsMap()) {
    throw FormatError(file, "", "expected a map of training keys, got " + describe(doc));
  }
  Reader r(layers);
  r.recordInto(resolved);
  r.checkKeys(doc, "",
              {"episodes", "max_steps", "seed", "planner", "scenarios", "expert", "weights",
               "trainer", "neural"});
  TrainingConfigFile out;
  LearningConfig& c = out.config;
  c.episodes = static_cast<int>(r.integer(doc, "", "episodes", c.episodes, 1, 100000));
  c.max_steps = static_cast<int>(r.integer(doc, "", "max_steps", c.max_steps, 1, 100000000));
  c.seed = r.seed(doc, "", "seed", c.seed);
  c.planner = r.choice(doc, "", "planner", c.planner, {"astar", "sdm-astar", "improved-astar"});
  const YAML::Node sc = doc["scenarios"];
  if (!sc.IsDefined() || !sc.IsSequence() || sc.size() == 0) {
    r.fail("scenarios", sc.IsDefined() ? sc : doc,
           "expected a non-empty list of training scenario files");
  }
  for (std::size_t i = 0; i < sc.size(); ++i) {
    const std::string q = "scenarios[" + std::to_string(i) + "]";
    if (!sc[i].IsScalar() || sc[i].Scalar().empty()) {
      r.fail(q, sc[i], "expected a file name, got " + describe(sc[i]));
    }
    const std::filesystem::path f = sc[i].Scalar();
    out.scenarios.push_back(f.is_absolute() ? f : r.fileOf(sc[i]).parent_path() / f);
    r.record(
        q, YAML::Node(std::filesystem::absolute(out.scenarios.back()).lexically_normal().string()));
  }
  detail::readParams(r, doc["expert"], "expert", c.expert);
  detail::readParams(r, doc["weights"], "weights", c.weights);
  detail::readParams(r, doc["trainer"], "trainer", c.trainer);
  // The controller's own table, as a scenario's controller.neural-ofmpc block.
  detail::readParams(r, doc["neural"], "neural", c.neural);
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    throw FormatError(file, "", e.what());
  }
  return out;
}

}  // namespace

TrainingConfigFile loadTrainingConfig(const std::filesystem::path& file) {
  return loadConfig(file, nullptr);
}

std::string resolvedTrainingConfigYaml(
    const std::filesystem::path& file,
    const std::vector<std::pair<std::string, std::string>>& overrides) {
  detail::ResolvedConfig resolved;
  loadConfig(file, &resolved);
  for (const auto& [key, value] : overrides) resolved.set(key, YAML::Node(value));
  return resolved.yaml();
}

}  // namespace ofnav::io
