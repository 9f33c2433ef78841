// The evaluation harness: statistics, configuration parsing, thread-count determinism, the
// report formats, and the statistical claim of the paper's Table I on shipped scenarios.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "ofnav/eval/evaluation.hpp"
#include "ofnav/eval/report.hpp"
#include "ofnav/eval/statistics.hpp"
#include "ofnav/io/scenario_loader.hpp"
#ifdef OFNAV_HAVE_OMPL
#include "ofnav/ompl/rrt_star.hpp"
#endif

namespace ofnav::eval {
namespace {

std::string scenarioPath(const std::string& name) {
  return std::string(OFNAV_SOURCE_DIR) + "/scenarios/" + name;
}

TEST(WilsonInterval, HandWorkedValues) {
  // 93/100, z = 1.959964: z^2 = 3.841459, denominator 1 + z^2/n = 1.0384146;
  // centre = (0.93 + 0.0192073) / 1.0384146 = 0.9140928;
  // half = 1.959964 / 1.0384146 * sqrt(0.93 * 0.07 / 100 + 3.841459 / 40000)
  //      = 1.887458 * 0.0273320 = 0.0515880  ->  [0.862505, 0.965681].
  auto [lo, hi] = wilsonInterval(93, 100);
  EXPECT_NEAR(lo, 0.8625049, 1e-6);
  EXPECT_NEAR(hi, 0.9656807, 1e-6);
  // 0/10: lo = 0, hi = (z^2/n) / (1 + z^2/n) = 0.3841459 / 1.3841459 = 0.2775328.
  std::tie(lo, hi) = wilsonInterval(0, 10);
  EXPECT_DOUBLE_EQ(lo, 0.0);
  EXPECT_NEAR(hi, 0.2775328, 1e-6);
  // 100/100: lo = 1 / (1 + z^2/n) = 1 / 1.0384146 = 0.9630065, hi = 1.
  std::tie(lo, hi) = wilsonInterval(100, 100);
  EXPECT_NEAR(lo, 0.9630065, 1e-6);
  EXPECT_DOUBLE_EQ(hi, 1.0);
  std::tie(lo, hi) = wilsonInterval(0, 0);
  EXPECT_EQ(lo, 0.0);
  EXPECT_EQ(hi, 1.0);
}

TEST(Percentile, NearestRank) {
  // Sorted {1, 2, 3, 4, 5}: rank = ceil(q/100 * 5).
  auto v = [] { return std::vector<double>{5, 1, 4, 2, 3}; };
  auto p = [&](double q) {
    auto x = v();
    return percentileNearestRank(x, q);
  };
  EXPECT_EQ(p(0), 1);   // rank clamped to 1
  EXPECT_EQ(p(20), 1);  // ceil(1.0) = 1
  EXPECT_EQ(p(21), 2);  // ceil(1.05) = 2
  EXPECT_EQ(p(50), 3);  // ceil(2.5) = 3
  EXPECT_EQ(p(99), 5);  // ceil(4.95) = 5
  EXPECT_EQ(p(100), 5);
  std::vector<double> empty;
  EXPECT_TRUE(std::isnan(percentileNearestRank(empty, 50)));
}

TEST(RunConfigs, ParseAndRejectWithTheKnownNames) {
  const RunConfig c = parseRunConfig("improved-astar+ofmpc");
  EXPECT_EQ(c.planner, "improved-astar");
  EXPECT_EQ(c.controller, "ofmpc");
  EXPECT_EQ(displayName(c), "Improved A*-OFMPC");
  EXPECT_EQ(parseRunConfigs("astar+ofmpc,sdm-astar+ofmpc").size(), 2u);
  const auto message = [](const std::string& text) {
    try {
      parseRunConfigs(text);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("dijkstra+ofmpc").find("unknown planner 'dijkstra' (known: astar"),
            std::string::npos);
  EXPECT_NE(message("astar+teb")
                .find("unknown controller 'teb' (known: ofmpc, neural-ofmpc, dwa, rpp, mppi, "
                      "ofnav-mpc, oracle)"),
            std::string::npos);
  EXPECT_NE(message("astar").find("expected PLANNER+CONTROLLER"), std::string::npos);
  EXPECT_NE(message("astar+ofmpc+x").find("expected PLANNER+CONTROLLER"), std::string::npos);
  EXPECT_NE(message("astar+ofmpc,astar+ofmpc").find("listed twice"), std::string::npos);
  EXPECT_NE(message("astar+ofmpc,").find("configuration ''"), std::string::npos);
}

TEST(RunConfigs, ComparisonConfigsAreImprovedAStarWithEveryControllerThenAStarOfmpc) {
  const std::vector<RunConfig> configs = comparisonConfigs();
  ASSERT_EQ(configs.size(), controllerNames().size() + 1);
  for (std::size_t i = 0; i < controllerNames().size(); ++i) {
    EXPECT_EQ(configs[i].name, "improved-astar+" + controllerNames()[i]);
    EXPECT_EQ(configs[i].planner, "improved-astar");
    EXPECT_EQ(configs[i].controller, controllerNames()[i]);
  }
  EXPECT_EQ(configs.back().name, "astar+ofmpc");
}

/// A synthetic evaluation: outcomes[run][config], min separations alike.
EvaluationResult syntheticResult(const std::vector<std::vector<EpisodeOutcome>>& outcomes,
                                 const std::vector<std::vector<double>>& separations) {
  EvaluationResult r;
  r.runs = outcomes.size();
  r.configs = parseRunConfigs("astar+ofmpc,improved-astar+ofmpc,improved-astar+rpp");
  for (std::size_t run = 0; run < outcomes.size(); ++run) {
    for (std::size_t c = 0; c < r.configs.size(); ++c) {
      RunRecord rec;
      rec.run = run;
      rec.config = c;
      rec.metrics.outcome = outcomes[run][c];
      rec.metrics.min_separation_m = separations[run][c];
      r.records.push_back(rec);
    }
  }
  return r;
}

TEST(Evaluation, ShowcaseRunPrefersDifferingOutcomesThenSuccessesThenTheClosestEncounter) {
  using O = EpisodeOutcome;
  constexpr double inf = std::numeric_limits<double>::infinity();
  const O s = O::Success, cd = O::CollisionDynamic, t = O::Timeout, pf = O::PlanningFailed;
  // Run 2 has three outcomes but a planning failure (no path to draw): not eligible. Runs 1
  // and 3 have two outcomes and two successes; run 3 came closer to an obstacle.
  EXPECT_EQ(showcaseRun(syntheticResult({{s, s, s}, {s, cd, s}, {pf, cd, t}, {s, s, t}},
                                        {{1, 1, 1}, {0.5, 0, 0.4}, {inf, 0, 1}, {0.3, -0.1, 2}})),
            3u);
  // Ties go to the lowest index; obstacle-free runs (inf) rank below any encounter.
  EXPECT_EQ(showcaseRun(syntheticResult({{s, s, s}, {s, s, s}}, {{inf, inf, inf}, {1, 2, 3}})), 1u);
  EXPECT_EQ(showcaseRun(syntheticResult({{s, s, s}, {s, s, s}}, {{1, 2, 3}, {1, 2, 3}})), 0u);
  // No run planned for every configuration: run 0.
  EXPECT_EQ(showcaseRun(syntheticResult({{pf, s, s}, {s, pf, s}}, {{1, 1, 1}, {1, 1, 1}})), 0u);
  EXPECT_THROW(showcaseRun(EvaluationResult{}), std::invalid_argument);
}

/// The same evaluation on one thread and on two.
std::pair<EvaluationResult, EvaluationResult> onOneAndTwoThreads(const std::string& scenario_file,
                                                                 const std::string& configs,
                                                                 std::size_t runs,
                                                                 std::uint64_t seed) {
  const Scenario scenario = io::loadScenario(scenarioPath(scenario_file));
  EvaluationOptions o;
  o.runs = runs;
  o.seed = seed;
  o.threads = 1;
  EvaluationResult one = evaluate(scenario, parseRunConfigs(configs), o);
  o.threads = 2;
  return {std::move(one), evaluate(scenario, parseRunConfigs(configs), o)};
}

TEST(Evaluation, RunsCsvIsIdenticalForOneAndTwoThreads) {
  const auto [one, two] = onOneAndTwoThreads("s3.yaml", "astar+ofmpc,improved-astar+ofmpc", 12, 5);
  EXPECT_EQ(runsCsv(one), runsCsv(two));
  ASSERT_EQ(one.summaries.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(one.summaries[i].successes, two.summaries[i].successes);
    EXPECT_EQ(one.summaries[i].mean_tracking_error_m, two.summaries[i].mean_tracking_error_m);
  }
}

TEST(Evaluation, MppiNoiseIsSeededFromTheRunSoRunsCsvIsIdenticalForOneAndTwoThreads) {
  // MPPI draws its sampling noise from a stream of the run seed (ControllerContext::seed), not
  // from a shared generator: the same runs.csv at any thread count.
  const auto [one, two] = onOneAndTwoThreads("small_traffic.yaml", "improved-astar+mppi", 3, 9);
  EXPECT_EQ(runsCsv(one), runsCsv(two));
}

TEST(Evaluation, RrtStarOnceRegisteredIsDeterministicAcrossThreads) {
#ifndef OFNAV_HAVE_OMPL
  GTEST_SKIP() << "built without OMPL: no rrt-star";
#else
  // The program decides which adapters exist (the CLI's main registers them): the harness
  // only sees the planner registry.
  ofnav::ompl::registerPlanners();
  EXPECT_EQ(displayName(parseRunConfig("rrt-star+ofmpc")), "RRT*-OFMPC");
  const auto [one, two] =
      onOneAndTwoThreads("small_traffic.yaml", "improved-astar+ofmpc,rrt-star+ofmpc", 3, 2);
  // Bit-identical: rrt-star's plan is a function of the run seed (PlanRequest::seed from the
  // scenario's planner stream), not of the thread that ran it.
  EXPECT_EQ(runsCsv(one), runsCsv(two));
  for (const RunRecord& r : one.records) {
    EXPECT_EQ(r.metrics.plan_status, PlanStatus::Success) << r.run << " " << r.config;
  }
#endif
}

TEST(Evaluation, TheRecoveryReplansTheSameAtAnyThreadCountAndIsReported) {
  // s2_yield_recovery, seed 1: runs 0-5 replan 20, 20, 0, 20, 20 and 20 times with Improved
  // A*-OFMPC (the compare of docs/experiments/controller_comparison.md): the five that deadlock
  // replan up to max_replans and time out. A replan builds its own map and planner inside the
  // episode, so nothing is shared between threads.
  const auto [one, two] =
      onOneAndTwoThreads("s2_yield_recovery.yaml", "improved-astar+ofmpc", 6, 1);
  EXPECT_EQ(runsCsv(one), runsCsv(two));
  int replans = 0;
  for (const RunRecord& r : one.records) replans += r.metrics.replans;
  EXPECT_EQ(replans, 20 + 20 + 0 + 20 + 20 + 20);
  EXPECT_TRUE(one.recovery);
  EXPECT_NEAR(one.summaries[0].mean_replans, 100.0 / 6.0, 1e-12);
  EXPECT_GT(one.summaries[0].mean_replanning_time_s, 0.0);
  EXPECT_NE(tableMarkdown(one).find("| Replans per run² (time [ms]) | 16.67 ("), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(summaryJson(one))["recovery"], true);
}

TEST(Evaluation, ReactingObstaclesKeepThreadDeterminismAndNeverHitAStandingRobot) {
  // s3_yield: the obstacles' paths now depend on the robot's, which must not make them depend
  // on the thread count. And since they never step into the robot, a collision can only be
  // the robot's own move: no passive (robot standing) collision in any run.
  const auto [one, two] =
      onOneAndTwoThreads("s3_yield.yaml", "astar+ofmpc,improved-astar+ofmpc", 12, 5);
  EXPECT_EQ(runsCsv(one), runsCsv(two));
  for (const ConfigSummary& s : one.summaries) EXPECT_EQ(s.passive_collision_rate, 0.0);
  EXPECT_EQ(one.reacting_groups, (std::vector<std::string>{"linear: yield", "walkers: yield"}));
  EXPECT_NE(tableMarkdown(one).find("The groups that react to the robot never step into it "
                                    "(linear: yield, walkers: yield)"),
            std::string::npos);
  // The same run seeds on s3.yaml start from the same episode: only the reaction differs.
  const Scenario plain = io::loadScenario(scenarioPath("s3.yaml"));
  const Scenario yielding = io::loadScenario(scenarioPath("s3_yield.yaml"));
  for (std::uint64_t i = 0; i < 5; ++i) {
    const InstanceResult a = plain.instantiate(runSeed(5, i));
    const InstanceResult b = yielding.instantiate(runSeed(5, i));
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_EQ(a.instance.config.goal, b.instance.config.goal);
    ASSERT_EQ(a.instance.obstacles.size(), b.instance.obstacles.size());
    for (std::size_t j = 0; j < a.instance.obstacles.size(); ++j) {
      EXPECT_EQ(a.instance.obstacles[j]->state().position,
                b.instance.obstacles[j]->state().position);
    }
  }
  EXPECT_EQ(nlohmann::json::parse(summaryJson(one))["reacting_groups"],
            nlohmann::json({"linear: yield", "walkers: yield"}));
  const EvaluationResult none = onOneAndTwoThreads("s3.yaml", "astar+ofmpc", 1, 5).first;
  EXPECT_TRUE(none.reacting_groups.empty());
  EXPECT_EQ(nlohmann::json::parse(summaryJson(none))["reacting_groups"], nlohmann::json::array());
  EXPECT_NE(tableMarkdown(none).find("The obstacles do not react to the robot"), std::string::npos);
}

TEST(Evaluation, RecordsArePairedAndSummariesCountEveryOutcome) {
  const Scenario scenario = io::loadScenario(scenarioPath("s2.yaml"));
  const auto configs = parseRunConfigs("astar+ofmpc,improved-astar+ofmpc");
  EvaluationOptions o;
  o.runs = 10;
  o.seed = 3;
  std::size_t calls = 0, last = 0;
  o.progress = [&](std::size_t done, std::size_t total) {
    ++calls;
    EXPECT_EQ(total, 20u);
    EXPECT_EQ(done, last + 1);  // serialised, in order
    last = done;
  };
  const EvaluationResult r = evaluate(scenario, configs, o);
  EXPECT_EQ(calls, 20u);
  ASSERT_EQ(r.records.size(), 20u);
  for (std::size_t run = 0; run < 10; ++run) {
    const RunRecord& a = r.records[2 * run];
    const RunRecord& b = r.records[2 * run + 1];
    EXPECT_EQ(a.run_seed, runSeed(3, run));
    EXPECT_EQ(a.run_seed, b.run_seed);  // paired: same seed, start and goal for both configs
    EXPECT_EQ(a.start.x, b.start.x);
    EXPECT_EQ(a.goal, b.goal);
    EXPECT_EQ(a.config, 0u);
    EXPECT_EQ(b.config, 1u);
  }
  for (const ConfigSummary& s : r.summaries) {
    EXPECT_EQ(s.runs, 10u);
    EXPECT_NEAR(s.success_rate + s.collision_rate + s.timeout_rate + s.planning_failure_rate, 1.0,
                1e-12);
    EXPECT_LE(s.passive_collision_rate, s.collision_dynamic_rate);
    EXPECT_LE(s.success_ci95.first, s.success_rate);
    EXPECT_GE(s.success_ci95.second, s.success_rate);
    EXPECT_LE(s.step_time_us_p50, s.step_time_us_p99);
    EXPECT_LE(s.step_time_us_p99, s.step_time_us_max);
  }
}

TEST(Reports, FormatsHaveTheDocumentedShape) {
  const Scenario scenario = io::loadScenario(scenarioPath("s1.yaml"));
  EvaluationOptions o;
  o.runs = 4;
  const EvaluationResult r =
      evaluate(scenario, parseRunConfigs("astar+ofmpc,improved-astar+ofmpc"), o);

  std::istringstream csv(runsCsv(r));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line,
            "run,run_seed,config,planner,controller,outcome,plan_status,steps,sim_time_s,"
            "mean_speed_mps,path_length_m,tracking_error_m,min_separation_m,"
            "min_static_clearance_m,collision_speed_mps,shield_checks,shield_interventions,start_x,"
            "start_y,start_yaw,goal_x,goal_y,replans");
  int rows = 0;
  while (std::getline(csv, line)) {
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 22) << line;
  }
  EXPECT_EQ(rows, 8);

