// Neural-OFMPC's keep_turn_in_place option (docs/neural_ofmpc.md, "The controller and its
// shield"). Found on 2026-12-21: with no obstacles at all, on S3's map (1000 runs, seed 1), the
// shipped policy timed out in 6 runs (63, 94, 267, 589, 605, 937), standing still and turning
// back and forth for the rest of the 600 s while OFMPC turned in place: the residual's turn
// cancelled OFMPC's. In run 63 the robot had overshot its goal and faced away; the others
// stalled mid-route, at least 0.23 m from any wall. A first version of the option, which kept
// only the turn in place, exposed a seventh (run 578): at rest 0.01 m from a wall, OFMPC's
// blocked-corridor stop held the nominal turn and the residual cancelled that too, so the
// option keeps that turn as well.
//
// The claims: the six runs stall without the option and reach the goal with it, as does run
// 578; and over 1000 runs of scenarios/static_cluttered.yaml (no dynamic obstacles; seed 2026,
// as the other claims, not the docs' seed 1; without the option 3 of them time out) every run
// with the option does.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>

#include "ofnav/eval/evaluation.hpp"
#include "ofnav/io/model_file.hpp"
#include "ofnav/io/scenario_loader.hpp"

namespace ofnav::eval {
namespace {

const std::string kRoot = OFNAV_SOURCE_DIR;
const char* const kKeep = "controller:\n  neural-ofmpc: {keep_turn_in_place: on}\n";

std::shared_ptr<const ResidualMlp> shippedModel() {
  return std::make_shared<const ResidualMlp>(
      io::loadResidualModel(kRoot + "/models/neural_ofmpc.ofnn"));
}

/// Writes `text` into a fresh file under the temp directory (removed by the fixture).
class TurnInPlaceClaim : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("ofnav_turn_in_place_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    const auto file = dir_ / name;
    std::ofstream(file) << text;
    return file;
  }
  std::filesystem::path dir_;
};

TEST_F(TurnInPlaceClaim, TheStalledEpisodesReachTheGoalWithTheOption) {
  // scenarios/s3.yaml's map and start/goal sampling, without its obstacle groups.
  const std::string empty_s3 =
      "name: s3_empty\n"
      "map:\n"
      "  generator: {kind: random, width_m: 30, height_m: 20, resolution: 0.2, seed: 21, "
      "density: 0.10}\n"
      "start_goal: {mode: sampled, min_clearance_m: 0.5, min_distance_m: 15.0}\n";
  const Scenario s = io::loadScenario(write("s3_empty_keep.yaml", empty_s3 + kKeep));
  const Scenario off = io::loadScenario(write("s3_empty.yaml", empty_s3));
  ASSERT_TRUE(s.spec().controller.neural.keep_turn_in_place);
  ASSERT_FALSE(off.spec().controller.neural.keep_turn_in_place);
  const RunConfig config = parseRunConfig("improved-astar+neural-ofmpc");
  for (const std::size_t run : {63u, 94u, 267u, 589u, 605u, 937u, 578u}) {
    SCOPED_TRACE(run);
    const auto result = runScenarioEpisode(s, config, runSeed(1, run), false, shippedModel());
    EXPECT_EQ(result.metrics.outcome, EpisodeOutcome::Success);
    if (run == 578u) continue;  // it stalled only under the first version of the option
    // Without the option the shipped model stalls in these (so this test sees the fix). A
    // retrained model may stall elsewhere; then these runs must be replaced by its own.
    const auto stalled = runScenarioEpisode(off, config, runSeed(1, run), false, shippedModel());
    EXPECT_EQ(stalled.metrics.outcome, EpisodeOutcome::Timeout);
  }
}

TEST_F(TurnInPlaceClaim, WithTheOptionEveryStaticClutteredRunReachesTheGoal) {
  std::ifstream in(kRoot + "/scenarios/static_cluttered.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_FALSE(text.empty());
  ASSERT_EQ(text.find("\ncontroller:"), std::string::npos) << "the test appends its own block";
  // The scenario names its map relative to itself.
  const std::string key = "file: ../maps/";
  for (auto at = text.find(key); at != std::string::npos; at = text.find(key, at + 1)) {
    text.replace(at, key.size(), "file: " + kRoot + "/maps/");
  }
  const Scenario s = io::loadScenario(write("static_cluttered_keep.yaml", text + kKeep));
  ASSERT_TRUE(s.spec().controller.neural.keep_turn_in_place);
  EvaluationOptions o;
  o.runs = 1000;
  o.seed = 2026;
  o.model = shippedModel();
  const EvaluationResult r = evaluate(s, parseRunConfigs("improved-astar+neural-ofmpc"), o);
  EXPECT_EQ(r.summaries.at(0).success_rate, 1.0)
      << r.summaries.at(0).timeout_rate * 1000 << " timeouts";
  // (Without the option 3 of these 1000 runs time out, runs 54, 148 and 469: measured on
  // 2026-12-21 and documented in docs/experiments/neural_ofmpc_study.md, not re-run here to
  // keep the test short.)
}

}  // namespace
}  // namespace ofnav::eval
