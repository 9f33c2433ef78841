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
  TrainingConfigFile out;
  detail::readParams(r, doc, "", out);
  LearningConfig& c = out.config;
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