  const auto j = nlohmann::json::parse(summaryJson(r));
  EXPECT_EQ(j["scenario"], "s1");
  EXPECT_EQ(j["runs"], 4);
  EXPECT_EQ(j["seed"], 1);
  ASSERT_EQ(j["configs"].size(), 2u);
  for (const char* key :
       {"name", "planner", "controller", "success_rate", "success_ci95", "collision_rate",
        "timeout_rate", "mean_steps", "mean_time_to_goal_s", "mean_planning_time_s",
        "mean_controller_time_s", "step_time_us_p50", "step_time_us_p99", "step_time_us_max",
        "mean_speed_mps", "mean_tracking_error_m", "min_separation_m", "mean_replans",
        "mean_replanning_time_s"}) {
    EXPECT_TRUE(j["configs"][0].contains(key)) << key;
  }
  EXPECT_EQ(j["recovery"], false);  // s1 plans once
  EXPECT_EQ(j["configs"][0]["mean_replans"], 0.0);
  EXPECT_EQ(j["configs"][1]["name"], "improved-astar+ofmpc");
  // The paired block counts the runs both configurations completed and averages only those.
  std::size_t both = 0;
  double steps0 = 0;
  for (std::size_t run = 0; run < 4; ++run) {
    const auto& a = r.records[2 * run].metrics;
    const auto& b = r.records[2 * run + 1].metrics;
    if (a.outcome == EpisodeOutcome::Success && b.outcome == EpisodeOutcome::Success) {
      ++both;
      steps0 += a.steps;
    }
  }
  EXPECT_EQ(j["paired"]["runs"], both);
  ASSERT_EQ(j["paired"]["configs"].size(), 2u);
  if (both > 0) {
    EXPECT_DOUBLE_EQ(j["paired"]["configs"][0]["mean_steps"].get<double>(), steps0 / both);
  }
  EXPECT_EQ(j["configs"][0]["success_ci95"].size(), 2u);

