// Key-turning-node extraction (paper §III-2): the area method on cells, shortcut segments that
// stay free for the inflated robot, and the fixed point of the extraction loop.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <vector>

#include "core_test_support.hpp"
#include "ofnav/map/map_generators.hpp"
#include "ofnav/map/occupancy_grid.hpp"
#include "ofnav/planning/grid_astar.hpp"
#include "ofnav/planning/key_turning_nodes.hpp"
#include "ofnav/planning/path_utils.hpp"
#include "ofnav/planning/planner_factory.hpp"
#include "ofnav/planning/planning_map.hpp"
#include "ofnav/random/rng.hpp"

using ofnav::Cell;
using ofnav::CellState;
using ofnav::KeyTurningNodeOptions;
using ofnav::OccupancyGrid;
using ofnav::PlanningMap;
using ofnav::PlanningMapOptions;
using ofnav::PlanRequest;
using ofnav::PlanResult;
using ofnav::removeCollinear;
using ofnav::Rng;
using ofnav::Vec2;

using Indices = std::vector<std::size_t>;

// --- removeCollinear (the area method) ----------------------------------------------------

TEST(RemoveCollinear, DegenerateInputs) {
  EXPECT_EQ(removeCollinear({}), Indices{});
  EXPECT_EQ(removeCollinear({{3, 4}}), (Indices{0}));
  EXPECT_EQ(removeCollinear({{3, 4}, {4, 4}}), (Indices{0, 1}));
}

TEST(RemoveCollinear, StraightLineKeepsOnlyEndpoints) {
  EXPECT_EQ(removeCollinear({{0, 0}, {1, 0}, {2, 0}, {3, 0}, {4, 0}}), (Indices{0, 4}));
  EXPECT_EQ(removeCollinear({{2, 5}, {2, 4}, {2, 3}}), (Indices{0, 2}));
}

TEST(RemoveCollinear, LShapeKeepsTheCorner) {
  // (0,0) (1,0) (2,0) | (2,1) (2,2): the corner is index 2.
  EXPECT_EQ(removeCollinear({{0, 0}, {1, 0}, {2, 0}, {2, 1}, {2, 2}}), (Indices{0, 2, 4}));
}

TEST(RemoveCollinear, DiagonalLineKeepsOnlyEndpoints) {
  // An 8-connected diagonal run: all cells are on one line.
  EXPECT_EQ(removeCollinear({{0, 0}, {1, 1}, {2, 2}, {3, 3}}), (Indices{0, 3}));
  EXPECT_EQ(removeCollinear({{5, 0}, {4, 1}, {3, 2}}), (Indices{0, 2}));
}

TEST(RemoveCollinear, FourConnectedStaircaseKeepsEveryCorner) {
  // (0,0) (1,0) (1,1) (2,1) (2,2): every interior triangle has non-zero area, so nothing goes;
  // the area method is exact and does not smooth staircases (that is the shortcut step's job).
  EXPECT_EQ(removeCollinear({{0, 0}, {1, 0}, {1, 1}, {2, 1}, {2, 2}}), (Indices{0, 1, 2, 3, 4}));
}

TEST(RemoveCollinear, StraightThenDiagonal) {
  // (0,0) (1,0) (2,0) (3,1) (4,2): one turn at (2,0).
  EXPECT_EQ(removeCollinear({{0, 0}, {1, 0}, {2, 0}, {3, 1}, {4, 2}}), (Indices{0, 2, 4}));
}

// --- extractKeyTurningNodes -----------------------------------------------------------------

TEST(ExtractKeyTurningNodes, RemovesACornerWithAFreeShortcut) {
  // Open 20x20 at 0.2 with a blocked border: (1,1) -> (1,3) -> (3,3) m: the diagonal shortcut
  // stays >= 1 m from the border, far more than 0.12 + 0.05.
  const PlanningMap map(OccupancyGrid(20, 20, 0.2));
  const std::vector<Vec2> pts{{1.0, 1.0}, {1.0, 3.0}, {3.0, 3.0}};
  const auto out = ofnav::extractKeyTurningNodes(pts, map, KeyTurningNodeOptions{});
  EXPECT_EQ(out, (std::vector<Vec2>{{1.0, 1.0}, {3.0, 3.0}}));
}

TEST(ExtractKeyTurningNodes, KeepsACornerAroundAnObstacle) {
  // The same corner with a 1 m square block in the inside of the turn, cells 7..11 (x, y in
  // [1.4, 2.4)): the diagonal (1,1) -> (3,3) crosses it, so (1,3) is a key turning node.
  OccupancyGrid g(20, 20, 0.2);
  for (int r = 7; r <= 11; ++r)
    for (int c = 7; c <= 11; ++c) g.set({c, r}, CellState::Occupied);
  const PlanningMap map(g);
  const std::vector<Vec2> pts{{1.0, 1.0}, {1.0, 3.0}, {3.0, 3.0}};
  EXPECT_FALSE(map.segmentFree(pts[0], pts[2], 0.17));
  EXPECT_EQ(ofnav::extractKeyTurningNodes(pts, map, KeyTurningNodeOptions{}), pts);
  // Two points (or fewer) are returned unchanged.
  const std::vector<Vec2> two{{1.0, 1.0}, {3.0, 3.0}};
  EXPECT_EQ(ofnav::extractKeyTurningNodes(two, map, KeyTurningNodeOptions{}), two);
}

