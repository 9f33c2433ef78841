// Scenario instantiation: seeded, paired, and honouring every spawn rule.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "ofnav/scenario/scenario.hpp"

namespace ofnav {
namespace {

constexpr double kPi = 3.14159265358979323846;

ScenarioSpec baseSpec() {
  ScenarioSpec s;
  s.name = "test";
  MapGeneratorOptions g;
  g.kind = MapKind::Random;
  g.width_m = 24.0;
  g.height_m = 16.0;
  g.seed = 5;
  g.density = 0.08;
  s.map.generator = g;
  s.start_goal.sampling.min_distance_m = 12.0;
  return s;
}

ObstacleGroupSpec group(MotionModel model, int count, std::string name) {
  ObstacleGroupSpec g;
  g.name = std::move(name);
  g.model = model;
  g.count = count;
  return g;
}

Scenario build(ScenarioSpec s, std::vector<std::vector<RecordedTrack>> tracks = {}) {
  OccupancyGrid grid = generateMap(*s.map.generator);
  return Scenario(std::move(s), std::move(grid), std::move(tracks));
}

double distanceToSegment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

TEST(Scenario, SameRunSeedSameEpisodeDifferentSeedsDiffer) {
  ScenarioSpec s = baseSpec();
  s.obstacles.push_back(group(MotionModel::Linear, 4, "lin"));
  s.obstacles.push_back(group(MotionModel::RandomWalk, 3, "rw"));
  const Scenario sc = build(s);
  InstanceResult a = sc.instantiate(42), b = sc.instantiate(42), c = sc.instantiate(43);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  EXPECT_EQ(a.instance.config.start.x, b.instance.config.start.x);
  EXPECT_EQ(a.instance.config.goal, b.instance.config.goal);
  EXPECT_EQ(a.instance.config.perception_seed, b.instance.config.perception_seed);
  ASSERT_EQ(a.instance.obstacles.size(), 7u);
  // The obstacles move identically for 200 steps (random walks included).
  for (int k = 0; k < 200; ++k) {
    for (std::size_t i = 0; i < 7; ++i) {
      ASSERT_EQ(a.instance.obstacles[i]->state().position,
                b.instance.obstacles[i]->state().position);
      a.instance.obstacles[i]->step(0.05);
      b.instance.obstacles[i]->step(0.05);
    }
  }
  EXPECT_NE(a.instance.config.goal, c.instance.config.goal);
}

TEST(Scenario, AddingAGroupKeepsTheStartAndGoalOfARunSeed) {
  // Stream layout: start/goal draw from stream 0, obstacles from stream 1.
  ScenarioSpec s = baseSpec();
  const Scenario empty = build(s);
  s.obstacles.push_back(group(MotionModel::Linear, 5, "lin"));
  const Scenario busy = build(s);
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    const InstanceResult a = empty.instantiate(seed), b = busy.instantiate(seed);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_EQ(a.instance.config.start.x, b.instance.config.start.x);
    EXPECT_EQ(a.instance.config.goal, b.instance.config.goal);
  }
}

TEST(Scenario, SpawnedObstaclesAreClearOfWallsRobotAndEachOther) {
  ScenarioSpec s = baseSpec();
  s.obstacles.push_back(group(MotionModel::Linear, 6, "lin"));
  s.obstacles.push_back(group(MotionModel::RandomWalk, 6, "rw"));
  s.obstacles[1].radius_m = 0.4;
  const Scenario sc = build(s);
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    const InstanceResult r = sc.instantiate(seed);
    ASSERT_TRUE(r.ok()) << r.detail;
    const EpisodeConfig& c = r.instance.config;
    const Vec2 start(c.start.x, c.start.y);
    const auto& obs = r.instance.obstacles;
    for (std::size_t i = 0; i < obs.size(); ++i) {
      const ObstacleState& o = obs[i]->state();
      const double keep = c.robot_radius_m + o.radius + 1.5;  // default keep_out_m = 1.5
      EXPECT_TRUE(sc.map().distanceField().isClear(o.position, o.radius));
      EXPECT_GE((o.position - start).norm(), keep);
      EXPECT_GE((o.position - c.goal).norm(), keep);
      const double speed = o.velocity.norm();
      EXPECT_GE(speed, 0.2 - 1e-12);
      EXPECT_LE(speed, 0.5 + 1e-12);
      for (std::size_t j = 0; j < i; ++j) {
        const ObstacleState& q = obs[j]->state();
        EXPECT_GE((o.position - q.position).norm(), o.radius + q.radius + 0.1 - 1e-12);
      }
    }
  }
}