  const std::string table = tableMarkdown(r);
  EXPECT_NE(table.find("| Metric | A*-OFMPC | Improved A*-OFMPC |"), std::string::npos);
  for (const char* row : {"| Success rate |", "| 95 % CI (Wilson) |", "| Collision rate |",
                          "| Timeout rate |", "| Tracking error [m]¹ |"}) {
    EXPECT_NE(table.find(row), std::string::npos) << row;
  }
}

/// Success counts and the mean tracking error of each configuration, plus the number of runs
/// that both completed in which improved-astar tracked more closely.
struct Comparison {
  std::size_t astar_successes = 0, improved_successes = 0;
  double astar_tracking = 0, improved_tracking = 0;
  std::size_t both = 0, improved_tracks_closer = 0;
};

Comparison compare(const std::string& scenario_file, std::size_t runs) {
  const Scenario scenario = io::loadScenario(scenarioPath(scenario_file));
  EvaluationOptions o;
  o.runs = runs;
  o.seed = 2026;
  const EvaluationResult r =
      evaluate(scenario, parseRunConfigs("astar+ofmpc,improved-astar+ofmpc"), o);
  Comparison c;
  c.astar_successes = r.summaries[0].successes;
  c.improved_successes = r.summaries[1].successes;
  c.astar_tracking = r.summaries[0].mean_tracking_error_m;
  c.improved_tracking = r.summaries[1].mean_tracking_error_m;
  for (std::size_t run = 0; run < runs; ++run) {
    const EpisodeMetrics& a = r.records[2 * run].metrics;
    const EpisodeMetrics& b = r.records[2 * run + 1].metrics;
    if (a.outcome != EpisodeOutcome::Success || b.outcome != EpisodeOutcome::Success) continue;
    ++c.both;
    c.improved_tracks_closer += b.tracking_error_m < a.tracking_error_m;
  }
  return c;
}

// The planner claim of Table I in isolation: with no dynamic obstacles the only difference is
// the reference path. Over 40 paired seeds Improved A* must succeed at least as often, track
// more closely on average, and track more closely in most paired runs.
TEST(TableIClaim, ImprovedAStarTracksBetterOnTheStaticClutteredScenario) {
  const Comparison c = compare("static_cluttered.yaml", 40);
  EXPECT_GE(c.improved_successes, c.astar_successes);
  EXPECT_LT(c.improved_tracking, c.astar_tracking);
  ASSERT_GE(c.both, 30u);
  EXPECT_GE(c.improved_tracks_closer * 10, c.both * 6)
      << c.improved_tracks_closer << " of " << c.both;
}

}  // namespace
}  // namespace ofnav::eval

