// The recovery's claim (docs/simulation.md, "Recovery"): on yielding traffic it gets a robot
// that keeps moving out of deadlocks without costing a collision. Over 200 paired run seeds of
// s2_yield and s2_yield_recovery (the same episodes; seed 2026, as the other claims, not the
// docs' seed 1), for Improved A*-RPP, the runs only the recovery completes outnumber the runs
// only the plain scenario completes by an exact two-sided sign test at p < 0.01, and the
// recovery does not raise the collision rate. (OFMPC and Neural-OFMPC stay deadlocked with it:
// Episode.AYieldingObstacleHeadOnDeadlocksTheRobotUnlessItReplans in tests/core.)
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "ofnav/eval/evaluation.hpp"
#include "ofnav/io/scenario_loader.hpp"

namespace ofnav::eval {
namespace {

/// Exact two-sided sign test: P(min(B, C) <= min(b, c)) for B + C = b + c, fair coin.
double signTestP(int b, int c) {
  const int n = b + c, k = std::min(b, c);
  double tail = 0.0;
  for (int i = 0; i <= k; ++i) tail += std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) -
                                                std::lgamma(n - i + 1.0) - n * std::log(2.0));
  return std::min(1.0, 2.0 * tail);
}

TEST(RecoveryClaim, SignTestArithmetic) {
  // 11 against 0: 2 / 2^11 = 0.000977; 5 against 1: 2 (1 + 6) / 64 = 0.219; 3 against 3: 1.
  EXPECT_NEAR(signTestP(11, 0), 2.0 / 2048.0, 1e-12);
  EXPECT_NEAR(signTestP(5, 1), 14.0 / 64.0, 1e-12);
  EXPECT_NEAR(signTestP(3, 3), 1.0, 1e-12);
}

TEST(RecoveryClaim, OnYieldingTrafficItCompletesRunsThatDeadlockedWithoutMoreCollisions) {
  // 2026-12-24: 15 runs only with the recovery, none only without (p = 6e-5); 15 collisions
  // with and without it.
  const std::string root = OFNAV_SOURCE_DIR;
  const Scenario plain = io::loadScenario(root + "/scenarios/s2_yield.yaml");
  const Scenario recovery = io::loadScenario(root + "/scenarios/s2_yield_recovery.yaml");
  EvaluationOptions o;
  o.runs = 200;
  o.seed = 2026;
  const auto configs = parseRunConfigs("improved-astar+rpp");
  const EvaluationResult a = evaluate(plain, configs, o);
  const EvaluationResult b = evaluate(recovery, configs, o);
  int only_recovery = 0, only_plain = 0;
  for (std::size_t run = 0; run < o.runs; ++run) {
    const bool pa = a.records[run].metrics.outcome == EpisodeOutcome::Success;
    const bool pb = b.records[run].metrics.outcome == EpisodeOutcome::Success;
    only_recovery += pb && !pa;
    only_plain += pa && !pb;
  }
  EXPECT_GT(only_recovery, only_plain);
  EXPECT_LT(signTestP(only_recovery, only_plain), 0.01)
      << only_recovery << " runs only with the recovery, " << only_plain << " only without";
  EXPECT_LE(b.summaries[0].collision_rate, a.summaries[0].collision_rate);
  EXPECT_GT(b.summaries[0].mean_replans, 0.0);
}

}  // namespace
}  // namespace ofnav::eval
