// The episode runner: outcomes, metrics, traces and determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "ofnav/control/ofmpc.hpp"
#include "ofnav/map/map_generators.hpp"
#include "ofnav/planning/planner_factory.hpp"
#include "ofnav/sim/episode.hpp"

using ofnav::EpisodeConfig;
using ofnav::EpisodeOutcome;
using ofnav::ObstacleMotion;
using ofnav::OccupancyGrid;
using ofnav::PlanningMap;
using ofnav::Rng;
using ofnav::UnicycleCommand;
using ofnav::Vec2;

namespace {

// A controller that ignores everything and sends one fixed command.
class FixedCommand final : public ofnav::Controller {
 public:
  explicit FixedCommand(UnicycleCommand u) : u_(u) {}
  std::string_view name() const override { return "fixed"; }

 private:
  void doReset(const ofnav::ReferencePath&) override {}
  ofnav::ControlResult doCompute(const ofnav::ControlInput&) override { return {u_}; }
  UnicycleCommand u_;
};

// A 20 m x 4 m corridor at 0.2 m/cell (walls at the border), robot of radius 0.12 m.
struct Corridor {
  PlanningMap map{OccupancyGrid(100, 20, 0.2), {.inflation_radius_m = 0.12}};
  EpisodeConfig config;
  Corridor() {
    config.start = {1.0, 2.0, 0.0};
    config.goal = {19.0, 2.0};
  }
};

using Obstacles = std::vector<std::unique_ptr<ObstacleMotion>>;

}  // namespace

TEST(Episode, ImprovedAStarWithOfmpcDrivesAnEmptyCorridor) {
  Corridor c;
  auto planner = ofnav::makePlanner("improved-astar", c.map);
  ofnav::Ofmpc ofmpc(c.map.distanceField(), c.config.limits, c.config.robot_radius_m, c.config.dt);
  Obstacles none;
  const auto r = ofnav::runEpisode(c.map, *planner, ofmpc, none, c.config);
  const auto& m = r.metrics;
  EXPECT_EQ(m.outcome, EpisodeOutcome::Success);
  // It stops within the 0.2 m goal tolerance of (19, 2): 17.8-18 m driven, nearly on the line.
  EXPECT_GT(m.path_length_m, 17.7);
  EXPECT_LT(m.path_length_m, 18.1);
  EXPECT_LT(m.tracking_error_m, 0.02);
  EXPECT_GT(m.mean_speed_mps, 0.6);
  EXPECT_EQ(static_cast<int>(m.step_times_s.size()), m.steps);
  EXPECT_NEAR(m.sim_time_s, m.steps * 0.05, 1e-9);
  EXPECT_GT(m.planning_time_s, 0.0);
  // The closest the disc comes to a wall is at the ends: the start (1, 2) is 1 m from the
  // left wall, 1 - 0.12 = 0.88 m of clearance (the side walls are 2 m away). Clearance is
  // measured after each move, and the first step moves 0.05 m/s * 0.05 s = 0.0025 m: 0.8825.
  EXPECT_NEAR(m.min_static_clearance_m, 0.8825, 1e-9);
  EXPECT_TRUE(r.trace.empty());
}

TEST(Episode, DrivingIntoAWallIsAStaticCollision) {
  // Straight up at 1 m/s from y = 2: the wall (the map border at y = 4) is touched when the
  // robot's centre passes y = 4 - 0.12, after about 1.9 s.
  Corridor c;
  c.config.start = {10.0, 2.0, 1.5707963267948966};
  c.config.goal = {12.0, 2.0};
  auto planner = ofnav::makePlanner("astar", c.map);
  FixedCommand up({1.0, 0.0});
  Obstacles none;
  const auto m = ofnav::runEpisode(c.map, *planner, up, none, c.config).metrics;
  EXPECT_EQ(m.outcome, EpisodeOutcome::CollisionStatic);
  EXPECT_NEAR(m.steps, 38, 1);  // (4 - 0.12 - 2) / (1 m/s * 0.05 s) = 37.6
  EXPECT_LT(m.min_static_clearance_m, 0.0);
}