namespace ofnav::eval {
namespace {

TEST(Evaluation, TheTracedRunIsTheRunAsRecordedWithItsTrace) {
  // `ofnav compare --runs 1` draws its figure from these instead of running the episodes again.
  const Scenario scenario = io::loadScenario(scenarioPath("small_traffic.yaml"));
  const auto configs = parseRunConfigs("improved-astar+ofmpc,improved-astar+rpp");
  EvaluationOptions o;
  o.runs = 3;
  o.seed = 2;
  const EvaluationResult plain = evaluate(scenario, configs, o);
  o.trace_run = 1;
  const EvaluationResult traced = evaluate(scenario, configs, o);
  EXPECT_EQ(runsCsv(plain), runsCsv(traced));
  for (const RunRecord& r : traced.records) {
    ASSERT_EQ(r.traced != nullptr, r.run == 1) << r.run;
    if (!r.traced) continue;
    EXPECT_EQ(r.traced->metrics.steps, r.metrics.steps);
    EXPECT_EQ(r.traced->trace.size(), static_cast<std::size_t>(r.metrics.steps));
  }
}

TEST(Evaluation, AStopRequestedMidwayThrowsCancelledAndRunsNoMoreEpisodes) {
  // The CLI's SIGINT: the progress callback stands in for the signal, after the first episode.
  const Scenario scenario = io::loadScenario(scenarioPath("small_traffic.yaml"));
  const auto configs = parseRunConfigs("improved-astar+rpp");
  std::stop_source stop;
  std::size_t finished = 0;
  EvaluationOptions o;
  o.runs = 200;
  o.threads = 1;
  o.stop = stop.get_token();
  o.progress = [&](std::size_t done, std::size_t) {
    finished = done;
    if (done == 1) stop.request_stop();
  };
  EXPECT_THROW(evaluate(scenario, configs, o), Cancelled);
  EXPECT_EQ(finished, 1u);  // one thread: the second episode stopped at its first step
}

TEST(Evaluation, AStopRequestedBeforeAnEpisodeStopsItBeforeItPlans) {
  const Scenario scenario = io::loadScenario(scenarioPath("small_traffic.yaml"));
  std::stop_source stop;
  stop.request_stop();
  EXPECT_THROW(runScenarioEpisode(scenario, parseRunConfig("improved-astar+rpp"), 1, false, nullptr,
                                  stop.get_token()),
               Cancelled);
}

}  // namespace
}  // namespace ofnav::eval
