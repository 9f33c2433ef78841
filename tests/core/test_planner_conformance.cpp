// The planner conformance suite (tests/planner_conformance.hpp) over the built-in planners,
// and Theta*'s own any-angle check.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "ofnav/planning/grid_astar.hpp"
#include "ofnav/planning/planner_factory.hpp"
#include "planner_conformance.hpp"

namespace ofnav::conformance {
namespace {

TEST(ThetaStar, IsAnyAngle) {
  // On an empty 20 x 12 m map, from the centre of cell (5, 5) = (1.1, 1.1) to that of
  // (90, 52) = (18.1, 10.5): one straight segment, |(17, 9.4)| = 19.4258 m, where 8-connected A*
  // needs 47 diagonal and 38 straight steps: 0.2 * (47 sqrt 2 + 38) = 20.8936 m.
  PlanningMap empty{OccupancyGrid(100, 60, 0.2), {UnknownCells::Occupied, true, kInflation}};
  const Vec2 a{1.1, 1.1}, b{18.1, 10.5};
  const PlanResult t = makePlanner("theta-star", empty)->plan({a, b, {}});
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t.path.waypoints.size(), 2u);
  EXPECT_NEAR(t.stats.search_cost, std::hypot(17.0, 9.4), 1e-9);
  const PlanResult g = makePlanner("astar", empty)->plan({a, b, {}});
  ASSERT_TRUE(g.ok());
  EXPECT_NEAR(g.stats.search_cost, 0.2 * (47 * std::sqrt(2.0) + 38), 1e-9);
}

// improved-astar with the ALT heuristic (SdmOptions::landmarks), which has no factory name of
// its own, under a test-only one, so that the suite covers it too.
const bool kLandmarksRegistered = [] {
  registerPlanner("improved-astar-landmarks",
                  [](const PlanningMap& map, const PlannerSettings& settings) {
                    PlannerSettings s = settings;
                    s.sdm.landmarks = 4;
                    GridAStarOptions o;
                    o.connectivity = s.connectivity;
                    o.dense_spacing_m = s.dense_spacing_m;
                    o.sdm = s.sdm;
                    o.key_turning_nodes = s.key_turning_nodes;
                    return std::unique_ptr<GlobalPlanner>(
                        std::make_unique<GridAStar>(map, o, "improved-astar-landmarks"));
                  });
  return true;
}();

INSTANTIATE_TEST_SUITE_P(EveryPlanner, PlannerConformance, ::testing::ValuesIn(plannerNames()),
                         plannerConformanceName);

}  // namespace
}  // namespace ofnav::conformance