TEST(Episode, ATraceLargerThanItsLimitIsRefusedBeforeTheEpisodeRuns) {
  // kMaxTracedObstacleStates = 2^24 = 16,777,216: 10^6 steps with 17 obstacles is 1.7 x 10^7.
  Corridor c;
  c.config.max_steps = 1'000'000;
  auto planner = ofnav::makePlanner("astar", c.map);
  FixedCommand still({0.0, 0.0});
  const ofnav::StaticWorld world(c.map.distanceField());
  Obstacles obstacles;
  for (int k = 0; k < 17; ++k) {
    obstacles.push_back(std::make_unique<ofnav::LinearMotion>(
        world, ofnav::ObstacleState{{15.0, 0.5 + 0.2 * k}, {0.0, 0.0}, 0.05, true}));
  }
  try {
    ofnav::runEpisode(c.map, *planner, still, obstacles, c.config, true);
    ADD_FAILURE() << "expected the trace to be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_steps: a trace of up to 1000000 steps with 17 "
                                         "obstacles would keep more than 16777216"),
              std::string::npos)
        << e.what();
  }
}

TEST(Episode, AnObstacleDrivingIntoAStillRobotIsADynamicCollision) {
  Corridor c;
  auto planner = ofnav::makePlanner("astar", c.map);
  FixedCommand still({0.0, 0.0});
  const ofnav::StaticWorld world(c.map.distanceField());
  Obstacles obstacles;
  // 2 m ahead, closing at 0.5 m/s: contact when the gap 2 - 0.12 - 0.25 = 1.63 m is gone, 3.3 s.
  obstacles.push_back(std::make_unique<ofnav::LinearMotion>(
      world, ofnav::ObstacleState{{3.0, 2.0}, {-0.5, 0.0}, 0.25, true}));
  const auto m = ofnav::runEpisode(c.map, *planner, still, obstacles, c.config).metrics;
  EXPECT_EQ(m.outcome, EpisodeOutcome::CollisionDynamic);
  EXPECT_NEAR(m.steps, 66, 1);  // 1.63 / (0.5 * 0.05) = 65.2
  EXPECT_LT(m.min_separation_m, 0.0);
}

TEST(Episode, AReactingObstacleDoesNotWalkIntoAStillRobotButOneDrivenIntoStillCounts) {
  // The same disc as above, 2 m ahead and closing at 0.5 m/s. Reflecting, it turns back at
  // contact; yielding, it waits there. Either way the still robot runs out of time (max_steps
  // 400, 20 s) untouched, at a gap that never goes below 0.
  Corridor c;
  c.config.max_steps = 400;
  auto planner = ofnav::makePlanner("astar", c.map);
  const ofnav::StaticWorld world(c.map.distanceField());
  for (const auto reaction : {ofnav::ObstacleReaction::Reflect, ofnav::ObstacleReaction::Yield}) {
    SCOPED_TRACE(std::string(ofnav::toString(reaction)));
    FixedCommand still({0.0, 0.0});
    Obstacles obstacles;
    obstacles.push_back(std::make_unique<ofnav::LinearMotion>(
        world, ofnav::ObstacleState{{3.0, 2.0}, {-0.5, 0.0}, 0.25, true}, reaction));
    const auto m = ofnav::runEpisode(c.map, *planner, still, obstacles, c.config).metrics;
    EXPECT_EQ(m.outcome, EpisodeOutcome::Timeout);
    EXPECT_GE(m.min_separation_m, 0.0);
    // 65 steps of 0.025 m close the 1.63 m gap to 0.005 m; the 66th would overlap.
    EXPECT_NEAR(m.min_separation_m, 0.005, 1e-9);
  }
  // A robot that drives at 1 m/s into a yielding disc standing 1 m ahead still hits it: the
  // reaction protects a robot from the obstacles, not from itself.
  FixedCommand ahead({1.0, 0.0});
  Obstacles standing;
  standing.push_back(std::make_unique<ofnav::LinearMotion>(
      world, ofnav::ObstacleState{{2.0, 2.0}, {0.0, 0.0}, 0.25, true},
      ofnav::ObstacleReaction::Yield));
  const auto m = ofnav::runEpisode(c.map, *planner, ahead, standing, c.config).metrics;
  EXPECT_EQ(m.outcome, EpisodeOutcome::CollisionDynamic);
  EXPECT_NEAR(m.steps, 13, 1);  // (1 - 0.12 - 0.25) / (1 m/s * 0.05 s) = 12.6
}

