// Training configurations: the shipped one loads with its documented values; errors name the
// file, the line and the field.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "io_test_util.hpp"
#include "ofnav/io/training_config.hpp"

namespace ofnav::io {
namespace {

using test::formatErrorOf;
using test::TempDir;
using test::writeFile;
using ::testing::HasSubstr;

TEST(TrainingConfig, TheShippedConfigHasThePapersTrainingParameters) {
  const TrainingConfigFile f =
      loadTrainingConfig(std::string(OFNAV_SOURCE_DIR) + "/configs/train.yaml");
  EXPECT_EQ(f.config.episodes, 50);            // paper §VI-B
  EXPECT_EQ(f.config.trainer.epochs, 20);      // paper §VI-B
  EXPECT_EQ(f.config.trainer.batch_size, 64);  // paper §VI-B
  EXPECT_DOUBLE_EQ(f.config.trainer.learning_rate, 1e-3);
  EXPECT_DOUBLE_EQ(f.config.trainer.validation_fraction, 0.2);
  EXPECT_EQ(f.config.expert.alphas.size(), 9u);
  EXPECT_EQ(f.config.expert.omega_candidates, 11);
  EXPECT_EQ(f.config.neural.features.set, FeatureSet::Lookahead);  // docs/neural_ofmpc.md
  ASSERT_EQ(f.scenarios.size(), 3u);
  for (const auto& s : f.scenarios) EXPECT_TRUE(std::filesystem::exists(s)) << s;
}

TEST(TrainingConfig, AConfigBuildsOnAnotherWithBase) {
  // `base:` as in a scenario file (docs/file_formats.md): the base's values, then the keys the
  // file sets, block by block.
  TempDir dir;
  writeFile(dir / "a.yaml",
            "scenarios: [x.yaml]\nepisodes: 7\nexpert: {horizon_steps: 30, w_progress: 1}\n");
  const auto b = writeFile(dir / "b.yaml", "base: a.yaml\nexpert: {w_progress: 2}\n");
  const TrainingConfigFile f = loadTrainingConfig(b);
  EXPECT_EQ(f.config.episodes, 7);
  EXPECT_EQ(f.config.expert.horizon_steps, 30);
  EXPECT_EQ(f.config.expert.w_progress, 2.0);
  ASSERT_EQ(f.scenarios.size(), 1u);
  EXPECT_EQ(f.scenarios[0].filename(), "x.yaml");
}

TEST(TrainingConfig, TheFeatureSetIsSelectable) {
  TempDir dir;
  const auto file =
      writeFile(dir / "t.yaml", "scenarios: [a.yaml]\nneural: {features: {set: table}}\n");
  EXPECT_EQ(loadTrainingConfig(file).config.neural.features.set, FeatureSet::Table);
}

TEST(TrainingConfig, TheControllersOptionsAreReadForThePolicyThatDrives) {
  // The policy drives the learning episodes, so its runtime options belong to the config too.
  TempDir dir;
  const auto on = writeFile(dir / "on.yaml",
                            "scenarios: [a.yaml]\n"
                            "neural: {shield_enabled: off}\n");
  const auto c = loadTrainingConfig(on).config;
  EXPECT_FALSE(c.neural.shield_enabled);
  const auto plain = writeFile(dir / "plain.yaml", "scenarios: [a.yaml]\n");
  EXPECT_TRUE(loadTrainingConfig(plain).config.neural.shield_enabled);
  const auto bad =
      writeFile(dir / "bad.yaml", "scenarios: [a.yaml]\nneural: {shield_enabled: yes}\n");
  try {
    loadTrainingConfig(bad);
    FAIL() << "accepted";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), HasSubstr("field 'neural.shield_enabled' (line 2): expected one of "
                                    "on, off, got 'yes'"));
  }
}

TEST(TrainingConfig, TheExpertsDwellIsReadAndChecked) {
  TempDir dir;
  const auto file = writeFile(dir / "t.yaml", "scenarios: [a.yaml]\nexpert: {dwell_steps: 30}\n");
  EXPECT_EQ(loadTrainingConfig(file).config.expert.dwell_steps, 30);
  const auto negative =
      writeFile(dir / "n.yaml", "scenarios: [a.yaml]\nexpert: {dwell_steps: -1}\n");
  EXPECT_THAT(formatErrorOf([&] { loadTrainingConfig(negative); }),
              HasSubstr("field 'expert.dwell_steps' (line 2): '-1' is outside the allowed range"));
}

TEST(TrainingConfig, ErrorsNameTheFieldLineAndValue) {
  TempDir dir;
  const auto bad = [&](const std::string& text) {
    const auto file = writeFile(dir / "t.yaml", text);
    return formatErrorOf([&] { loadTrainingConfig(file); });
  };
  EXPECT_THAT(bad("scenarios: [a.yaml]\nepochs: 3\n"),
              HasSubstr("line 2: unknown key 'epochs' at the top level"));
  EXPECT_THAT(bad("scenarios: [a.yaml]\ntrainer: {epochs: 0}\n"),
              HasSubstr("field 'trainer.epochs' (line 2): '0' is outside the allowed range"));
  EXPECT_THAT(bad("episodes: 5\n"), HasSubstr("field 'scenarios'"));
  EXPECT_THAT(bad("scenarios: [a.yaml]\nexpert: {alphas: [0.5, 3]}\n"),
              HasSubstr("field 'expert.alphas[1]' (line 2): '3' is outside [0, 2]"));
  EXPECT_THAT(bad("scenarios: [a.yaml]\nexpert: {screening: magic}\n"),
              HasSubstr("expected one of contact, dsafe, escape, got 'magic'"));
  EXPECT_THAT(bad("scenarios: [a.yaml]\nneural: {features: {set: paper}}\n"),
              HasSubstr("field 'neural.features.set' (line 2): expected one of table, "
                        "lookahead, got 'paper'"));
  // The neural block is the controller's own table, as in a scenario's controller block.
  EXPECT_THAT(bad("scenarios: [a.yaml]\nneural: {shield_horizon_steps: 3}\n"),
              HasSubstr("unknown key 'shield_horizon_steps' in 'neural' (known: "
                        "shield_enabled, shield, features)"));
  EXPECT_THAT(bad("scenarios: [a.yaml]\nplanner: rrt\n"),
              HasSubstr("field 'planner' (line 2): expected one of astar, sdm-astar"));
}

}  // namespace
}  // namespace ofnav::io