TEST(ExtractKeyTurningNodes, InvalidOptionsThrow) {
  const PlanningMap map(OccupancyGrid(5, 5, 0.2));
  const std::vector<Vec2> pts{{0.3, 0.3}, {0.5, 0.5}, {0.7, 0.3}};
  KeyTurningNodeOptions o;
  o.robot_radius_m = -0.1;
  EXPECT_THROW(ofnav::extractKeyTurningNodes(pts, map, o), std::invalid_argument);
  o = {};
  o.margin_m = std::nan("");
  EXPECT_THROW(ofnav::extractKeyTurningNodes(pts, map, o), std::invalid_argument);
}

// --- improved-astar -------------------------------------------------------------------------

TEST(ImprovedAStar, OpenMapGivesTwoWaypoints) {
  const OccupancyGrid g(50, 40, 0.2);
  PlanningMapOptions o;
  o.inflation_radius_m = 0.12;
  const PlanningMap map(g, o);
  auto planner = ofnav::makePlanner("improved-astar", map);
  PlanRequest r;
  r.start = g.cellCenter({3, 4});
  r.goal = g.cellCenter({45, 33});
  const PlanResult res = planner->plan(r);
  ASSERT_TRUE(res.ok());
  EXPECT_EQ(res.path.waypoints, (std::vector<Vec2>{r.start, r.goal}));
  // The dense path is the straight line at <= 0.1 m spacing.
  EXPECT_NEAR(ofnav::polylineLength(res.path.dense), (r.goal - r.start).norm(), 1e-9);
  EXPECT_GT(res.path.cells.size(), 2u);
}

using ofnav::test::randomTraversable;

namespace {

// Minimum of the exact obstacle distance (DistanceField::obstacleDistance, itself checked
// against a brute force in test_distance_field.cpp) over points sampled every `step` metres
// along a -> b (both ends).
double minClearanceAlong(const PlanningMap& map, const Vec2& a, const Vec2& b, double step) {
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
  double m = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= n; ++i)
    m = std::min(m,
                 map.distanceField().obstacleDistance(a + (b - a) * (static_cast<double>(i) / n)));
  return m;
}

