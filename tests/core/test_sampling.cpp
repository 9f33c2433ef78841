// Seeded sampling of starts, goals and obstacle spawn points, and perception noise.
#include <gtest/gtest.h>

#include <cmath>

#include "ofnav/map/map_generators.hpp"
#include "ofnav/planning/planner_factory.hpp"
#include "ofnav/world/sampling.hpp"

using ofnav::PlanningMap;
using ofnav::Rng;
using ofnav::Vec2;

namespace {
PlanningMap roomsMap() {
  ofnav::MapGeneratorOptions o;
  o.kind = ofnav::MapKind::Rooms;
  o.width_m = 30.0;
  o.height_m = 20.0;
  o.seed = 7;
  return PlanningMap(ofnav::generateMap(o), {.inflation_radius_m = 0.12});
}
}  // namespace

TEST(StartGoalSampling, PairsAreClearFarApartAndConnected) {
  const PlanningMap map = roomsMap();
  auto astar = ofnav::makePlanner("astar", map);
  ofnav::StartGoalSampling opt;  // clearance 0.5 m, distance 15 m
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    Rng rng(seed);
    const auto pair = ofnav::sampleStartGoal(map, opt, rng);
    ASSERT_TRUE(pair) << seed;
    const auto& [start, goal] = *pair;
    const Vec2 s(start.x, start.y);
    EXPECT_GE(map.distanceField().obstacleDistance(s), 0.5);
    EXPECT_GE(map.distanceField().obstacleDistance(goal), 0.5);
    EXPECT_GE((goal - s).norm(), 15.0);
    EXPECT_NEAR(start.yaw, std::atan2(goal.y() - s.y(), goal.x() - s.x()), 1e-12);  // faces it
    EXPECT_TRUE(astar->plan({s, goal, {}}).ok()) << seed;  // same connected region
  }
}

TEST(StartGoalSampling, DeterministicPerSeedAndHonestWhenImpossible) {
  const PlanningMap map = roomsMap();
  Rng a(3), b(3), c(4);
  const auto pa = ofnav::sampleStartGoal(map, {}, a);
  const auto pb = ofnav::sampleStartGoal(map, {}, b);
  const auto pc = ofnav::sampleStartGoal(map, {}, c);
  ASSERT_TRUE(pa && pb && pc);
  EXPECT_EQ(pa->first, pb->first);
  EXPECT_EQ(pa->second, pb->second);
  EXPECT_FALSE(pa->first == pc->first && pa->second == pc->second);
  ofnav::StartGoalSampling far;
  far.min_distance_m = 100.0;  // the map is 30 m x 20 m: its diagonal is 36 m
  far.max_attempts = 2000;
  Rng r(1);
  EXPECT_FALSE(ofnav::sampleStartGoal(map, far, r));
  far.min_clearance_m = -1.0;
  EXPECT_THROW(ofnav::sampleStartGoal(map, far, r), std::invalid_argument);
}

TEST(SpawnPoints, AreClearOfStaticObstaclesAndOfTheKeepOutPoints) {
  const PlanningMap map = roomsMap();
  Rng rng(12);
  const std::vector<Vec2> avoid{{5.0, 5.0}, {25.0, 15.0}};
  const ofnav::SpawnRegion region{{2.0, 2.0}, {28.0, 18.0}};
  for (int i = 0; i < 200; ++i) {
    const auto p = ofnav::sampleSpawnPoint(map, region, 0.25, avoid, 1.5, rng);
    ASSERT_TRUE(p);
    EXPECT_GE(map.distanceField().obstacleDistance(*p), 0.25);
    for (const Vec2& q : avoid) EXPECT_GE((*p - q).norm(), 1.5);
    EXPECT_GE(p->x(), 2.0);
    EXPECT_LE(p->x(), 28.0);
  }
  // A region inside a wall-free 1 m square whose keep-out covers all of it: nothing fits.
  EXPECT_FALSE(ofnav::sampleSpawnPoint(map, {{5.0, 5.0}, {5.5, 5.5}}, 0.25, avoid, 1.5, rng, 500));
}

TEST(PerceptionNoise, ZeroIsPerfectAndTheSpreadMatches) {
  const ofnav::ObstacleState truth{{1.0, 2.0}, {0.3, -0.1}, 0.25, true};
  Rng rng(5);
  const ofnav::PerceptionNoise none;
  EXPECT_FALSE(none.enabled());
  const auto same = none.perceive(truth, rng);
  EXPECT_EQ(same.position, truth.position);
  EXPECT_EQ(same.velocity, truth.velocity);
  // 20,000 samples at 0.1 m: the sample standard deviation is within 5 % (its standard error is
  // 0.1 / sqrt(2 * 20000) = 0.0005 m, so 5 % is 10 standard errors).
  const ofnav::PerceptionNoise noisy{0.1, 0.05};
  double sx = 0, sxx = 0, sv = 0, svv = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const auto o = noisy.perceive(truth, rng);
    const double dx = o.position.x() - truth.position.x();
    const double dv = o.velocity.y() - truth.velocity.y();
    sx += dx;
    sxx += dx * dx;
    sv += dv;
    svv += dv * dv;
    ASSERT_EQ(o.radius, truth.radius);
  }
  EXPECT_NEAR(std::sqrt(sxx / n - (sx / n) * (sx / n)), 0.1, 0.005);
  EXPECT_NEAR(std::sqrt(svv / n - (sv / n) * (sv / n)), 0.05, 0.0025);
  EXPECT_THROW((ofnav::PerceptionNoise{-0.1, 0.0}.validate()), std::invalid_argument);
}
