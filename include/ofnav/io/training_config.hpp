// Reads training configurations (`configs/train.yaml`, documented in docs/neural_ofmpc.md):
// the learning loop's parameters and the training scenario files. Strict like the scenario
// loader: unknown keys, wrong types and out-of-range values are errors naming the file, the
// line and the field.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "ofnav/learning/learning_config.hpp"

namespace ofnav::io {

struct TrainingConfigFile {
  LearningConfig config;
  std::vector<std::filesystem::path> scenarios;  ///< resolved against the config's folder

  /// The file's table: LearningConfig's rows, then the scenarios to learn on.
  template <class V>
  void describe(V& v) {
    config.describe(v);
    v.files({"scenarios", "", 0, 0, "training scenario files, relative to the file that lists them",
             true},
            scenarios);
  }
};

/// Throws FormatError.
TrainingConfigFile loadTrainingConfig(const std::filesystem::path& file);

/// The fully resolved training configuration (`--print-config`): every key with the value it
/// takes, defaults included, `base:` merged and scenario files absolute, as a YAML document that
/// loads to the same configuration. `overrides` (dotted key, value) replace what the file says,
/// as the command line's do (`ofnav train --seed`). Throws FormatError.
std::string resolvedTrainingConfigYaml(
    const std::filesystem::path& file,
    const std::vector<std::pair<std::string, std::string>>& overrides = {});

}  // namespace ofnav::io