TEST(Scenario, NearRouteAndCrossingHeadingsFollowTheStartGoalLine) {
  ScenarioSpec s = baseSpec();
  ObstacleGroupSpec g = group(MotionModel::Linear, 5, "crossers");
  g.spawn.near_route_m = 2.0;
  g.heading = HeadingMode::Crossing;
  g.crossing_spread_rad = 30.0 * kPi / 180.0;
  s.obstacles.push_back(g);
  const Scenario sc = build(s);
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const InstanceResult r = sc.instantiate(seed);
    ASSERT_TRUE(r.ok()) << r.detail;
    const Vec2 a(r.instance.config.start.x, r.instance.config.start.y);
    const Vec2 b = r.instance.config.goal;
    const Vec2 dir = (b - a).normalized();
    for (const auto& m : r.instance.obstacles) {
      const ObstacleState& o = m->state();
      EXPECT_LE(distanceToSegment(o.position, a, b), 2.0 + 1e-12);
      // Within 30 deg of perpendicular: |cos(angle to the route)| <= sin(30 deg) = 0.5.
      EXPECT_LE(std::abs(o.velocity.normalized().dot(dir)), 0.5 + 1e-9);
    }
  }
}

TEST(Scenario, ImpossibleSpawnIsReportedNotLooped) {
  ScenarioSpec s = baseSpec();
  ObstacleGroupSpec g = group(MotionModel::Linear, 1, "boxed");
  g.spawn.region = {Vec2(-50.0, -50.0), Vec2(-40.0, -40.0)};  // outside the map
  s.obstacles.push_back(g);
  const InstanceResult r = build(s).instantiate(1);
  EXPECT_EQ(r.status, InstanceStatus::NoSpawnPoint);
  EXPECT_NE(r.detail.find("obstacles[boxed]"), std::string::npos) << r.detail;
  EXPECT_TRUE(r.instance.obstacles.empty());

  ScenarioSpec far = baseSpec();
  far.start_goal.sampling.min_distance_m = 500.0;  // longer than the map's diagonal
  far.start_goal.sampling.max_attempts = 200;
  const InstanceResult no_pair = build(far).instantiate(1);
  EXPECT_EQ(no_pair.status, InstanceStatus::NoStartGoal);
  EXPECT_NE(no_pair.detail.find("min_clearance_m = 0.5 and min_distance_m = 500 in 200 attempts"),
            std::string::npos)
      << no_pair.detail;
}

TEST(Scenario, FixedStartGoalIsUsedVerbatim) {
  ScenarioSpec s = baseSpec();
  s.start_goal.mode = StartGoalMode::Fixed;
  s.start_goal.start = {1.5, 1.5, 0.25};
  s.start_goal.goal = Vec2(20.0, 12.0);
  const InstanceResult r = build(s).instantiate(9);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.instance.config.start.yaw, 0.25);
  EXPECT_EQ(r.instance.config.goal, Vec2(20.0, 12.0));
}

TEST(Scenario, WaypointObstaclesStartOnTheirRoute) {
  ScenarioSpec s = baseSpec();
  ObstacleGroupSpec g = group(MotionModel::Waypoints, 3, "shuttle");
  g.waypoints = {Vec2(2.0, 8.0), Vec2(22.0, 8.0)};
  g.spawn.keep_out_m = 0.0;
  s.obstacles.push_back(g);
  const InstanceResult r = build(s).instantiate(4);
  ASSERT_TRUE(r.ok()) << r.detail;
  ASSERT_EQ(r.instance.obstacles.size(), 3u);
  for (const auto& m : r.instance.obstacles) {
    EXPECT_NEAR(m->state().position.y(), 8.0, 1e-12);
    EXPECT_GE(m->state().position.x(), 2.0 - 1e-12);
    EXPECT_LE(m->state().position.x(), 22.0 + 1e-12);
  }
}

