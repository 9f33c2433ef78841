// The clairvoyant oracle and the failure classes it makes possible: the future it is told is
// the episode's own, it refuses traffic whose future depends on the robot, it is deterministic
// at any thread count, and the failure classes count each failed run once.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "ofnav/control/controller_factory.hpp"
#include "ofnav/eval/evaluation.hpp"
#include "ofnav/io/scenario_loader.hpp"
#include "ofnav/world/obstacle_future.hpp"

namespace ofnav::eval {
namespace {

std::string scenarioPath(const std::string& name) {
  return std::string(OFNAV_SOURCE_DIR) + "/scenarios/" + name;
}

TEST(ObstacleFuture, IsTheEpisodesOwnFuture) {
  // s3: linear obstacles and random walks reflecting off walls. The traced episode's true
  // obstacle states at every step are the future drawn again from the same run seed, bit for
  // bit, whatever the robot did (OFMPC here).
  const Scenario s3 = io::loadScenario(scenarioPath("s3.yaml"));
  const std::uint64_t seed = 7;
  const EpisodeResult episode =
      runScenarioEpisode(s3, parseRunConfig("improved-astar+ofmpc"), seed, true);
  ASSERT_GT(episode.trace.size(), 100u);
  ObstacleFuture future(s3.instantiate(seed).instance.obstacles, 0.05);
  future.extendTo(static_cast<int>(episode.trace.size()));
  ASSERT_EQ(future.size(), episode.trace.front().obstacles.size());
  for (std::size_t k = 0; k < episode.trace.size(); ++k) {
    const auto known = future.at(static_cast<int>(k));
    for (std::size_t i = 0; i < known.size(); ++i) {
      const ObstacleState& truth = episode.trace[k].obstacles[i];
      ASSERT_EQ(known[i].position.x(), truth.position.x()) << "step " << k << " obstacle " << i;
      ASSERT_EQ(known[i].position.y(), truth.position.y()) << "step " << k << " obstacle " << i;
      ASSERT_EQ(known[i].present, truth.present);
    }
  }
  EXPECT_THROW(future.at(-1), std::out_of_range);
  EXPECT_THROW(future.at(future.known() + 1), std::out_of_range);
}

TEST(Oracle, RefusesTrafficThatReactsToTheRobot) {
  const Scenario yield = io::loadScenario(scenarioPath("s1_yield.yaml"));
  const RunConfig oracle = parseRunConfig("improved-astar+oracle");
  try {
    runScenarioEpisode(yield, oracle, 1);
    ADD_FAILURE() << "the oracle ran on yielding obstacles";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("reacts to the robot (reaction: yield)"),
              std::string::npos)
        << e.what();
  }
  EvaluationOptions options;
  options.runs = 1;
  EXPECT_THROW(evaluate(yield, {oracle}, options), std::invalid_argument);
  // Outside the harness no one can tell it the future.
  EXPECT_THROW(makeController("oracle", ControllerContext{yield.map().distanceField()}),
               std::invalid_argument);
}

TEST(Oracle, IsDeterministicAtAnyThreadCount) {
  const Scenario s = io::loadScenario(scenarioPath("small_traffic.yaml"));
  const std::vector<RunConfig> configs{parseRunConfig("improved-astar+oracle")};
  EvaluationOptions one;
  one.runs = 4;
  one.seed = 3;
  one.threads = 1;
  EvaluationOptions two = one;
  two.threads = 2;
  const EvaluationResult a = evaluate(s, configs, one);
  const EvaluationResult b = evaluate(s, configs, two);
  ASSERT_EQ(a.records.size(), b.records.size());
  for (std::size_t k = 0; k < a.records.size(); ++k) {
    EXPECT_EQ(a.records[k].metrics.outcome, b.records[k].metrics.outcome) << k;
    EXPECT_EQ(a.records[k].metrics.steps, b.records[k].metrics.steps) << k;
    EXPECT_EQ(a.records[k].metrics.path_length_m, b.records[k].metrics.path_length_m) << k;
  }
}

TEST(FailureClasses, CountEachFailedRunOnceInOrder) {
  // Two configurations on five runs; the oracle is the second.
  //   run  ofmpc                          oracle
  //   0    collision, v = 0    (standing) success
  //   1    collision, v = 0.5  (moving)   success
  //   2    collision, v = 0.5             collision  -> unavoidable for ofmpc
  //   3    timeout                        success
  //   4    planning failed                collision  -> planning failed comes first
  // ofmpc: planning 1, unavoidable 1, standing 1, moving 1, static 0, timeout 1 (5 failures);
  // the oracle: its own collisions are not "unavoidable": moving 1 (run 2, v = 0.5), standing 1.
  EvaluationResult r;
  r.runs = 5;
  r.configs = {parseRunConfig("improved-astar+ofmpc"), parseRunConfig("improved-astar+oracle")};
  const auto record = [&](std::size_t run, std::size_t config, EpisodeOutcome outcome, double v) {
    RunRecord rec;
    rec.run = run;
    rec.config = config;
    rec.metrics.outcome = outcome;
    rec.metrics.collision_speed_mps = v;
    r.records.push_back(rec);
  };
  using O = EpisodeOutcome;
  record(0, 0, O::CollisionDynamic, 0.0);
  record(0, 1, O::Success, 0.0);
  record(1, 0, O::CollisionDynamic, 0.5);
  record(1, 1, O::Success, 0.0);
  record(2, 0, O::CollisionDynamic, 0.5);
  record(2, 1, O::CollisionDynamic, 0.5);
  record(3, 0, O::Timeout, 0.0);
  record(3, 1, O::Success, 0.0);
  record(4, 0, O::PlanningFailed, 0.0);
  record(4, 1, O::CollisionDynamic, 0.0);
  const std::vector<FailureClasses> f = classifyFailures(r);
  ASSERT_EQ(f.size(), 2u);
  EXPECT_TRUE(f[0].oracle_known);
  EXPECT_EQ(f[0].planning_failed, 1u);
  EXPECT_EQ(f[0].unavoidable, 1u);
  EXPECT_EQ(f[0].hit_standing, 1u);
  EXPECT_EQ(f[0].hit_moving, 1u);
  EXPECT_EQ(f[0].static_collision, 0u);
  EXPECT_EQ(f[0].timeout, 1u);
  EXPECT_EQ(f[1].unavoidable, 0u);
  EXPECT_EQ(f[1].hit_moving, 1u);
  EXPECT_EQ(f[1].hit_standing, 1u);
  // Without an oracle nothing is called unavoidable: run 2 is a hit while moving.
  EvaluationResult alone;
  alone.runs = 5;
  alone.configs = {r.configs[0]};
  for (const RunRecord& rec : r.records) {
    if (rec.config == 0) alone.records.push_back(rec);
  }
  const FailureClasses g = classifyFailures(alone).front();
  EXPECT_FALSE(g.oracle_known);
  EXPECT_EQ(g.unavoidable, 0u);
  EXPECT_EQ(g.hit_moving, 2u);
}

}  // namespace
}  // namespace ofnav::eval