// Runs the improved-astar properties on >= 50 random maps for one KTN margin.
void checkImprovedAStarProperties(double margin_m) {
  // The A* plans with inflation 0.12 m at 0.2 m/cell, 8-connected, with the default SDM
  // (L = 0.4, a = 1); shortcuts must keep robot_radius_m + margin_m = 0.12 + margin_m.
  //
  // Shortcut segments (those that replaced removed nodes) are guaranteed by segmentFree to
  // stay at least robot_radius_m + margin_m from every obstacle, exactly (it samples every
  // 0.05 m and asks for radius + 0.025 m, the most the distance can dip between samples). We
  // sample every 0.01 m, so we may read up to 0.005 m below the true minimum: bound radius - 0.005.
  //
  // Segments kept from the A* path (no node removed between their ends) join traversable cell
  // centres along a straight run of the path. They are only guaranteed the traversability
  // bound, the inflation radius 0.12 m (minus the same 0.005 m sampling tolerance).
  ofnav::PlannerSettings settings;
  settings.connectivity = ofnav::Connectivity::Eight;
  settings.key_turning_nodes.margin_m = margin_m;
  const KeyTurningNodeOptions& ktn = settings.key_turning_nodes;
  const double radius = ktn.robot_radius_m + ktn.margin_m;
  const double inflation = 0.12;
  int checked = 0, with_interior = 0, shortcuts = 0;
  for (std::uint64_t seed = 1; checked < 60 && seed <= 200; ++seed) {
    ofnav::MapGeneratorOptions mo;
    mo.kind = ofnav::MapKind::Random;
    mo.width_m = 8.0 + static_cast<double>(seed % 5);
    mo.height_m = 6.0 + static_cast<double>(seed % 3);
    mo.resolution = 0.2;
    mo.seed = seed;
    mo.density = 0.15 + 0.05 * static_cast<double>(seed % 4);
    PlanningMapOptions po;
    po.inflation_radius_m = inflation;
    const PlanningMap map(ofnav::generateMap(mo), po);
    Rng r(seed);
    const auto s = randomTraversable(r, map);
    const auto t = randomTraversable(r, map);
    if (!s || !t) continue;
    PlanRequest req;
    req.start = map.grid().cellCenter(*s);
    req.goal = map.grid().cellCenter(*t);
    auto astar = ofnav::makePlanner("astar", map, settings);
    auto sdm = ofnav::makePlanner("sdm-astar", map, settings);
    auto improved = ofnav::makePlanner("improved-astar", map, settings);
    const PlanResult ra = astar->plan(req);
    const PlanResult rs = sdm->plan(req);
    const PlanResult ri = improved->plan(req);
    ASSERT_EQ(ra.status, ri.status) << "seed " << seed;
    ASSERT_EQ(rs.status, ri.status) << "seed " << seed;
    if (!ri.ok()) continue;
    ++checked;
    const auto& wp = ri.path.waypoints;
    ASSERT_GE(wp.size(), 2u);
    EXPECT_EQ(wp.front(), req.start);
    EXPECT_EQ(wp.back(), req.goal);
    // improved-astar runs the same search as sdm-astar, then only drops vertices.
    ASSERT_EQ(ri.path.cells, rs.path.cells) << "seed " << seed;
    // The polyline the extraction started from: the non-collinear cell centres.
    std::vector<Vec2> before;
    for (std::size_t i : removeCollinear(ri.path.cells))
      before.push_back(map.grid().cellCenter(ri.path.cells[i]));
    if (before.size() == 1) before.push_back(before.front());
    before.front() = req.start;
    before.back() = req.goal;
    // Every waypoint is one of those, in order; check each segment against its bound.
    std::size_t prev = 0;
    for (std::size_t k = 1; k < wp.size(); ++k) {
      std::size_t j = prev + 1;
      while (j < before.size() && before[j] != wp[k]) ++j;
      ASSERT_LT(j, before.size()) << "seed " << seed << ": waypoint " << k
                                  << " is not a path vertex";
      const bool shortcut = j > prev + 1;
      shortcuts += shortcut;
      EXPECT_GE(minClearanceAlong(map, wp[k - 1], wp[k], 0.01),
                (shortcut ? radius : inflation) - 0.005)
          << "seed " << seed << " segment " << k << (shortcut ? " (shortcut)" : " (kept)");
      prev = j;
    }
    // Fewer waypoints than the plain A* path, and shortcuts only shorten.
    EXPECT_LE(wp.size(), ra.path.waypoints.size()) << "seed " << seed;
    EXPECT_LE(wp.size(), rs.path.waypoints.size()) << "seed " << seed;
    EXPECT_LE(ofnav::polylineLength(wp), ofnav::polylineLength(rs.path.waypoints) + 1e-9)
        << "seed " << seed;
    // Fixed point: no interior waypoint can be removed any more.
    for (std::size_t k = 1; k + 1 < wp.size(); ++k) {
      EXPECT_FALSE(map.segmentFree(wp[k - 1], wp[k + 1], radius, ktn.sample_step_m))
          << "seed " << seed << " waypoint " << k << " is removable";
    }
    if (wp.size() > 2) ++with_interior;
  }
  EXPECT_GE(checked, 50);
  EXPECT_GE(with_interior, 20);  // the maps are cluttered enough to keep some turning nodes
  EXPECT_GE(shortcuts, 50);      // and shortcuts are actually taken
}

}  // namespace

TEST(ImprovedAStar, PropertiesOnRandomMapsDefaultMargin) {
  EXPECT_EQ(KeyTurningNodeOptions{}.margin_m, 0.2);  // the paper's delta (docs/planners.md)
  checkImprovedAStarProperties(KeyTurningNodeOptions{}.margin_m);
}

TEST(ImprovedAStar, PropertiesOnRandomMapsSmallMargin) {
  // With margin 0.05 m shortcuts clear 0.12 + 0.05 = 0.17 m; kept segments only the 0.12 m
  // inflation (a cell centre diagonal to an obstacle corner is 0.707 cells = 0.141 m from it).
  checkImprovedAStarProperties(0.05);
}

TEST(SegmentFree, IsExactAtAConvexObstacleCorner) {
  // A block covering [2, 4] x [2, 4] m (cells 10..19 at 0.2 m/cell). The segment
  // (3.075, 5.075) -> (5.075, 3.075) runs along x + y = 8.15 and passes the corner (4, 4) at
  // |4 + 4 - 8.15| / sqrt(2) = 0.1061 m without entering the block. A robot of radius 0.12 m
  // would hit the corner. segmentFree is conservative by at most half its 0.05 m sample
  // spacing, so it accepts radii up to 0.106 - 0.025 = 0.081 m for sure. (The bilinear
  // clearanceAt() reads about 0.16 m there, which is why shortcuts use the exact distance.)
  ofnav::OccupancyGrid g(40, 40, 0.2);
  for (int r = 10; r < 20; ++r)
    for (int c = 10; c < 20; ++c) g.set({c, r}, ofnav::CellState::Occupied);
  const PlanningMap map(g);
  const Vec2 a{3.075, 5.075}, b{5.075, 3.075};
  EXPECT_NEAR(map.distanceField().obstacleDistance({4.075, 4.075}), 0.075 * std::sqrt(2.0), 1e-12);
  EXPECT_FALSE(map.segmentFree(a, b, 0.12));
  EXPECT_TRUE(map.segmentFree(a, b, 0.08));
}