TEST(Scenario, RecordedGroupsReplayAllOrASeededSubsetOfTracks) {
  // Four pedestrians walking along y = 2 + k, x from 1 to 11 over 10 s.
  std::vector<RecordedTrack> tracks;
  for (int k = 0; k < 4; ++k) {
    RecordedTrack t;
    t.id = k;
    t.samples = {{0.0, Vec2(1.0, 2.0 + k)}, {10.0, Vec2(11.0, 2.0 + k)}};
    tracks.push_back(t);
  }
  ScenarioSpec s = baseSpec();
  s.start_goal.mode = StartGoalMode::Fixed;
  s.start_goal.start = {20.0, 14.0, 0.0};
  s.start_goal.goal = Vec2(3.0, 14.0);
  ObstacleGroupSpec g = group(MotionModel::Recorded, 0, "peds");
  g.recorded.file = "peds.txt";
  g.recorded.start_time_min_s = 2.0;
  g.recorded.start_time_max_s = 4.0;
  g.recorded.max_gap_s = 20.0;  // the two samples are 10 s apart
  s.obstacles.push_back(g);
  const InstanceResult all = build(s, {tracks}).instantiate(3);
  ASSERT_TRUE(all.ok());
  ASSERT_EQ(all.instance.obstacles.size(), 4u);
  // Started at recording time t0 in [2, 4]: x = 1 + t0 in [3, 5], velocity (1, 0) m/s.
  for (const auto& m : all.instance.obstacles) {
    EXPECT_TRUE(m->state().present);
    EXPECT_GE(m->state().position.x(), 3.0);
    EXPECT_LE(m->state().position.x(), 5.0);
    EXPECT_NEAR(m->state().velocity.x(), 1.0, 1e-12);
  }
  s.obstacles[0].count = 2;
  const Scenario two = build(s, {tracks});
  std::set<double> seen_y;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const InstanceResult r = two.instantiate(seed);
    ASSERT_EQ(r.instance.obstacles.size(), 2u);
    for (const auto& m : r.instance.obstacles) seen_y.insert(m->state().position.y());
  }
  EXPECT_EQ(seen_y.size(), 4u);  // over 20 seeds every track gets picked at least once
}

TEST(Scenario, RejectsTracksForTheWrongGroupsAndInvalidSpecs) {
  ScenarioSpec s = baseSpec();
  s.obstacles.push_back(group(MotionModel::Linear, 1, "lin"));
  RecordedTrack t;
  t.samples = {{0.0, Vec2(1, 1)}, {1.0, Vec2(2, 1)}};
  EXPECT_THROW(build(s, {{t}}), std::invalid_argument);
  ScenarioSpec bad = baseSpec();
  bad.dt = 0.0;
  EXPECT_THROW(build(bad), std::invalid_argument);
  ScenarioSpec slow = baseSpec();
  ObstacleGroupSpec g = group(MotionModel::Linear, 1, "lin");
  g.speed_min_mps = 0.5;
  g.speed_max_mps = 0.2;
  slow.obstacles.push_back(g);
  try {
    build(slow);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    // The range's upper end (speed_mps[1]) below its lower end.
    EXPECT_NE(std::string(e.what()).find("obstacles[lin].speed_mps[1]"), std::string::npos)
        << e.what();
  }
}

TEST(Scenario, OnlyLinearAndRandomWalkGroupsMayReactToTheRobot) {
  for (const MotionModel m : {MotionModel::Waypoints, MotionModel::Recorded}) {
    ObstacleGroupSpec g = group(m, 1, "replayed");
    g.waypoints = {Vec2(1, 1), Vec2(2, 1)};
    g.recorded.file = "peds.txt";
    g.reaction = ofnav::ObstacleReaction::Yield;
    try {
      g.validate();
      FAIL() << "expected std::invalid_argument for " << toString(m);
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("obstacles[replayed].reaction: 'yield' applies to "
                                           "linear and random_walk groups only"),
                std::string::npos)
          << e.what();
    }
    g.reaction = ofnav::ObstacleReaction::None;
    EXPECT_NO_THROW(g.validate()) << toString(m);
  }
  for (const MotionModel m : {MotionModel::Linear, MotionModel::RandomWalk}) {
    ObstacleGroupSpec g = group(m, 1, "moving");
    g.reaction = ofnav::ObstacleReaction::Reflect;
    EXPECT_NO_THROW(g.validate()) << toString(m);
  }
}

TEST(Scenario, AReactionOutsideTheEnumIsRefusedNotReadAsNone) {
  // A spec built in code can hold any integer; toString would print it as "none".
  ObstacleGroupSpec g = group(MotionModel::Linear, 1, "lin");
  g.reaction = static_cast<ofnav::ObstacleReaction>(7);
  try {
    g.validate();
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(
        std::string(e.what()).find("obstacles[lin].reaction: 7 is not none, reflect or yield"),
        std::string::npos)
        << e.what();
  }
}

TEST(RunSeed, IsAFixedHashIndependentOfTheRunCount) {
  std::set<std::uint64_t> seeds;
  for (std::uint64_t i = 0; i < 1000; ++i) seeds.insert(runSeed(7, i));
  EXPECT_EQ(seeds.size(), 1000u);
  EXPECT_EQ(runSeed(7, 3), runSeed(7, 3));
  EXPECT_NE(runSeed(7, 3), runSeed(8, 3));
}

}  // namespace
}  // namespace ofnav
