// The statistical claim of the paper's Table II for the shipped model (issue 4, §7): on a small
// scenario it was not trained on, over 40 paired seeds, Improved A*-Neural-OFMPC succeeds at
// least as often as Improved A*-OFMPC and takes fewer steps on average. The scenario,
// scenarios/small_traffic.yaml, was written before the shipped model was evaluated on it, and
// the seed is the one TableIClaim uses.
#include <gtest/gtest.h>

#include <memory>

#include "ofnav/eval/evaluation.hpp"
#include "ofnav/io/model_file.hpp"
#include "ofnav/io/scenario_loader.hpp"

namespace ofnav::eval {
namespace {

TEST(NeuralOfmpcClaim, TheShippedModelSucceedsAsOftenAsOfmpcInFewerSteps) {
  const std::string root = OFNAV_SOURCE_DIR;
  const Scenario scenario = io::loadScenario(root + "/scenarios/small_traffic.yaml");
  EvaluationOptions o;
  o.runs = 40;
  o.seed = 2026;
  o.model = std::make_shared<const ResidualMlp>(
      io::loadResidualModel(root + "/models/neural_ofmpc.ofnn"));
  const EvaluationResult r = evaluate(
      scenario, parseRunConfigs("improved-astar+ofmpc,improved-astar+neural-ofmpc"), o);
  const ConfigSummary& ofmpc = r.summaries[0];
  const ConfigSummary& neural = r.summaries[1];
  EXPECT_GE(neural.successes, ofmpc.successes);
  ASSERT_GT(neural.successes, 0u);
  ASSERT_GT(ofmpc.successes, 0u);
  EXPECT_LT(neural.mean_steps, ofmpc.mean_steps);
  // Fewer steps on the same episodes too, not only over different sets of successful runs.
  std::size_t both = 0;
  double steps_ofmpc = 0, steps_neural = 0;
  for (std::size_t run = 0; run < o.runs; ++run) {
    const EpisodeMetrics& a = r.records[2 * run].metrics;
    const EpisodeMetrics& b = r.records[2 * run + 1].metrics;
    if (a.outcome != EpisodeOutcome::Success || b.outcome != EpisodeOutcome::Success) continue;
    ++both;
    steps_ofmpc += static_cast<double>(a.steps);
    steps_neural += static_cast<double>(b.steps);
  }
  ASSERT_GE(both, 10u);
  EXPECT_LT(steps_neural, steps_ofmpc) << "paired over " << both << " runs";
  // The shield stays rare: it vetoes under 5 % of the learned commands.
  EXPECT_LT(neural.shield_intervention_rate, 0.05);
}

}  // namespace
}  // namespace ofnav::eval