TEST(Episode, StandingStillTimesOutAndBadGoalsFailToPlan) {
  Corridor c;
  c.config.max_steps = 50;
  auto planner = ofnav::makePlanner("astar", c.map);
  FixedCommand still({0.0, 0.0});
  Obstacles none;
  auto r = ofnav::runEpisode(c.map, *planner, still, none, c.config, true);
  EXPECT_EQ(r.metrics.outcome, EpisodeOutcome::Timeout);
  EXPECT_EQ(r.metrics.steps, 50);
  EXPECT_EQ(r.trace.size(), 50u);
  EXPECT_EQ(r.metrics.mean_speed_mps, 0.0);
  c.config.goal = {19.0, 3.95};  // inside the robot radius of the wall
  r = ofnav::runEpisode(c.map, *planner, still, none, c.config);
  EXPECT_EQ(r.metrics.outcome, EpisodeOutcome::PlanningFailed);
  EXPECT_EQ(r.metrics.plan_status, ofnav::PlanStatus::GoalOccupied);
  EXPECT_EQ(r.metrics.steps, 0);
}

TEST(Episode, SameSeedSameEpisode) {
  Corridor c;
  auto run = [&](std::uint64_t seed) {
    auto planner = ofnav::makePlanner("improved-astar", c.map);
    ofnav::Ofmpc ofmpc(c.map.distanceField(), c.config.limits, c.config.robot_radius_m,
                       c.config.dt);
    const ofnav::StaticWorld world(c.map.distanceField());
    Obstacles obstacles;
    for (int i = 0; i < 3; ++i) {
      obstacles.push_back(std::make_unique<ofnav::RandomWalkMotion>(
          world, ofnav::ObstacleState{{6.0 + 4.0 * i, 1.0 + i}, {0.0, 0.0}, 0.25, true},
          ofnav::RandomWalkParams{}, ofnav::Rng(seed).split(static_cast<std::uint64_t>(i))));
    }
    return ofnav::runEpisode(c.map, *planner, ofmpc, obstacles, c.config, true);
  };
  const auto a = run(9), b = run(9);
  EXPECT_EQ(a.metrics.outcome, b.metrics.outcome);
  EXPECT_EQ(a.metrics.steps, b.metrics.steps);
  ASSERT_EQ(a.trace.size(), b.trace.size());
  for (std::size_t k = 0; k < a.trace.size(); ++k) {
    ASSERT_EQ(a.trace[k].pose, b.trace[k].pose) << k;
    ASSERT_EQ(a.trace[k].command, b.trace[k].command) << k;
  }
  EXPECT_EQ(a.metrics.path_length_m, b.metrics.path_length_m);
  EXPECT_EQ(a.metrics.min_separation_m, b.metrics.min_separation_m);
}

TEST(Episode, ConfigIsValidated) {
  EpisodeConfig cfg;
  cfg.dt = 0.0;
  EXPECT_THROW(cfg.validate(), std::invalid_argument);
  cfg = {};
  cfg.max_steps = 0;
  EXPECT_THROW(cfg.validate(), std::invalid_argument);
}

