// The planner conformance suite (issue 5, §3): every planner the factory builds reports the
// right status for an occupied start, an occupied goal, an unreachable goal and an outside
// point, and returns a path whose endpoints are the request's and which the inflated robot can
// follow without touching an obstacle.
//
// Shared by two test programs, each instantiating PlannerConformance over the planners it can
// build (INSTANTIATE_TEST_SUITE_P with planner names, plannerConformanceName as the name
// generator): tests/core (the built-in planners; core only, so it also runs under ASan) and
// tests/ompl (rrt-star, which needs the OMPL adapter). Include it from one .cpp per program.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "ofnav/map/map_generators.hpp"
#include "ofnav/planning/planner_factory.hpp"

namespace ofnav::conformance {

constexpr double kInflation = 0.12;

/// 20 m x 12 m at 0.2 m/cell: a wall at x in [8, 9) with one 1.2 m gap at y in [2, 3.2), a
/// closed box around (16, 9), and a block at (4, 6).
inline OccupancyGrid conformanceGrid() {
  OccupancyGrid g(100, 60, 0.2);
  for (int r = 0; r < 60; ++r) {
    if (r >= 10 && r < 16) continue;  // the gap
    for (int c = 40; c < 45; ++c) g.set({c, r}, CellState::Occupied);
  }
  for (int c = 75; c < 86; ++c) {  // box walls around (16, 9): x in [15, 17.2), y in [8, 10.2)
    g.set({c, 40}, CellState::Occupied);
    g.set({c, 50}, CellState::Occupied);
  }
  for (int r = 40; r <= 50; ++r) {
    g.set({75, r}, CellState::Occupied);
    g.set({85, r}, CellState::Occupied);
  }
  for (int r = 28; r < 32; ++r) {
    for (int c = 18; c < 22; ++c) g.set({c, r}, CellState::Occupied);
  }
  return g;
}

/// The smallest obstacle distance [m] along a polyline, sampled every centimetre (exact
/// DistanceField::obstacleDistance at each sample).
inline double minObstacleDistanceAlong(const DistanceField& field, const std::vector<Vec2>& pts) {
  double worst = 1e9;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const Vec2 d = pts[i + 1] - pts[i];
    const int n = std::max(1, static_cast<int>(std::ceil(d.norm() / 0.01)));
    for (int k = 0; k <= n; ++k) {
      worst = std::min(worst, field.obstacleDistance(pts[i] + d * (static_cast<double>(k) / n)));
    }
  }
  return worst;
}

class PlannerConformance : public ::testing::TestWithParam<std::string> {
 protected:
  PlanningMap map{conformanceGrid(), {UnknownCells::Occupied, true, kInflation}};
  PlanResult plan(Vec2 start, Vec2 goal) {
    auto planner = makePlanner(GetParam(), map);
    EXPECT_EQ(planner->name(), GetParam());
    return planner->plan({start, goal, {}});
  }
};

TEST_P(PlannerConformance, ReportsTheRightFailureStatus) {
  EXPECT_EQ(plan({4.1, 6.1}, {18.0, 2.0}).status, PlanStatus::StartOccupied);  // inside the block
  EXPECT_EQ(plan({2.0, 6.0}, {8.5, 6.0}).status, PlanStatus::GoalOccupied);    // inside the wall
  EXPECT_EQ(plan({2.0, 6.0}, {4.35, 6.1}).status, PlanStatus::GoalOccupied);   // within 0.12 m
  EXPECT_EQ(plan({2.0, 6.0}, {16.1, 9.1}).status, PlanStatus::NoPath);         // in the box
  EXPECT_EQ(plan({-1.0, 6.0}, {18.0, 2.0}).status, PlanStatus::StartOutOfBounds);
  EXPECT_EQ(plan({2.0, 6.0}, {18.0, 12.5}).status, PlanStatus::GoalOutOfBounds);
  EXPECT_EQ(plan({std::nan(""), 6.0}, {18.0, 2.0}).status, PlanStatus::InvalidRequest);
}

TEST_P(PlannerConformance, ThePathJoinsTheRequestAndIsFreeForTheInflatedRobot) {
  const Vec2 start{2.05, 10.3}, goal{18.3, 1.1};
  const PlanResult r = plan(start, goal);
  ASSERT_EQ(r.status, PlanStatus::Success);
  ASSERT_GE(r.path.waypoints.size(), 2u);
  EXPECT_EQ(r.path.waypoints.front(), start);
  EXPECT_EQ(r.path.waypoints.back(), goal);
  ASSERT_GE(r.path.dense.size(), 2u);
  EXPECT_EQ(r.path.dense.front(), start);
  EXPECT_EQ(r.path.dense.back(), goal);
  // Every point of the path, sampled every 1 cm, keeps the robot disc clear.
  const auto& pts = r.path.dense;
  EXPECT_GE(minObstacleDistanceAlong(map.distanceField(), pts), kInflation - 1e-9);
  // It goes through the gap: the wall is crossed at y in [2, 3.2).
  bool through_gap = false;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    if (pts[i].x() < 8.5 && pts[i + 1].x() >= 8.5)
      through_gap = pts[i].y() > 2.0 && pts[i].y() < 3.2;
  }
  EXPECT_TRUE(through_gap);
}

// The harness builds one planner per thread and reuses it for every episode the thread runs
// (eval::evaluate), so an answer must not depend on the queries asked before it: a planner that
// has answered others (a success, a refusal, an unreachable goal, a long detour) gives the same
// path as a fresh one.
TEST_P(PlannerConformance, AnAnswerDoesNotDependOnEarlierQueries) {
  const Vec2 start{2.05, 10.3}, goal{18.3, 1.1};
  auto used = makePlanner(GetParam(), map);
  for (const auto& [a, b] : std::vector<std::pair<Vec2, Vec2>>{{{18.0, 11.0}, {1.0, 1.0}},
                                                               {{2.0, 6.0}, {16.1, 9.1}},
                                                               {{4.1, 6.1}, {18.0, 2.0}},
                                                               {{12.0, 2.0}, {10.0, 11.0}}}) {
    used->plan({a, b, {}});
  }
  const PlanResult again = used->plan({start, goal, {}});
  const PlanResult fresh = plan(start, goal);
  ASSERT_EQ(again.status, fresh.status);
  EXPECT_EQ(again.path.waypoints, fresh.path.waypoints);
  EXPECT_EQ(again.path.dense, fresh.path.dense);
  EXPECT_EQ(again.path.cells, fresh.path.cells);
  EXPECT_EQ(again.stats.expansions, fresh.stats.expansions);
  EXPECT_EQ(again.stats.search_cost, fresh.stats.search_cost);
}

/// "improved-astar" -> "improved_astar": gtest's parameter names allow [A-Za-z0-9_] only.
inline std::string plannerConformanceName(const ::testing::TestParamInfo<std::string>& info) {
  std::string n = info.param;
  std::replace(n.begin(), n.end(), '-', '_');
  return n;
}

}  // namespace ofnav::conformance
