// rrt-star (OMPL's RRT*, include/ofnav/ompl/rrt_star.hpp): paths on hand-made maps, statuses,
// determinism per seed (also from two threads at once), options, and the factory registration;
// plus the shared planner conformance suite for it.
#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "ofnav/ompl/rrt_star.hpp"
#include "ofnav/planning/path_utils.hpp"
#include "planner_conformance.hpp"

namespace ofnav::conformance {
namespace {

// The suite over the adapter's planners (registerPlanners() runs here, at static
// initialisation, before the instantiation reads the names).
INSTANTIATE_TEST_SUITE_P(Ompl, PlannerConformance,
                         ::testing::ValuesIn(ofnav::ompl::registerPlanners()),
                         plannerConformanceName);

/// 10 m x 6 m at 0.2 m/cell with a wall at x in [4.8, 5.2) from the floor up to y = 4.4: the
/// way from the left half to the right half goes over its top.
OccupancyGrid wallGrid() {
  OccupancyGrid g(50, 30, 0.2);
  for (int r = 0; r < 22; ++r) {
    for (int c = 24; c < 26; ++c) g.set({c, r}, CellState::Occupied);
  }
  return g;
}

class RrtStarTest : public ::testing::Test {
 protected:
  PlanningMap map{wallGrid(), {UnknownCells::Occupied, true, kInflation}};
  const Vec2 start{1.03, 1.07};
  const Vec2 goal{8.91, 1.13};
  PlanResult plan(std::uint64_t seed, RrtStarOptions options = {}) const {
    ofnav::ompl::RrtStar planner(map, options);
    PlanRequest request{start, goal, {}};
    request.seed = seed;
    return planner.plan(request);
  }
};

TEST_F(RrtStarTest, FindsAPathOverTheWallThatIsClearForTheInflatedRobot) {
  const PlanResult r = plan(0);
  ASSERT_EQ(r.status, PlanStatus::Success);
  EXPECT_EQ(r.path.waypoints.front(), start);
  EXPECT_EQ(r.path.waypoints.back(), goal);
  EXPECT_EQ(r.path.dense.front(), start);
  EXPECT_EQ(r.path.dense.back(), goal);
  EXPECT_TRUE(r.path.cells.empty());
  EXPECT_GE(minObstacleDistanceAlong(map.distanceField(), r.path.dense), kInflation - 1e-9);
  // Over the top of the wall (y >= 4.4 + 0.12 where it crosses x = 5).
  double top = 0.0;
  for (const Vec2& p : r.path.dense) top = std::max(top, p.y());
  EXPECT_GE(top, 4.52);
  // Dense spacing <= 0.1 m; the search cost is the returned path's length.
  for (std::size_t i = 0; i + 1 < r.path.dense.size(); ++i) {
    EXPECT_LE((r.path.dense[i + 1] - r.path.dense[i]).norm(), 0.1 + 1e-9);
  }
  EXPECT_NEAR(r.stats.search_cost, polylineLength(r.path.waypoints), 1e-12);
  // The default budget ends the search: every iteration ran.
  EXPECT_EQ(r.stats.expansions, RrtStarOptions{}.iterations);
  EXPECT_GT(r.stats.generated, 1u);
  // No shorter than the straight-line bound over the wall's top corner, (1.03,1.07) ->
  // (5, 4.52) -> (8.91, 1.13): 5.258 + 5.175 = 10.43 m; and simplified, close to it.
  const double bound = (Vec2(5.0, 4.52) - start).norm() + (goal - Vec2(5.0, 4.52)).norm();
  EXPECT_GE(polylineLength(r.path.waypoints), bound - 0.25);  // the corner disc is round
  EXPECT_LE(polylineLength(r.path.waypoints), bound * 1.1);
}

TEST_F(RrtStarTest, TheSameSeedGivesTheSamePathOnAnyThread) {
  const PlanResult a = plan(42);
  ASSERT_TRUE(a.ok());
  // A fresh planner, and the same planner twice.
  EXPECT_EQ(plan(42).path.waypoints, a.path.waypoints);
  ofnav::ompl::RrtStar reused(map);
  PlanRequest request{start, goal, {}, 42};
  EXPECT_EQ(reused.plan(request).path.waypoints, a.path.waypoints);
  EXPECT_EQ(reused.plan(request).path.waypoints, a.path.waypoints);
  // Two threads planning at once (OMPL's RNGs are constructed concurrently, in either order).
  std::vector<std::vector<Vec2>> results(4);
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < results.size(); ++t) {
    threads.emplace_back([&, t] { results[t] = plan(t % 2 == 0 ? 42 : 7).path.waypoints; });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(results[0], a.path.waypoints);
  EXPECT_EQ(results[2], a.path.waypoints);
  EXPECT_EQ(results[1], plan(7).path.waypoints);
  EXPECT_EQ(results[3], results[1]);
}

TEST_F(RrtStarTest, DifferentSeedsGiveDifferentPaths) {
  const PlanResult a = plan(1);
  ASSERT_TRUE(a.ok());
  int differ = 0;
  for (std::uint64_t seed = 2; seed <= 4; ++seed) {
    const PlanResult b = plan(seed);
    ASSERT_TRUE(b.ok()) << seed;
    differ += b.path.waypoints != a.path.waypoints ? 1 : 0;
  }
  EXPECT_GE(differ, 2);
}

TEST_F(RrtStarTest, TheSimplifierShortensTheRawTree) {
  RrtStarOptions raw;
  raw.simplify = false;
  for (std::uint64_t seed = 0; seed < 3; ++seed) {
    const PlanResult r = plan(seed, raw), s = plan(seed);
    ASSERT_TRUE(r.ok() && s.ok()) << seed;
    EXPECT_LE(s.path.waypoints.size(), r.path.waypoints.size()) << seed;
    EXPECT_LE(polylineLength(s.path.waypoints), polylineLength(r.path.waypoints) + 1e-9) << seed;
    EXPECT_GE(minObstacleDistanceAlong(map.distanceField(), r.path.dense), kInflation - 1e-9);
  }
}

TEST_F(RrtStarTest, StatusesForOccupiedEndpointsAndNoPath) {
  ofnav::ompl::RrtStar planner(map);
  const auto status = [&](Vec2 s, Vec2 g) { return planner.plan({s, g, {}}).status; };
  EXPECT_EQ(status({5.0, 1.0}, goal), PlanStatus::StartOccupied);   // in the wall
  EXPECT_EQ(status(start, {5.0, 2.0}), PlanStatus::GoalOccupied);   // in the wall
  EXPECT_EQ(status(start, {4.7, 2.0}), PlanStatus::GoalOccupied);   // 0.1 m from it
  EXPECT_EQ(status(start, {0.05, 3.0}), PlanStatus::GoalOccupied);  // at the border
  EXPECT_EQ(status({-0.5, 1.0}, goal), PlanStatus::StartOutOfBounds);
  EXPECT_EQ(status(start, {8.0, 6.5}), PlanStatus::GoalOutOfBounds);
  PlanRequest bad{start, goal, {}};
  bad.limits.max_time_s = 0.0;
  EXPECT_EQ(planner.plan(bad).status, PlanStatus::InvalidRequest);
  // The wall up to the ceiling: the right half is unreachable.
  OccupancyGrid closed = wallGrid();
  for (int r = 22; r < 30; ++r) closed.set({24, r}, CellState::Occupied);
  const PlanningMap split{closed, {UnknownCells::Occupied, true, kInflation}};
  ofnav::ompl::RrtStar blocked(split);
  const PlanResult r = blocked.plan({start, goal, {}});
  EXPECT_EQ(r.status, PlanStatus::NoPath);
  EXPECT_EQ(r.stats.expansions, 0u);  // decided from the grid's components, without sampling
}

TEST_F(RrtStarTest, AnExactEndpointInsideTheInflationIsOccupiedEvenInATraversableCell) {
  // Radius 0.25 m, a wall at x in [2.0, 2.2): cell 8 (centre x = 1.7, 0.3 m of clearance) is
  // traversable, but its point x = 1.799 is only 0.201 m from the wall.
  OccupancyGrid g(30, 20, 0.2);
  for (int r = 0; r < 20; ++r) g.set({10, r}, CellState::Occupied);
  const PlanningMap m{g, {UnknownCells::Occupied, true, 0.25}};
  ASSERT_TRUE(m.traversable(Cell{8, 10}));
  ofnav::ompl::RrtStar planner(m);
  EXPECT_EQ(planner.plan({{1.799, 2.1}, {0.7, 2.1}, {}}).status, PlanStatus::StartOccupied);
  EXPECT_EQ(planner.plan({{0.7, 2.1}, {1.799, 2.1}, {}}).status, PlanStatus::GoalOccupied);
  EXPECT_EQ(planner.plan({{0.7, 2.1}, {1.7, 2.1}, {}}).status, PlanStatus::Success);
}

TEST_F(RrtStarTest, BudgetsEndTheSearchWithTheirOwnStatus) {
  RrtStarOptions one;
  one.iterations = 1;
  PlanResult r = plan(0, one);
  EXPECT_EQ(r.status, PlanStatus::IterationLimit);
  EXPECT_EQ(r.stats.expansions, 1u);
  // PlanLimits::max_expansions tightens the budget the same way.
  ofnav::ompl::RrtStar planner(map);
  PlanRequest request{start, goal, {}};
  request.limits.max_expansions = 3;
  r = planner.plan(request);
  EXPECT_EQ(r.status, PlanStatus::IterationLimit);
  EXPECT_EQ(r.stats.expansions, 3u);
  // A time cap that ends before the first sample.
  request.limits.max_expansions = 1'000'000;
  request.limits.max_time_s = 1e-9;
  r = planner.plan(request);
  EXPECT_EQ(r.status, PlanStatus::TimeLimit);
  RrtStarOptions quick;
  quick.max_time_s = 1e-6;
  quick.iterations = 1'000'000;
  EXPECT_EQ(plan(0, quick).status, PlanStatus::TimeLimit);  // CPU time: setup alone uses more
}

TEST_F(RrtStarTest, StartEqualsGoalAndAPointRobot) {
  ofnav::ompl::RrtStar planner(map);
  const PlanResult same = planner.plan({start, start, {}});
  ASSERT_EQ(same.status, PlanStatus::Success);
  EXPECT_EQ(same.path.waypoints.front(), start);
  EXPECT_EQ(same.path.waypoints.back(), start);
  // Radius 0: the path may touch the wall's faces but never enters a blocked cell.
  const PlanningMap point{wallGrid(), {UnknownCells::Occupied, true, 0.0}};
  ofnav::ompl::RrtStar p(point);
  const PlanResult r = p.plan({start, goal, {}});
  ASSERT_EQ(r.status, PlanStatus::Success);
  EXPECT_GT(minObstacleDistanceAlong(point.distanceField(), r.path.dense), 0.0);
}

TEST(RrtStarOptions, InvalidValuesAreRejectedByName) {
  const auto message = [](auto mutate) {
    RrtStarOptions o;
    mutate(o);
    try {
      o.validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message([](RrtStarOptions& o) { o.goal_bias = 1.5; }),
            "rrt-star.goal_bias = 1.5 is outside the allowed range [0, 1]");
  EXPECT_EQ(message([](RrtStarOptions& o) { o.range_m = -1.0; }),
            "rrt-star.range_m = -1 is outside the allowed range [0, 1e+06]");
  EXPECT_EQ(message([](RrtStarOptions& o) { o.rewire_factor = 0.5; }),
            "rrt-star.rewire_factor = 0.5 is outside the allowed range [1, 100]");
  EXPECT_EQ(message([](RrtStarOptions& o) { o.iterations = 0; }),
            "rrt-star.iterations = 0 is outside the allowed range [1, 1e+09]");
  EXPECT_EQ(message([](RrtStarOptions& o) { o.max_time_s = 0.0; }),
            "rrt-star.max_time_s = 0 is outside the allowed range [1e-06, 3600]");
  EXPECT_EQ(message([](RrtStarOptions& o) { o.max_time_s = std::nan(""); }),
            "rrt-star.max_time_s = nan is outside the allowed range [1e-06, 3600]");
  EXPECT_EQ(message([](RrtStarOptions& o) { o.dense_spacing_m = 0.0; }),
            "rrt-star.dense_spacing_m = 0 is outside the allowed range [0.001, 100]");
  EXPECT_EQ(message([](RrtStarOptions&) {}), "accepted");
  const PlanningMap map{wallGrid()};
  RrtStarOptions bad;
  bad.goal_bias = -0.1;
  EXPECT_THROW(ofnav::ompl::RrtStar(map, bad), std::invalid_argument);
  PlannerSettings settings;
  settings.rrt_star.iterations = 0;
  EXPECT_THROW(makePlanner("rrt-star", map, settings), std::invalid_argument);
}

TEST(RrtStarRegistration, IsIdempotentAndForwardsTheSettings) {
  const auto& names = ofnav::ompl::registerPlanners();
  EXPECT_EQ(&names, &ofnav::ompl::registerPlanners());
  ASSERT_EQ(names, std::vector<std::string>{"rrt-star"});
  const auto all = plannerNames();
  EXPECT_EQ(std::count(all.begin(), all.end(), "rrt-star"), 1);
  EXPECT_EQ(all.back(), "rrt-star");  // after the built-in planners
  // Registering the name again by hand is refused.
  EXPECT_THROW(registerPlanner("rrt-star",
                               [](const PlanningMap& m, const PlannerSettings&) {
                                 return std::make_unique<ofnav::ompl::RrtStar>(m);
                               }),
               std::invalid_argument);
  const PlanningMap map{wallGrid(), {UnknownCells::Occupied, true, kInflation}};
  PlannerSettings settings;
  settings.rrt_star.iterations = 1500;
  settings.dense_spacing_m = 0.25;
  auto planner = makePlanner("rrt-star", map, settings);
  EXPECT_EQ(planner->name(), "rrt-star");
  const PlanResult r = planner->plan({{1.03, 1.07}, {8.91, 1.13}, {}});
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.stats.expansions, 1500u);
  for (std::size_t i = 0; i + 1 < r.path.dense.size(); ++i) {
    EXPECT_LE((r.path.dense[i + 1] - r.path.dense[i]).norm(), 0.25 + 1e-9);
  }
}

}  // namespace
}  // namespace ofnav::conformance