TEST(Episode, PerceptionNoiseIsSeededAndOnlyChangesWhatTheControllerSees) {
  // A controller that records what it was shown.
  class Recorder final : public ofnav::Controller {
   public:
    std::vector<Vec2> seen;
    std::string_view name() const override { return "recorder"; }

   private:
    void doReset(const ofnav::ReferencePath&) override {}
    ofnav::ControlResult doCompute(const ofnav::ControlInput& in) override {
      seen.push_back(in.obstacles[0].position);
      return {};
    }
  };
  Corridor c;
  c.config.max_steps = 20;
  c.config.perception = {0.1, 0.0};
  auto planner = ofnav::makePlanner("astar", c.map);
  const ofnav::StaticWorld world(c.map.distanceField());
  auto run = [&](std::uint64_t seed) {
    c.config.perception_seed = seed;
    Obstacles obstacles;
    obstacles.push_back(std::make_unique<ofnav::LinearMotion>(
        world, ofnav::ObstacleState{{10.0, 2.0}, {0.0, 0.0}, 0.25, true}));
    Recorder rec;
    ofnav::runEpisode(c.map, *planner, rec, obstacles, c.config);
    return rec.seen;
  };
  const auto a = run(1), b = run(1), d = run(2);
  EXPECT_EQ(a, b);  // same seed, same noise
  EXPECT_NE(a, d);
  bool moved = false;
  for (const Vec2& p : a) moved = moved || (p - Vec2(10.0, 2.0)).norm() > 1e-6;
  EXPECT_TRUE(moved);  // the still obstacle was seen displaced by the noise
}

TEST(Episode, EveryCommandRespectsTheLimitsOverWholeEpisodes) {
  // Property test: 12 episodes on generated cluttered maps with random-walk and linear
  // obstacles; every command in every trace stays within v, omega and both acceleration limits.
  const ofnav::UnicycleLimits lim;
  const double dt = 0.05;
  int steps_checked = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    ofnav::MapGeneratorOptions mo;
    mo.kind = seed % 2 ? ofnav::MapKind::Random : ofnav::MapKind::Rooms;
    mo.width_m = 24.0;
    mo.height_m = 16.0;
    mo.density = 0.08;
    mo.seed = seed;
    const PlanningMap map(ofnav::generateMap(mo), {.inflation_radius_m = 0.12});
    Rng rng(seed * 31);
    ofnav::StartGoalSampling sg;
    sg.min_distance_m = 12.0;
    const auto pair = ofnav::sampleStartGoal(map, sg, rng);
    ASSERT_TRUE(pair) << seed;
    EpisodeConfig cfg;
    cfg.start = pair->first;
    cfg.goal = pair->second;
    cfg.max_steps = 1500;
    const ofnav::StaticWorld world(map.distanceField());
    Obstacles obstacles;
    for (int i = 0; i < 6; ++i) {
      const auto p = ofnav::sampleSpawnPoint(map, {}, 0.25,
                                             {Vec2(cfg.start.x, cfg.start.y), cfg.goal}, 1.5, rng);
      ASSERT_TRUE(p);
      const double heading = rng.uniform(-3.14159, 3.14159), speed = rng.uniform(0.2, 0.5);
      const ofnav::ObstacleState s{*p, speed * Vec2(std::cos(heading), std::sin(heading)), 0.25,
                                   true};
      if (i % 2) {
        obstacles.push_back(std::make_unique<ofnav::LinearMotion>(world, s));
      } else {
        obstacles.push_back(std::make_unique<ofnav::RandomWalkMotion>(
            world, s, ofnav::RandomWalkParams{}, rng.split(static_cast<std::uint64_t>(i))));
      }
    }
    auto planner = ofnav::makePlanner("improved-astar", map);
    ofnav::Ofmpc ofmpc(map.distanceField(), lim, cfg.robot_radius_m, dt);
    const auto r = ofnav::runEpisode(map, *planner, ofmpc, obstacles, cfg, true);
    ASSERT_NE(r.metrics.outcome, EpisodeOutcome::PlanningFailed) << seed;
    UnicycleCommand prev{};
    for (const auto& step : r.trace) {
      const UnicycleCommand& u = step.command;
      ASSERT_GE(u.v, lim.v_min - 1e-12) << seed;
      ASSERT_LE(u.v, lim.v_max + 1e-12) << seed;
      ASSERT_LE(std::abs(u.omega), lim.omega_max + 1e-12) << seed;
      ASSERT_LE(std::abs(u.v - prev.v), lim.a_max * dt + 1e-12) << seed;
      ASSERT_LE(std::abs(u.omega - prev.omega), lim.alpha_max * dt + 1e-12) << seed;
      prev = u;
      ++steps_checked;
    }
  }
  EXPECT_GT(steps_checked, 3000);
}

