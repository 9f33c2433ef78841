// The fully resolved configuration (`--print-config`, io::resolvedScenarioYaml and
// io::resolvedTrainingConfigYaml): it names every key with the value the loader takes, defaults
// included, and it is a file the loader reads back to the same configuration, for every shipped
// scenario and training configuration.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "io_test_util.hpp"
#include "ofnav/control/mppi.hpp"
#include "ofnav/io/scenario_loader.hpp"
#include "ofnav/io/training_config.hpp"
#include "ofnav/sim/recovery.hpp"

namespace ofnav::io {
namespace {

namespace fs = std::filesystem;
using test::TempDir;
using test::writeFile;

std::vector<fs::path> yamlFiles(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".yaml") out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Printed, written to another folder and printed again, every shipped scenario gives the same
// text: the printed file names every value explicitly (file names absolute, the name written
// out), so it reads back to the same configuration wherever it is.
TEST(ResolvedConfig, EveryShippedScenarioReadsBackToItself) {
  TempDir tmp;
  std::vector<fs::path> files = yamlFiles(fs::path(OFNAV_SOURCE_DIR) / "scenarios");
  for (const auto& f : yamlFiles(fs::path(OFNAV_SOURCE_DIR) / "scenarios/train")) {
    files.push_back(f);
  }
  ASSERT_GE(files.size(), 17u);  // 14 shipped scenarios, the 3 training scenarios
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    const std::string once = resolvedScenarioYaml(f);
    const fs::path copy = writeFile(tmp / "copy.yaml", once);
    EXPECT_EQ(resolvedScenarioYaml(copy), once);
    // Same spec, field by field where it matters for a run.
    const ScenarioSpec a = parseScenarioSpec(f), b = parseScenarioSpec(copy);
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.dt, b.dt);
    EXPECT_EQ(a.max_steps, b.max_steps);
    EXPECT_EQ(a.obstacles.size(), b.obstacles.size());
    EXPECT_EQ(a.recovery.enabled, b.recovery.enabled);
    EXPECT_EQ(a.controller.mppi.batch_size, b.controller.mppi.batch_size);
  }
}

// Keys a file leaves out are printed with the struct's defaults.
TEST(ResolvedConfig, KeysLeftOutArePrintedWithTheirDefaults) {
  TempDir tmp;
  const fs::path f = writeFile(tmp / "s.yaml",
                               "name: t\n"
                               "map: {generator: {kind: random, width_m: 10, height_m: 10}}\n"
                               "controller: {mppi: {batch_size: 500}}\n");
  const YAML::Node doc = YAML::Load(resolvedScenarioYaml(f));
  // Written in the file.
  EXPECT_EQ(doc["controller"]["mppi"]["batch_size"].as<int>(), 500);
  // Not written: MppiParams{}, RecoveryOptions{} and the scenario's own defaults.
  EXPECT_EQ(doc["controller"]["mppi"]["time_steps"].as<int>(), MppiParams{}.time_steps);
  EXPECT_EQ(doc["controller"]["mppi"]["temperature"].as<double>(), MppiParams{}.temperature);
  EXPECT_EQ(doc["recovery"]["enabled"].as<std::string>(), "off");
  EXPECT_EQ(doc["recovery"]["blocked_after_s"].as<double>(), RecoveryOptions{}.blocked_after_s);
  EXPECT_EQ(doc["dt"].as<double>(), ScenarioSpec{}.dt);
  EXPECT_EQ(doc["start_goal"]["mode"].as<std::string>(), "sampled");
  EXPECT_EQ(doc["map"]["generator"]["seed"].as<std::string>(), "1");
  // Nothing the loader would refuse: no base:, no key for another model or mode.
  EXPECT_FALSE(doc["base"].IsDefined());
  EXPECT_FALSE(doc["start_goal"]["start"].IsDefined());
}

