// Reads training configurations (`configs/train.yaml`, documented in docs/neural_ofmpc.md):
// the learning loop's parameters and the training scenario files. Strict like the scenario
// loader: unknown keys, wrong types and out-of-range values are errors naming the file, the
// line and the field.
#pragma once

#include <filesystem>
#include <vector>

#include "ofnav/learning/learning_config.hpp"

namespace ofnav::io {

struct TrainingConfigFile {
  LearningConfig config;
  std::vector<std::filesystem::path> scenarios;  ///< resolved against the config's folder
};

/// Throws FormatError.
TrainingConfigFile loadTrainingConfig(const std::filesystem::path& file);

}  // namespace ofnav::io