TEST(EpisodeStepper, PerceivesOnceAStepAndEndsLikeRunEpisode) {
  // A still obstacle seen through noise (sigma 0.1 m): asking input() twice in one step gives
  // the same draw, and a caller sending OFMPC's commands ends where runEpisode ends.
  Corridor c;
  c.config.perception = {0.1, 0.0};
  c.config.perception_seed = 5;
  auto planner = ofnav::makePlanner("improved-astar", c.map);
  const ofnav::StaticWorld world(c.map.distanceField());
  auto obstacle = [&] {
    Obstacles o;
    o.push_back(std::make_unique<ofnav::LinearMotion>(
        world, ofnav::ObstacleState{{10.0, 3.3}, {0.0, 0.0}, 0.25, true}));
    return o;
  };
  ofnav::Ofmpc a(c.map.distanceField(), c.config.limits, c.config.robot_radius_m, c.config.dt);
  Obstacles oa = obstacle();
  const auto expected = ofnav::runEpisode(c.map, *planner, a, oa, c.config);

  ofnav::Ofmpc b(c.map.distanceField(), c.config.limits, c.config.robot_radius_m, c.config.dt);
  Obstacles ob = obstacle();
  ofnav::EpisodeStepper stepper(c.map, *planner, b, ob, c.config);
  int steps = 0;
  while (stepper.running()) {
    const Vec2 first = stepper.input().obstacles[0].position;
    EXPECT_EQ(stepper.input().obstacles[0].position, first);  // no second draw
    EXPECT_EQ(stepper.input().step, steps);
    stepper.advance(b.compute(stepper.input()));
    ++steps;
  }
  const auto got = stepper.finish();
  EXPECT_EQ(got.metrics.outcome, expected.metrics.outcome);
  EXPECT_EQ(got.metrics.steps, expected.metrics.steps);
  EXPECT_EQ(got.final_pose, expected.final_pose);
  EXPECT_EQ(got.metrics.path_length_m, expected.metrics.path_length_m);
  EXPECT_EQ(got.metrics.controller.steps, expected.metrics.controller.steps);
  EXPECT_THROW(stepper.input(), std::logic_error);  // ended: nothing to perceive
}

TEST(EpisodeStepper, AFailedPlanEndsBeforeTheFirstStep) {
  Corridor c;
  c.config.goal = {50.0, 2.0};  // off the map
  auto planner = ofnav::makePlanner("astar", c.map);
  FixedCommand still({0.0, 0.0});
  Obstacles none;
  ofnav::EpisodeStepper stepper(c.map, *planner, still, none, c.config);
  EXPECT_FALSE(stepper.running());
  const auto r = stepper.finish();
  EXPECT_EQ(r.metrics.outcome, EpisodeOutcome::PlanningFailed);
  EXPECT_EQ(r.metrics.plan_status, ofnav::PlanStatus::GoalOutOfBounds);
  EXPECT_EQ(r.metrics.steps, 0);
}