// Keys that apply only to some obstacle models are printed only for those.
TEST(ResolvedConfig, ModelSpecificKeysOnlyForTheirModel) {
  TempDir tmp;
  const fs::path f = writeFile(tmp / "s.yaml",
                               "name: t\n"
                               "map: {generator: {kind: random, width_m: 10, height_m: 10}}\n"
                               "obstacles:\n"
                               "  - {model: linear, count: 1}\n"
                               "  - {model: random_walk, count: 1}\n"
                               "  - {model: waypoints, count: 1, waypoints: [[1, 1], [8, 8]]}\n");
  const std::string once = resolvedScenarioYaml(f);
  const YAML::Node obs = YAML::Load(once)["obstacles"];
  ASSERT_EQ(obs.size(), 3u);
  EXPECT_TRUE(obs[0]["heading"].IsDefined());
  EXPECT_FALSE(obs[0]["random_walk"].IsDefined());
  EXPECT_TRUE(obs[1]["random_walk"].IsDefined());
  EXPECT_FALSE(obs[1]["heading"].IsDefined());
  EXPECT_FALSE(obs[2]["reaction"].IsDefined());
  EXPECT_EQ(obs[2]["waypoints"][1][0].as<double>(), 8.0);
  EXPECT_EQ(resolvedScenarioYaml(writeFile(tmp / "copy.yaml", once)), once);
}

// Numbers print in their shortest exact form: 0.1 stays 0.1, and a value with no short form
// keeps every digit it needs to read back bit-identical.
TEST(ResolvedConfig, NumbersReadBackBitIdentical) {
  TempDir tmp;
  const fs::path f = writeFile(tmp / "s.yaml",
                               "name: t\n"
                               "map: {generator: {kind: random, width_m: 10, height_m: 10}}\n"
                               "dt: 0.1\n"
                               "robot: {omega_max: 0.3490658503988659}\n");
  const std::string once = resolvedScenarioYaml(f);
  EXPECT_NE(once.find("dt: 0.1\n"), std::string::npos) << once;
  const ScenarioSpec a = parseScenarioSpec(f);
  const ScenarioSpec b = parseScenarioSpec(writeFile(tmp / "copy.yaml", once));
  EXPECT_EQ(a.limits.omega_max, b.limits.omega_max);  // exact, not near
  EXPECT_EQ(b.limits.omega_max, 0.3490658503988659);
}

TEST(ResolvedConfig, EveryShippedTrainingConfigReadsBackToItself) {
  TempDir tmp;
  const std::vector<fs::path> files = yamlFiles(fs::path(OFNAV_SOURCE_DIR) / "configs");
  ASSERT_GE(files.size(), 1u);  // configs/train.yaml
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    const std::string once = resolvedTrainingConfigYaml(f);
    const fs::path copy = writeFile(tmp / "copy.yaml", once);
    EXPECT_EQ(resolvedTrainingConfigYaml(copy), once);
    const TrainingConfigFile a = loadTrainingConfig(f), b = loadTrainingConfig(copy);
    EXPECT_EQ(a.scenarios.size(), b.scenarios.size());
    EXPECT_EQ(a.config.expert.alphas, b.config.expert.alphas);
    EXPECT_EQ(a.config.trainer.learning_rate, b.config.trainer.learning_rate);
  }
}

// The command line's overrides (`ofnav train --seed 7 --episodes 3`) replace the file's values.
TEST(ResolvedConfig, TrainingOverridesReplaceTheFilesValues) {
  const fs::path f = fs::path(OFNAV_SOURCE_DIR) / "configs/train.yaml";
  const YAML::Node doc =
      YAML::Load(resolvedTrainingConfigYaml(f, {{"seed", "7"}, {"episodes", "3"}}));
  EXPECT_EQ(doc["seed"].as<int>(), 7);
  EXPECT_EQ(doc["episodes"].as<int>(), 3);
  EXPECT_TRUE(doc["expert"]["alphas"].IsSequence());
}

}  // namespace
}  // namespace ofnav::io
