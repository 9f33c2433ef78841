// The BARN score (eval/barn_score.hpp) and pooling several scenarios' evaluations into one
// (eval::pool), which `ofnav compare` does for a folder of scenarios such as scenarios/barn/.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "ofnav/eval/barn_score.hpp"
#include "ofnav/eval/evaluation.hpp"
#include "ofnav/eval/report.hpp"
#include "ofnav/io/scenario_loader.hpp"

namespace ofnav::eval {
namespace {

std::string scenarioPath(const std::string& name) {
  return std::string(OFNAV_SOURCE_DIR) + "/scenarios/" + name;
}

TEST(BarnScore, HandWorkedValues) {
  // T_opt = 10 s: clip(T, 20, 80), so 15 s scores 10/20, 40 s 10/40 and 100 s 10/80.
  EXPECT_DOUBLE_EQ(barnScore(true, 15.0, 10.0), 0.5);
  EXPECT_DOUBLE_EQ(barnScore(true, 20.0, 10.0), 0.5);
  EXPECT_DOUBLE_EQ(barnScore(true, 40.0, 10.0), 0.25);
  EXPECT_DOUBLE_EQ(barnScore(true, 100.0, 10.0), 0.125);
  EXPECT_DOUBLE_EQ(barnScore(false, 15.0, 10.0), 0.0);
  // No optimal time, no score (not a 0 that would pull a mean down).
  EXPECT_TRUE(std::isnan(barnScore(true, 15.0, std::nan(""))));
  EXPECT_TRUE(std::isnan(barnScore(false, 15.0, 0.0)));
}

TEST(BarnScore, OptimalTimeIsTheThetaStarPathOverVMax) {
  // 6 x 6 m at 0.1 m, free: the straight 3 m from (1, 1) to (4, 1) at v_max 0.5 m/s is 6 s.
  OccupancyGrid grid(60, 60, 0.1);
  EXPECT_NEAR(optimalTimeS(PlanningMap(grid), {}, Vec2(1.0, 1.0), Vec2(4.0, 1.0), 0.5), 6.0, 1e-9);
  // A wall at x in [2.9, 3.1] from y = 0 to 4 m: no path is shorter than the one over its end,
  // (1, 1) -> (3, 4) -> (5, 1), 2 * sqrt(2^2 + 3^2) = 7.21 m; Theta*'s runs through free cell
  // centres beside the corner, a few cells longer.
  for (int col = 29; col < 31; ++col) {
    for (int row = 0; row < 40; ++row) grid.set(Cell{col, row}, CellState::Occupied);
  }
  const double around = optimalTimeS(PlanningMap(grid), {}, Vec2(1.0, 1.0), Vec2(5.0, 1.0), 1.0);
  EXPECT_GE(around, 2.0 * std::sqrt(13.0));
  EXPECT_LT(around, 2.0 * std::sqrt(13.0) + 0.3);
  // Walled in: no path, no T_opt.
  for (int row = 40; row < 60; ++row) grid.set(Cell{29, row}, CellState::Occupied);
  EXPECT_TRUE(std::isnan(optimalTimeS(PlanningMap(grid), {}, Vec2(1.0, 1.0), Vec2(5.0, 1.0), 1.0)));
}

TEST(BarnScore, TheEvaluationScoresEveryRunOfABarnWorld) {
  const Scenario scenario = io::loadScenario(scenarioPath("barn/world_00.yaml"));
  EvaluationOptions o;
  o.runs = 1;
  o.barn_score = true;
  const EvaluationResult r = evaluate(scenario, parseRunConfigs("improved-astar+rpp"), o);
  ASSERT_EQ(r.records.size(), 1u);
  const RunRecord& run = r.records[0];
  // Start (2.25, 1), goal (2.25, 11) at v_max 1 m/s: T_opt is at least the straight 10 s.
  EXPECT_GE(run.optimal_time_s, 10.0 - 1e-9);
  EXPECT_LT(run.optimal_time_s, 14.0);
  const ConfigSummary& s = r.summaries[0];
  EXPECT_EQ(s.barn_scored_runs, 1u);
  EXPECT_DOUBLE_EQ(s.mean_barn_score, barnScore(run.metrics.outcome == EpisodeOutcome::Success,
                                                run.metrics.sim_time_s, run.optimal_time_s));
  EXPECT_NE(runsCsv(r).find(",optimal_time_s,barn_score\n"), std::string::npos);
  EXPECT_NE(tableMarkdown(r).find("| BARN score⁸ |"), std::string::npos);
  // Not asked for: no column, no row, no score.
  o.barn_score = false;
  const EvaluationResult plain = evaluate(scenario, parseRunConfigs("improved-astar+rpp"), o);
  EXPECT_TRUE(std::isnan(plain.records[0].optimal_time_s));
  EXPECT_TRUE(std::isnan(plain.summaries[0].mean_barn_score));
  EXPECT_EQ(runsCsv(plain).find("barn_score"), std::string::npos);
  EXPECT_EQ(tableMarkdown(plain).find("BARN score"), std::string::npos);
}

TEST(Pool, RunsFollowOneAnotherAndTheSummariesCountThemAll) {
  const Scenario a = io::loadScenario(scenarioPath("s2.yaml"));
  const Scenario b = io::loadScenario(scenarioPath("small_traffic.yaml"));
  const auto configs = parseRunConfigs("improved-astar+ofmpc,improved-astar+rpp");
  EvaluationOptions o;
  o.runs = 6;
  o.seed = 5;
  const EvaluationResult ra = evaluate(a, configs, o);
  o.runs = 4;
  const EvaluationResult rb = evaluate(b, configs, o);
  const EvaluationResult p = pool({&ra, &rb}, "both");
  EXPECT_EQ(p.scenario, "both");
  EXPECT_EQ(p.runs, 10u);
  ASSERT_EQ(p.records.size(), 20u);
  // b's run 1, configuration 1, is the pooled run 6 + 1 with its own seed.
  EXPECT_EQ(p.records[7 * 2 + 1].run, 7u);
  EXPECT_EQ(p.records[7 * 2 + 1].run_seed, rb.records[1 * 2 + 1].run_seed);
  EXPECT_EQ(p.records[7 * 2 + 1].metrics.steps, rb.records[1 * 2 + 1].metrics.steps);
  for (std::size_t c = 0; c < 2; ++c) {
    const ConfigSummary& s = p.summaries[c];
    EXPECT_EQ(s.runs, 10u);
    EXPECT_EQ(s.successes, ra.summaries[c].successes + rb.summaries[c].successes);
    EXPECT_EQ(s.failures.timeout,
              ra.summaries[c].failures.timeout + rb.summaries[c].failures.timeout);
    EXPECT_EQ(s.failures.hit_standing,
              ra.summaries[c].failures.hit_standing + rb.summaries[c].failures.hit_standing);
  }
  EXPECT_DOUBLE_EQ(p.wall_time_s, ra.wall_time_s + rb.wall_time_s);
  // Pooling needs one list of configurations.
  const EvaluationResult other = evaluate(b, parseRunConfigs("improved-astar+rpp"), o);
  EXPECT_THROW(pool({&ra, &other}, "mixed"), std::invalid_argument);
  EXPECT_THROW(pool({}, "none"), std::invalid_argument);
}

}  // namespace
}  // namespace ofnav::eval
