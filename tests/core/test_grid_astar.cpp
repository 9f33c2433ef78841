// Grid A* (astar / sdm-astar): statuses, optimality against an independent Dijkstra, path
// validity, search-buffer reuse, and the two SDM modes of eq. (1).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <queue>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "core_test_support.hpp"
#include "ofnav/map/map_generators.hpp"
#include "ofnav/map/occupancy_grid.hpp"
#include "ofnav/planning/grid_astar.hpp"
#include "ofnav/planning/landmarks.hpp"
#include "ofnav/planning/path_metrics.hpp"
#include "ofnav/planning/path_utils.hpp"
#include "ofnav/planning/planner_factory.hpp"
#include "ofnav/planning/planning_map.hpp"
#include "ofnav/random/rng.hpp"

using ofnav::Cell;
using ofnav::CellState;
using ofnav::Connectivity;
using ofnav::GridAStar;
using ofnav::GridAStarOptions;
using ofnav::OccupancyGrid;
using ofnav::PlanningMap;
using ofnav::PlanningMapOptions;
using ofnav::PlanRequest;
using ofnav::PlanResult;
using ofnav::PlanStatus;
using ofnav::Rng;
using ofnav::SdmMode;
using ofnav::SdmOptions;
using ofnav::Vec2;

using ofnav::test::randomGrid;
using ofnav::test::randomTraversable;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
const double kSqrt2 = std::sqrt(2.0);

PlanningMapOptions noBorder(double inflation = 0.0) {
  PlanningMapOptions o;
  o.border_is_obstacle = false;
  o.inflation_radius_m = inflation;
  return o;
}

PlanRequest request(const OccupancyGrid& g, Cell s, Cell goal) {
  PlanRequest r;
  r.start = g.cellCenter(s);
  r.goal = g.cellCenter(goal);
  return r;
}

GridAStarOptions astarOptions(Connectivity c = Connectivity::Eight) {
  GridAStarOptions o;
  o.connectivity = c;
  return o;
}

// SDM options with an unweighted heuristic (w = 1) unless asked: the exact-cost tests below
// need the search to be optimal for its penalised cost.
GridAStarOptions sdmOptions(SdmMode mode, double L, double weight,
                            Connectivity c = Connectivity::Eight, double heuristic_weight = 1.0) {
  GridAStarOptions o;
  o.connectivity = c;
  o.sdm = SdmOptions{L, weight, mode, heuristic_weight};
  return o;
}

// Independent reference: Dijkstra over the traversable cells with the same move model
// (orthogonal steps cost res, diagonal steps res*sqrt(2) and need both orthogonal neighbours
// traversable), plus an optional per-cell entry penalty (SDM accumulated mode). Returns the
// cost from `start` to every cell (+inf when unreachable).
std::vector<double> dijkstra(const PlanningMap& map, Cell start, Connectivity conn,
                             const std::vector<double>& entry_penalty = {}) {
  const OccupancyGrid& g = map.grid();
  const int w = g.width(), h = g.height();
  const double res = g.resolution();
  std::vector<double> dist(g.cellCount(), kInf);
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> pq;
  dist[g.index(start)] = 0.0;
  pq.push({0.0, g.index(start)});
  while (!pq.empty()) {
    const auto [d, i] = pq.top();
    pq.pop();
    if (d > dist[i]) continue;
    const Cell c = g.cellAt(i);
    for (int dr = -1; dr <= 1; ++dr) {
      for (int dc = -1; dc <= 1; ++dc) {
        if (dc == 0 && dr == 0) continue;
        const bool diagonal = dc != 0 && dr != 0;
        if (diagonal && conn == Connectivity::Four) continue;
        const Cell n{c.col + dc, c.row + dr};
        if (n.col < 0 || n.row < 0 || n.col >= w || n.row >= h || !map.traversable(n)) continue;
        if (diagonal && !(map.traversable(Cell{c.col + dc, c.row}) &&
                          map.traversable(Cell{c.col, c.row + dr}))) {
          continue;
        }
        const std::size_t ni = g.index(n);
        double nd = d + (diagonal ? res * kSqrt2 : res);
        if (!entry_penalty.empty()) nd += entry_penalty[ni];
        if (nd < dist[ni]) {
          dist[ni] = nd;
          pq.push({nd, ni});
        }
      }
    }
  }
  return dist;
}

double cellPathLength(const OccupancyGrid& g, const std::vector<Cell>& cells) {
  double len = 0.0;
  for (std::size_t i = 1; i < cells.size(); ++i)
    len += (g.cellCenter(cells[i]) - g.cellCenter(cells[i - 1])).norm();
  return len;
}

// Checks that a successful result is a valid grid path for `req` on `map`.
void expectValidPath(const PlanningMap& map, const PlanRequest& req, const PlanResult& res,
                     Connectivity conn) {
  const OccupancyGrid& g = map.grid();
  ASSERT_TRUE(res.ok());
  const auto& cells = res.path.cells;
  ASSERT_FALSE(cells.empty());
  EXPECT_EQ(cells.front(), *g.worldToCell(req.start));
  EXPECT_EQ(cells.back(), *g.worldToCell(req.goal));
  for (std::size_t i = 0; i < cells.size(); ++i) {
    ASSERT_TRUE(map.traversable(cells[i])) << "cell " << i;
    if (i == 0) continue;
    const int dc = cells[i].col - cells[i - 1].col;
    const int dr = cells[i].row - cells[i - 1].row;
    ASSERT_LE(std::abs(dc), 1);
    ASSERT_LE(std::abs(dr), 1);
    ASSERT_FALSE(dc == 0 && dr == 0) << "repeated cell " << i;
    if (conn == Connectivity::Four) {
      ASSERT_EQ(std::abs(dc) + std::abs(dr), 1) << "diagonal step in a 4-connected path";
    } else if (dc != 0 && dr != 0) {
      ASSERT_TRUE(map.traversable(Cell{cells[i - 1].col + dc, cells[i - 1].row}) &&
                  map.traversable(Cell{cells[i - 1].col, cells[i - 1].row + dr}))
          << "corner cut at step " << i;
    }
  }
  ASSERT_GE(res.path.waypoints.size(), 2u);
  EXPECT_EQ(res.path.waypoints.front(), req.start);
  EXPECT_EQ(res.path.waypoints.back(), req.goal);
  ASSERT_FALSE(res.path.dense.empty());
  EXPECT_EQ(res.path.dense.front(), req.start);
  EXPECT_EQ(res.path.dense.back(), req.goal);
}

}  // namespace

// --- Statuses -----------------------------------------------------------------------------

TEST(GridAStar, OutOfBounds) {
  const PlanningMap map(OccupancyGrid(10, 10, 0.2));  // covers [0, 2) x [0, 2)
  GridAStar astar(map, astarOptions());
  PlanRequest r;
  r.start = {-0.1, 0.5};
  r.goal = {1.0, 1.0};
  EXPECT_EQ(astar.plan(r).status, PlanStatus::StartOutOfBounds);
  r.start = {1.0, 1.0};
  r.goal = {2.0, 1.0};  // right edge is outside (half-open cells)
  EXPECT_EQ(astar.plan(r).status, PlanStatus::GoalOutOfBounds);
  r.start = {0.5, 2.5};
  EXPECT_EQ(astar.plan(r).status, PlanStatus::StartOutOfBounds);  // start is checked first
  const PlanResult failed = astar.plan(r);
  EXPECT_FALSE(failed.ok());
  EXPECT_TRUE(failed.path.waypoints.empty());
  EXPECT_TRUE(failed.path.cells.empty());
}

TEST(GridAStar, StartOrGoalOccupied) {
  OccupancyGrid g(10, 10, 0.2);
  g.set({5, 5}, CellState::Occupied);
  const PlanningMap map(g);
  GridAStar astar(map, astarOptions());
  EXPECT_EQ(astar.plan(request(g, {5, 5}, {1, 1})).status, PlanStatus::StartOccupied);
  EXPECT_EQ(astar.plan(request(g, {1, 1}, {5, 5})).status, PlanStatus::GoalOccupied);
  // Inflation 0.12 m at 0.2 m/cell: a free cell next to a wall has clearance 0.2 - 0.1 = 0.1 <
  // 0.12, so it is not traversable; a diagonal neighbour (sqrt(2)*0.2 - 0.1 = 0.183) is.
  PlanningMapOptions o;
  o.inflation_radius_m = 0.12;
  const PlanningMap inflated(g, o);
  GridAStar a2(inflated, astarOptions());
  EXPECT_EQ(a2.plan(request(g, {4, 5}, {2, 2})).status,
            PlanStatus::StartOccupied);  // next to (5,5)
  EXPECT_EQ(a2.plan(request(g, {0, 3}, {2, 2})).status,
            PlanStatus::StartOccupied);  // next to border
  EXPECT_EQ(a2.plan(request(g, {2, 2}, {5, 6})).status, PlanStatus::GoalOccupied);
  EXPECT_EQ(a2.plan(request(g, {4, 4}, {2, 2})).status, PlanStatus::Success);  // diagonal to (5,5)
  EXPECT_FALSE(inflated.traversable(Cell{4, 5}));
  EXPECT_TRUE(inflated.traversable(Cell{4, 4}));
  EXPECT_TRUE(map.traversable(Cell{4, 5}));
}

TEST(GridAStar, NoPathWhenTheGoalIsWalledOff) {
  // 10x10, a ring of blocked cells around the goal cell (5,5): the 91 other free cells are all
  // expanded before the search gives up.
  OccupancyGrid g(10, 10, 0.2);
  for (int r = 4; r <= 6; ++r)
    for (int c = 4; c <= 6; ++c)
      if (!(r == 5 && c == 5)) g.set({c, r}, CellState::Occupied);
  const PlanningMap map(g);
  for (Connectivity conn : {Connectivity::Eight, Connectivity::Four}) {
    GridAStar astar(map, astarOptions(conn));
    const PlanResult res = astar.plan(request(g, {0, 0}, {5, 5}));
    EXPECT_EQ(res.status, PlanStatus::NoPath);
    EXPECT_EQ(res.stats.expansions, 91u);  // 100 - 8 wall cells - the goal
    EXPECT_TRUE(res.path.cells.empty());
  }
}

TEST(GridAStar, DiagonalGapIsNotPassable) {
  // Two blocked cells touching at a corner, (2,0) and (1,1), separate (0,0)..(1,0) from
  // (2,1): a 3x2 map where the only connection would cut that corner.
  //   row 1:  .  #  .
  //   row 0:  .  .  #
  OccupancyGrid g(3, 2, 1.0);
  g.set({2, 0}, CellState::Occupied);
  g.set({1, 1}, CellState::Occupied);
  const PlanningMap map(g, noBorder());
  GridAStar astar(map, astarOptions());
  EXPECT_EQ(astar.plan(request(g, {1, 0}, {2, 1})).status, PlanStatus::NoPath);
}

TEST(GridAStar, IterationLimit) {
  const OccupancyGrid g(100, 100, 0.2);
  const PlanningMap map(g);
  GridAStar astar(map, astarOptions());
  PlanRequest r = request(g, {0, 0}, {99, 99});
  r.limits.max_expansions = 10;
  const PlanResult res = astar.plan(r);
  EXPECT_EQ(res.status, PlanStatus::IterationLimit);
  EXPECT_EQ(res.stats.expansions, 10u);
}

TEST(GridAStar, IterationLimitBoundaryIsExact) {
  // A 10x1 corridor: from cell 0 to cell 9 the search expands cells 0..8 (9 expansions) and
  // then pops the goal. 9 allowed expansions succeed, 8 do not.
  const OccupancyGrid g(10, 1, 0.2);
  const PlanningMap map(g);
  GridAStar astar(map, astarOptions());
  PlanRequest r = request(g, {0, 0}, {9, 0});
  const PlanResult free_run = astar.plan(r);
  ASSERT_TRUE(free_run.ok());
  EXPECT_EQ(free_run.stats.expansions, 9u);
  r.limits.max_expansions = 9;
  EXPECT_EQ(astar.plan(r).status, PlanStatus::Success);
  r.limits.max_expansions = 8;
  EXPECT_EQ(astar.plan(r).status, PlanStatus::IterationLimit);
  // Start == goal needs no expansion at all, so even a zero budget succeeds.
  r = request(g, {3, 0}, {3, 0});
  r.limits.max_expansions = 0;
  EXPECT_EQ(astar.plan(r).status, PlanStatus::Success);
}

TEST(GridAStar, TimeLimitIsCheckedEvery1024Expansions) {
  // The clock is read after every 1024th expansion. A 200x200 map whose goal is walled off
  // needs ~40000 expansions to prove NoPath, so with a 1 ns budget the first check (after
  // exactly 1024 expansions, which take far longer than 1 ns) must fire: deterministic.
  OccupancyGrid g(200, 200, 0.2);
  for (int r = 98; r <= 102; ++r)
    for (int c = 98; c <= 102; ++c)
      if (r == 98 || r == 102 || c == 98 || c == 102) g.set({c, r}, CellState::Occupied);
  const PlanningMap map(g);
  GridAStar astar(map, astarOptions());
  PlanRequest r = request(g, {0, 0}, {100, 100});
  r.limits.max_time_s = 1e-9;
  const PlanResult res = astar.plan(r);
  EXPECT_EQ(res.status, PlanStatus::TimeLimit);
  EXPECT_EQ(res.stats.expansions, 1024u);
  EXPECT_GT(res.stats.time_s, 0.0);
  // No time limit (inf) runs to completion.
  r.limits.max_time_s = kInf;
  const PlanResult full = astar.plan(r);
  EXPECT_EQ(full.status, PlanStatus::NoPath);
  EXPECT_EQ(full.stats.expansions, 200u * 200u - 16u - 9u);  // all but the ring and its inside
}

TEST(GridAStar, InvalidRequest) {
  const OccupancyGrid g(10, 10, 0.2);
  const PlanningMap map(g);
  GridAStar astar(map, astarOptions());
  PlanRequest r = request(g, {1, 1}, {8, 8});
  r.start = {std::nan(""), 0.5};
  EXPECT_EQ(astar.plan(r).status, PlanStatus::InvalidRequest);
  r = request(g, {1, 1}, {8, 8});
  r.goal = {0.5, kInf};
  EXPECT_EQ(astar.plan(r).status, PlanStatus::InvalidRequest);
  r = request(g, {1, 1}, {8, 8});
  r.limits.max_time_s = std::nan("");
  EXPECT_EQ(astar.plan(r).status, PlanStatus::InvalidRequest);
  // NaN is checked before bounds: a NaN start is not "out of bounds".
  r = request(g, {1, 1}, {8, 8});
  r.start = {std::nan(""), std::nan("")};
  r.goal = {-5.0, -5.0};
  EXPECT_EQ(astar.plan(r).status, PlanStatus::InvalidRequest);
}

TEST(GridAStar, InvalidOptionsThrow) {
  const PlanningMap map(OccupancyGrid(4, 4, 0.2));
  EXPECT_THROW(GridAStar(map, sdmOptions(SdmMode::Accumulated, -0.1, 1.0)), std::invalid_argument);
  EXPECT_THROW(GridAStar(map, sdmOptions(SdmMode::Accumulated, 0.4, -1.0)), std::invalid_argument);
  EXPECT_THROW(GridAStar(map, sdmOptions(SdmMode::Priority, 0.4, std::nan(""))),
               std::invalid_argument);
  GridAStarOptions o;
  o.dense_spacing_m = 0.0;
  EXPECT_THROW(GridAStar(map, o), std::invalid_argument);
  EXPECT_THROW(ofnav::makePlanner("dijkstra", map), std::invalid_argument);
}

TEST(GridAStar, PlannerNames) {
  const PlanningMap map(OccupancyGrid(4, 4, 0.2));
  EXPECT_EQ(GridAStar(map, astarOptions()).name(), "astar");
  EXPECT_EQ(GridAStar(map, sdmOptions(SdmMode::Accumulated, 0.4, 1.0)).name(), "sdm-astar");
  for (const std::string& name : ofnav::plannerNames()) {
    EXPECT_EQ(ofnav::makePlanner(name, map)->name(), name);
  }
}

// --- Hand-worked results ------------------------------------------------------------------

TEST(GridAStar, OpenMapHandWorkedCost) {
  // Open 10x10 at 0.2: (0,0) -> (9,3) is 3 diagonal + 6 straight steps (octile distance):
  // 0.2*(6 + 3*sqrt(2)) = 2.0485.
  const OccupancyGrid g(10, 10, 0.2);
  const PlanningMap map(g);
  GridAStar astar(map, astarOptions());
  const PlanRequest r = request(g, {0, 0}, {9, 3});
  const PlanResult res = astar.plan(r);
  expectValidPath(map, r, res, Connectivity::Eight);
  EXPECT_NEAR(res.stats.search_cost, 2.0485, 1e-4);  // 0.2*(6 + 3*sqrt(2))
  EXPECT_NEAR(res.stats.search_cost, 0.2 * (6 + 3 * kSqrt2), 1e-12);
  EXPECT_NEAR(cellPathLength(g, res.path.cells), 0.2 * (6 + 3 * kSqrt2), 1e-12);
  EXPECT_EQ(res.path.cells.size(), 10u);  // 9 steps
  EXPECT_EQ(res.path.waypoints.size(), 10u);
  EXPECT_NEAR(ofnav::polylineLength(res.path.waypoints), 0.2 * (6 + 3 * kSqrt2), 1e-12);
  // 4-connected: Manhattan, 0.2*(9 + 3) = 2.4.
  GridAStar four(map, astarOptions(Connectivity::Four));
  const PlanResult r4 = four.plan(r);
  expectValidPath(map, r, r4, Connectivity::Four);
  EXPECT_NEAR(r4.stats.search_cost, 2.4, 1e-12);  // 0.2*(9+3)
  EXPECT_EQ(r4.path.cells.size(), 13u);
}

TEST(GridAStar, StartEqualsGoalCell) {
  // Start and goal in the same cell: the start is popped as the goal at once, so there are
  // 0 expansions; the path is that one cell, and the waypoints are the exact request points.
  const OccupancyGrid g(10, 10, 0.2);
  const PlanningMap map(g);
  for (const auto& name : ofnav::plannerNames()) {
    auto planner = ofnav::makePlanner(name, map);
    PlanRequest r;
    r.start = {0.91, 0.95};
    r.goal = {0.85, 0.81};  // both in cell (4, 4)
    const PlanResult res = planner->plan(r);
    ASSERT_TRUE(res.ok()) << name;
    EXPECT_EQ(res.stats.expansions, 0u) << name;
    EXPECT_EQ(res.stats.search_cost, 0.0) << name;
    if (name == "theta-star") {
      EXPECT_TRUE(res.path.cells.empty());  // any-angle: no cell path (planner.hpp)
    } else {
      ASSERT_EQ(res.path.cells.size(), 1u) << name;
      EXPECT_EQ(res.path.cells[0], Cell({4, 4}));
    }
    ASSERT_EQ(res.path.waypoints.size(), 2u) << name;
    EXPECT_EQ(res.path.waypoints.front(), r.start);
    EXPECT_EQ(res.path.waypoints.back(), r.goal);
  }
}

TEST(GridAStar, WaypointsUseTheExactRequestPoints) {
  const OccupancyGrid g(20, 20, 0.2);
  const PlanningMap map(g);
  GridAStar astar(map, astarOptions());
  PlanRequest r;
  r.start = {0.213, 0.377};  // cell (1, 1), off-centre
  r.goal = {3.051, 2.999};   // cell (15, 14)
  const PlanResult res = astar.plan(r);
  expectValidPath(map, r, res, Connectivity::Eight);
  // Interior waypoints are the cell centres.
  for (std::size_t i = 1; i + 1 < res.path.cells.size(); ++i)
    EXPECT_EQ(res.path.waypoints[i], g.cellCenter(res.path.cells[i]));
  // Dense points are at most dense_spacing_m = 0.1 apart.
  for (std::size_t i = 1; i < res.path.dense.size(); ++i)
    EXPECT_LE((res.path.dense[i] - res.path.dense[i - 1]).norm(), 0.1 + 1e-12);
}

// --- Optimality against Dijkstra ----------------------------------------------------------

TEST(GridAStar, OptimalAgainstDijkstraOnRandomMaps) {
  int successes = 0, nopaths = 0;
  for (std::uint64_t seed = 1; seed <= 120; ++seed) {
    Rng r(seed * 7919);
    const int w = static_cast<int>(r.uniformInt(2, 30));
    const int h = static_cast<int>(r.uniformInt(2, 30));
    const double res = seed % 3 == 0 ? 0.05 : 0.2;
    const OccupancyGrid g = randomGrid(r, w, h, res, r.uniform(0.0, 0.4));
    // A third of the maps plan for an inflated robot (traversability is then clearance-based).
    const double inflation = seed % 3 == 1 ? 0.12 : 0.0;
    const PlanningMap map(g, seed % 2 ? PlanningMapOptions{} : noBorder(inflation));
    const auto s = randomTraversable(r, map);
    const auto t = randomTraversable(r, map);
    if (!s || !t) continue;
    for (Connectivity conn : {Connectivity::Eight, Connectivity::Four}) {
      GridAStar astar(map, astarOptions(conn));
      const PlanRequest req = request(g, *s, *t);
      const PlanResult res = astar.plan(req);
      const double expected = dijkstra(map, *s, conn)[g.index(*t)];
      if (expected == kInf) {
        EXPECT_EQ(res.status, PlanStatus::NoPath) << "seed " << seed;
        ++nopaths;
        continue;
      }
      ASSERT_EQ(res.status, PlanStatus::Success) << "seed " << seed;
      expectValidPath(map, req, res, conn);
      EXPECT_NEAR(res.stats.search_cost, expected, 1e-9) << "seed " << seed;
      EXPECT_NEAR(cellPathLength(g, res.path.cells), expected, 1e-9) << "seed " << seed;
      // One waypoint per cell (start == goal cell gives the two request points).
      EXPECT_EQ(res.path.waypoints.size(), std::max<std::size_t>(2, res.path.cells.size()));
      EXPECT_LE(res.stats.expansions, map.grid().cellCount());
      ++successes;
    }
  }
  EXPECT_GE(successes, 100);
  EXPECT_GE(nopaths, 5);  // the NoPath agreement is exercised too
}

TEST(GridAStar, SdmAccumulatedIsOptimalForItsPenalisedCost) {
  // Accumulated mode is A* on step cost + a*S(entered cell), with an admissible heuristic, so
  // with w = 1 its search_cost equals Dijkstra's on that cost; with the default w = 1.5 it is
  // weighted A*, whose cost is within a factor w of that optimum.
  int checked = 0;
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    Rng r(seed * 104729);
    const OccupancyGrid g =
        randomGrid(r, static_cast<int>(r.uniformInt(3, 30)), static_cast<int>(r.uniformInt(3, 30)),
                   0.2, r.uniform(0.0, 0.3));
    const PlanningMap map(g, seed % 2 ? PlanningMapOptions{} : noBorder());
    const double weight = r.uniform(0.0, 2.0);
    const double L = seed % 3 == 0 ? 0.2 : 0.4;
    GridAStar sdm(map, sdmOptions(SdmMode::Accumulated, L, weight));
    GridAStar weighted(map, sdmOptions(SdmMode::Accumulated, L, weight, Connectivity::Eight,
                                       SdmOptions{}.heuristic_weight));
    std::vector<double> penalty(g.cellCount());
    for (std::size_t i = 0; i < penalty.size(); ++i)
      penalty[i] = weight * sdm.safetyDistanceMatrix().at(i);
    const auto s = randomTraversable(r, map);
    const auto t = randomTraversable(r, map);
    if (!s || !t) continue;
    const PlanRequest req = request(g, *s, *t);
    const PlanResult res = sdm.plan(req);
    const double expected = dijkstra(map, *s, Connectivity::Eight, penalty)[g.index(*t)];
    if (expected == kInf) {
      EXPECT_EQ(res.status, PlanStatus::NoPath);
      continue;
    }
    ASSERT_TRUE(res.ok()) << "seed " << seed;
    expectValidPath(map, req, res, Connectivity::Eight);
    EXPECT_NEAR(res.stats.search_cost, expected, 1e-9) << "seed " << seed;
    const PlanResult wres = weighted.plan(req);
    ASSERT_TRUE(wres.ok());
    EXPECT_GE(wres.stats.search_cost, expected - 1e-9) << "seed " << seed;
    EXPECT_LE(wres.stats.search_cost, 1.5 * expected + 1e-9) << "seed " << seed;
    // search_cost = geometric length + a * (number of path cells after the start with S = 1).
    int flagged = 0;
    for (std::size_t i = 1; i < res.path.cells.size(); ++i)
      flagged += sdm.safetyDistanceMatrix().at(g.index(res.path.cells[i]));
    EXPECT_NEAR(res.stats.search_cost, cellPathLength(g, res.path.cells) + weight * flagged, 1e-9);
    ++checked;
  }
  EXPECT_GE(checked, 40);
}

TEST(GridAStar, SdmPriorityKeepsGeometricCost) {
  // Priority mode (literal eq. 1) only reorders the open list: G, hence search_cost, stays the
  // geometric length of the returned cell path, which can be no shorter than the optimum.
  int checked = 0;
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    Rng r(seed * 15485863);
    const OccupancyGrid g =
        randomGrid(r, static_cast<int>(r.uniformInt(3, 30)), static_cast<int>(r.uniformInt(3, 30)),
                   0.2, r.uniform(0.0, 0.3));
    const PlanningMap map(g);
    GridAStar sdm(map, sdmOptions(SdmMode::Priority, 0.4, r.uniform(0.0, 3.0)));
    const auto s = randomTraversable(r, map);
    const auto t = randomTraversable(r, map);
    if (!s || !t) continue;
    const PlanRequest req = request(g, *s, *t);
    const PlanResult res = sdm.plan(req);
    const double optimum = dijkstra(map, *s, Connectivity::Eight)[g.index(*t)];
    if (optimum == kInf) {
      EXPECT_EQ(res.status, PlanStatus::NoPath);
      continue;
    }
    ASSERT_TRUE(res.ok()) << "seed " << seed;
    expectValidPath(map, req, res, Connectivity::Eight);
    EXPECT_NEAR(res.stats.search_cost, cellPathLength(g, res.path.cells), 1e-9) << "seed " << seed;
    EXPECT_GE(res.stats.search_cost, optimum - 1e-9) << "seed " << seed;
    ++checked;
  }
  EXPECT_GE(checked, 40);
}

TEST(GridAStar, SdmAccumulatedHandWorkedCost) {
  // 7x2 at 0.5 m/cell, no border, blocked (3,0); L = 0.5 -> half-width 1 (3x3 window), so
  // S = 1 on cols 2..4 of both rows. Every route from col 0 to col 6 has >= 6 steps and
  // enters >= one cell in each of cols 2, 3, 4, which the straight row-1 route achieves:
  //   row 1:  .  .  S  S  S  .  .
  //   row 0:  .  .  S  #  S  .  .
  // cost = 6*0.5 + 0.7*3 = 5.1.
  OccupancyGrid g(7, 2, 0.5);
  g.set({3, 0}, CellState::Occupied);
  const PlanningMap map(g, noBorder());
  GridAStar acc(map, sdmOptions(SdmMode::Accumulated, 0.5, 0.7));
  ASSERT_EQ(acc.safetyDistanceMatrix().windowSize(), 3);
  const PlanResult res = acc.plan(request(g, {0, 1}, {6, 1}));
  ASSERT_TRUE(res.ok());
  EXPECT_NEAR(res.stats.search_cost, 5.1, 1e-12);  // 6*0.5 + 0.7*3
  EXPECT_EQ(res.path.cells.size(), 7u);
  // Starting on a flagged cell: the start's own S is not paid. (2,1) -> (6,1):
  // 4*0.5 + 0.7*2 (cells (3,1), (4,1)) = 3.4.
  const PlanResult from_flagged = acc.plan(request(g, {2, 1}, {6, 1}));
  ASSERT_TRUE(from_flagged.ok());
  EXPECT_NEAR(from_flagged.stats.search_cost, 3.4, 1e-12);  // 4*0.5 + 0.7*2
  // Priority mode: the same route, but G is the geometric length 6*0.5 = 3.0.
  GridAStar pri(map, sdmOptions(SdmMode::Priority, 0.5, 0.7));
  const PlanResult rp = pri.plan(request(g, {0, 1}, {6, 1}));
  ASSERT_TRUE(rp.ok());
  EXPECT_NEAR(rp.stats.search_cost, 3.0, 1e-12);  // 6*0.5
}

TEST(GridAStar, SdmAccumulatedKeepsTheRouteOffAnObstacle) {
  // A 40x15 corridor at 0.2 m/cell with a blocked border and a bump rising from the bottom
  // wall (cols 18..21, rows 0..5). Start (3,7) and goal (36,7) are on row 7, 8 cells from both
  // walls. Robot inflation 0.12 m.
  //  - astar: the unique shortest route is the straight row 7, which passes 2 cells above the
  //    bump: clearance 2*0.2 - 0.1 = 0.3 m.
  //  - sdm-astar (Accumulated, L = 0.4 -> 5x5 window, a = 1): the row-7 cells of cols 16..23
  //    see the bump (S = 1, 8 m of penalty), while row 8 (window rows 6..10) does not, so the
  //    route steps up one row for 2*(sqrt(2)-1)*0.2 = 0.166 m extra and passes 3 cells above
  //    the bump: clearance 3*0.2 - 0.1 = 0.5 m.
  OccupancyGrid g(40, 15, 0.2);
  for (int r = 0; r <= 5; ++r)
    for (int c = 18; c <= 21; ++c) g.set({c, r}, CellState::Occupied);
  PlanningMapOptions o;
  o.inflation_radius_m = 0.12;
  const PlanningMap map(g, o);
  GridAStar astar(map, astarOptions());
  GridAStar sdm(map, sdmOptions(SdmMode::Accumulated, 0.4, 1.0));
  const PlanRequest req = request(g, {3, 7}, {36, 7});
  const PlanResult ra = astar.plan(req);
  const PlanResult rs = sdm.plan(req);
  ASSERT_TRUE(ra.ok());
  ASSERT_TRUE(rs.ok());
  const auto ma = ofnav::computePathMetrics(ra, map.distanceField());
  const auto ms = ofnav::computePathMetrics(rs, map.distanceField());
  EXPECT_NEAR(ma.length_m, 33 * 0.2, 1e-9);    // straight, 33 cells
  EXPECT_NEAR(ma.min_clearance_m, 0.3, 1e-9);  // 2*0.2 - 0.1
  EXPECT_NEAR(ms.min_clearance_m, 0.5, 1e-9);  // 3*0.2 - 0.1
  EXPECT_GT(ms.min_clearance_m, ma.min_clearance_m + 0.15);
  EXPECT_NEAR(ms.length_m, 33 * 0.2 + 2 * (kSqrt2 - 1) * 0.2, 1e-9);  // one row up and down
  // Its search cost has no penalty at all: S = 0 along the whole route.
  EXPECT_NEAR(rs.stats.search_cost, ms.length_m, 1e-9);
  // The shipped defaults (heuristic weight 1.5) keep the route off the bump as well.
  const PlanResult rd = ofnav::makePlanner("sdm-astar", map)->plan(req);
  ASSERT_TRUE(rd.ok());
  EXPECT_GE(ofnav::computePathMetrics(rd, map.distanceField()).min_clearance_m, 0.5 - 1e-9);
}

// --- Reuse of the search buffers ----------------------------------------------------------

TEST(GridAStar, ReusedPlannerGivesIdenticalResults) {
  Rng r(4242);
  const OccupancyGrid g = randomGrid(r, 40, 30, 0.2, 0.2);
  const PlanningMap map(g);
  for (const auto& name : ofnav::plannerNames()) {
    auto reused = ofnav::makePlanner(name, map);
    for (int q = 0; q < 30; ++q) {
      const auto s = randomTraversable(r, map);
      const auto t = randomTraversable(r, map);
      ASSERT_TRUE(s && t);
      const PlanRequest req = request(g, *s, *t);
      auto fresh = ofnav::makePlanner(name, map);
      const PlanResult a = reused->plan(req);
      const PlanResult b = fresh->plan(req);
      const PlanResult c = reused->plan(req);  // the same query twice in a row
      for (const PlanResult* x : {&a, &c}) {
        ASSERT_EQ(x->status, b.status) << name << " query " << q;
        EXPECT_EQ(x->path.cells, b.path.cells) << name << " query " << q;
        EXPECT_EQ(x->path.waypoints, b.path.waypoints) << name << " query " << q;
        EXPECT_EQ(x->stats.expansions, b.stats.expansions) << name << " query " << q;
        EXPECT_EQ(x->stats.generated, b.stats.generated) << name << " query " << q;
        EXPECT_EQ(x->stats.search_cost, b.stats.search_cost) << name << " query " << q;
      }
    }
  }
}

TEST(GridAStarLimits, NonPositiveTimeBudgetIsAnInvalidRequest) {
  ofnav::PlanningMap map(ofnav::OccupancyGrid(10, 10, 0.2));
  auto planner = ofnav::makePlanner("astar", map);
  ofnav::PlanRequest r{map.grid().cellCenter({1, 1}), map.grid().cellCenter({8, 8}), {}};
  for (double budget : {0.0, -1.0}) {
    r.limits.max_time_s = budget;
    EXPECT_EQ(planner->plan(r).status, ofnav::PlanStatus::InvalidRequest) << budget;
  }
}

TEST(GridAStar, OptimalAgainstDijkstraOnLargeMapsWithLongPaths) {
  // Long paths are where the single-key tie-break (grid_astar.cpp, kTieBreak) would show if it
  // ever preferred a slightly longer path: 300 x 300 maps of every generator kind, one Dijkstra
  // per start and several far goals each.
  int checked = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    ofnav::MapGeneratorOptions o;
    o.kind = static_cast<ofnav::MapKind>(seed % 4);
    o.width_m = o.height_m = 60.0;  // 300 x 300 cells at 0.2 m/cell
    o.density = 0.25;
    o.seed = seed;
    const PlanningMap map(ofnav::generateMap(o), noBorder(seed % 2 ? 0.12 : 0.0));
    Rng r(seed * 104729);
    const auto s = randomTraversable(r, map);
    ASSERT_TRUE(s);
    const std::vector<double> dist = dijkstra(map, *s, Connectivity::Eight);
    GridAStar astar(map, astarOptions(Connectivity::Eight));
    for (int q = 0; q < 6; ++q) {
      const auto t = randomTraversable(r, map);
      ASSERT_TRUE(t);
      const double expected = dist[map.grid().index(*t)];
      const PlanResult res = astar.plan(request(map.grid(), *s, *t));
      if (expected == kInf) {
        EXPECT_EQ(res.status, PlanStatus::NoPath);
        continue;
      }
      ASSERT_TRUE(res.ok()) << "seed " << seed << " query " << q;
      EXPECT_NEAR(res.stats.search_cost, expected, 1e-9) << "seed " << seed << " query " << q;
      ++checked;
    }
  }
  EXPECT_GE(checked, 30);
}

TEST(GridAStarLimits, HugeTimeBudgetMeansNoBudget) {
  // 1e10 s does not fit in steady_clock ticks (about 9.2e9 s); it must not turn into an
  // already-expired deadline. The goal of the 200 x 200 map is walled in, so the search
  // exhausts the other 39,991 cells: NoPath, not TimeLimit after the first 1024 expansions.
  ofnav::OccupancyGrid g(200, 200, 0.2);
  for (int dc = -1; dc <= 1; ++dc)
    for (int dr = -1; dr <= 1; ++dr)
      if (dc != 0 || dr != 0) g.set({150 + dc, 150 + dr}, ofnav::CellState::Occupied);
  ofnav::PlanningMap map(g, noBorder());
  auto planner = ofnav::makePlanner("astar", map);
  ofnav::PlanRequest r{g.cellCenter({1, 1}), g.cellCenter({150, 150}), {}};
  for (double budget : {1e10, 1e300, std::numeric_limits<double>::infinity()}) {
    r.limits.max_time_s = budget;
    const auto res = planner->plan(r);
    EXPECT_EQ(res.status, ofnav::PlanStatus::NoPath) << budget;
    EXPECT_EQ(res.stats.expansions, 200u * 200u - 9u) << budget;
  }
}

// --- Jump point search (jps) ----------------------------------------------------------------

namespace {

GridAStarOptions jpsOptions() {
  GridAStarOptions o;
  o.jump_points = true;
  return o;
}

}  // namespace

TEST(JumpPointSearch, HandWorkedOnAnEmptyMap) {
  // 10 x 6 cells at 1 m, nothing blocked, (0,0) -> (7,3). From the start only the diagonal
  // north-east finds a jump point: at (3,3) its sub-jump east reaches the goal's row and the
  // goal (every other ray runs into the map's edge). Expanding (3,3) jumps east 4 cells to the
  // goal. So 2 expansions (the start, (3,3)), 2 nodes generated, cost 3*sqrt(2) + 4 = 8.2426 m,
  // and the cell path is the 3 diagonal then 4 straight steps, 8 cells.
  const OccupancyGrid g(10, 6, 1.0);
  const PlanningMap map(g, noBorder());
  GridAStar jps(map, jpsOptions());
  EXPECT_EQ(jps.name(), "jps");
  const PlanRequest req = request(g, {0, 0}, {7, 3});
  const PlanResult r = jps.plan(req);
  ASSERT_EQ(r.status, PlanStatus::Success);
  EXPECT_EQ(r.stats.expansions, 2u);
  EXPECT_EQ(r.stats.generated, 2u);
  EXPECT_DOUBLE_EQ(r.stats.search_cost, 3 * kSqrt2 + 4);
  const std::vector<Cell> expected{{0, 0}, {1, 1}, {2, 2}, {3, 3}, {4, 3}, {5, 3}, {6, 3}, {7, 3}};
  EXPECT_EQ(r.path.cells, expected);
  expectValidPath(map, req, r, Connectivity::Eight);
  // Plain A* finds the same cost by expanding every cell it settles on the way.
  GridAStar astar(map, astarOptions());
  const PlanResult a = astar.plan(req);
  EXPECT_NEAR(a.stats.search_cost, r.stats.search_cost, 1e-12);
  EXPECT_GT(a.stats.expansions, r.stats.expansions);
}

TEST(JumpPointSearch, OptimalAgainstDijkstraAndAStarOnRandomMaps) {
  int successes = 0, nopaths = 0;
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    Rng r(seed * 104723);
    const int w = static_cast<int>(r.uniformInt(1, 60));
    const int h = static_cast<int>(r.uniformInt(1, 60));
    const OccupancyGrid g = randomGrid(r, w, h, seed % 2 ? 0.2 : 0.05, r.uniform(0.0, 0.45));
    const double inflation = seed % 4 == 1 ? 0.12 : 0.0;
    const PlanningMap map(g, seed % 3 ? PlanningMapOptions{} : noBorder(inflation));
    GridAStar jps(map, jpsOptions());  // one planner for every query: reuse is exercised too
    GridAStar astar(map, astarOptions());
    for (int q = 0; q < 4; ++q) {
      const auto s = randomTraversable(r, map);
      const auto t = randomTraversable(r, map);
      if (!s || !t) continue;
      const PlanRequest req = request(g, *s, *t);
      const PlanResult j = jps.plan(req);
      const double expected = dijkstra(map, *s, Connectivity::Eight)[g.index(*t)];
      if (expected == kInf) {
        EXPECT_EQ(j.status, PlanStatus::NoPath) << "seed " << seed;
        ++nopaths;
        continue;
      }
      ASSERT_EQ(j.status, PlanStatus::Success) << "seed " << seed;
      expectValidPath(map, req, j, Connectivity::Eight);
      EXPECT_NEAR(j.stats.search_cost, expected, 1e-9 * (1 + expected)) << "seed " << seed;
      EXPECT_NEAR(cellPathLength(g, j.path.cells), expected, 1e-9 * (1 + expected));
      EXPECT_NEAR(j.stats.search_cost, astar.plan(req).stats.search_cost, 1e-9 * (1 + expected));
      ++successes;
    }
  }
  EXPECT_GE(successes, 600);
  EXPECT_GE(nopaths, 30);
}

TEST(JumpPointSearch, WideSparseMapsWhereScansRunManyWordsAgreeWithAStar) {
  // Lines of up to 400 cells: a straight scan crosses several 64-cell words and starts at
  // every offset within one (GridAStar::scan), in both directions and both axes.
  int planned = 0;
  for (std::uint64_t seed = 1; seed <= 24; ++seed) {
    Rng r(seed * 15485863);
    const int w = static_cast<int>(r.uniformInt(64, 400));
    const int h = static_cast<int>(r.uniformInt(64, 400));
    const OccupancyGrid g = randomGrid(r, w, h, 0.05, r.uniform(0.0, 0.12));
    const PlanningMap map(g, seed % 2 ? PlanningMapOptions{} : noBorder());
    GridAStar jps(map, jpsOptions());
    GridAStar astar(map, astarOptions());
    for (int q = 0; q < 6; ++q) {
      const auto s = randomTraversable(r, map);
      const auto t = randomTraversable(r, map);
      if (!s || !t) continue;
      const PlanRequest req = request(g, *s, *t);
      const PlanResult j = jps.plan(req), a = astar.plan(req);
      ASSERT_EQ(j.status, a.status) << "seed " << seed;
      if (!a.ok()) continue;
      expectValidPath(map, req, j, Connectivity::Eight);
      EXPECT_NEAR(j.stats.search_cost, a.stats.search_cost, 1e-9 * a.stats.search_cost)
          << "seed " << seed;
      ++planned;
    }
  }
  EXPECT_GE(planned, 120);
}

TEST(JumpPointSearch, ExpandsFarFewerNodesThanAStarOnRoomMaps) {
  // Rooms and doors at 0.05 m: long straight runs, where pruning leaves few jump points.
  // Deterministic counts (a fixed map and fixed queries), not timings.
  ofnav::MapGeneratorOptions o;
  o.kind = ofnav::MapKind::Rooms;
  o.width_m = 20;
  o.height_m = 20;
  o.resolution = 0.05;
  o.seed = 4;
  const PlanningMap map(ofnav::generateMap(o));
  GridAStar jps(map, jpsOptions());
  GridAStar astar(map, astarOptions());
  Rng r(11);
  std::size_t jps_expanded = 0, astar_expanded = 0;
  int planned = 0;
  for (int q = 0; q < 40; ++q) {
    const auto s = randomTraversable(r, map);
    const auto t = randomTraversable(r, map);
    if (!s || !t) continue;
    const PlanRequest req = request(map.grid(), *s, *t);
    const PlanResult j = jps.plan(req), a = astar.plan(req);
    ASSERT_EQ(j.status, a.status);
    if (!j.ok()) continue;
    EXPECT_NEAR(j.stats.search_cost, a.stats.search_cost, 1e-9 * a.stats.search_cost);
    jps_expanded += j.stats.expansions;
    astar_expanded += a.stats.expansions;
    ++planned;
  }
  ASSERT_GE(planned, 30);
  EXPECT_LT(10 * jps_expanded, astar_expanded)
      << "jps " << jps_expanded << " vs astar " << astar_expanded << " expansions";
}

TEST(JumpPointSearch, RefusesFourConnectivityAndNonUniformCosts) {
  const PlanningMap map(OccupancyGrid(5, 5, 0.2));
  GridAStarOptions four = jpsOptions();
  four.connectivity = Connectivity::Four;
  EXPECT_THROW(GridAStar(map, four), std::invalid_argument);
  GridAStarOptions sdm = jpsOptions();
  sdm.sdm = SdmOptions{};
  EXPECT_THROW(GridAStar(map, sdm), std::invalid_argument);
  ofnav::PlannerSettings settings;
  settings.connectivity = Connectivity::Four;
  try {
    ofnav::makePlanner("jps", map, settings);
    FAIL() << "jps took 4-connectivity";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("connectivity: jps"), std::string::npos) << e.what();
  }
}

// --- ALT landmarks (SdmOptions::landmarks) --------------------------------------------------

using ofnav::LandmarkTable;

TEST(Landmarks, HandWorkedOnACorridor) {
  // A 6 x 1 corridor at 0.2 m, no border. Its first cell is (0, 0); the cell farthest from it,
  // (5, 0) at 1.0 m, is the first landmark; the farthest from that, (0, 0), the second; the third
  // is the cell farthest from both: min(d((5,0), .), d((0,0), .)) = 0.2 * (0, 1, 2, 2, 1, 0)
  // peaks at (2, 0) and (3, 0), and the tie goes to the smaller index, (2, 0).
  const PlanningMap map(OccupancyGrid(6, 1, 0.2), noBorder());
  const LandmarkTable t(map, 3);
  EXPECT_EQ(t.landmarks(), (std::vector<Cell>{{5, 0}, {0, 0}, {2, 0}}));
  EXPECT_EQ(t.stride(), 4u);  // 3 rounded up to a lane of 4
  // Cell (1, 0) is 0.8, 0.2 and 0.2 m from them, rounded down to float; the padding lane is 0.
  const float* d1 = t.distances(1);
  EXPECT_NEAR(d1[0], 0.8, 1e-6);
  EXPECT_LE(static_cast<double>(d1[0]), 0.2 + 0.2 + 0.2 + 0.2);
  EXPECT_NEAR(d1[1], 0.2, 1e-7);
  EXPECT_NEAR(d1[2], 0.2, 1e-7);
  EXPECT_EQ(d1[3], 0.0f);
  // (1, 0) to (4, 0): |0.8 - 0.2| = |0.2 - 0.8| = 0.6 m, the true distance, and |0.2 - 0.4|
  // = 0.2 for the third; the bound is the largest, 0.6.
  EXPECT_NEAR(t.lowerBound(t.distances(1), t.distances(4)), 0.6, 1e-6);
}

TEST(Landmarks, TheBoundNeverExceedsTheDistanceAndIsExactFromALandmark) {
  // Random maps with walls, several components and 1-5 landmarks each: for every cell t that a
  // Dijkstra from s reaches, the bound is at most d(s, t) (up to float rounding), and it is
  // d(s, t) itself when s is a landmark.
  int pairs = 0, exact = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    Rng r(seed * 7919);
    const OccupancyGrid g =
        randomGrid(r, static_cast<int>(r.uniformInt(2, 40)), static_cast<int>(r.uniformInt(2, 40)),
                   0.2, r.uniform(0.0, 0.45));
    const PlanningMap map(g, seed % 2 ? PlanningMapOptions{} : noBorder());
    const int count = static_cast<int>(r.uniformInt(1, 5));
    const LandmarkTable t(map, count);
    const auto components = ofnav::traversableComponents(map);
    const auto n_components =
        components.empty() ? 0 : *std::max_element(components.begin(), components.end()) + 1;
    ASSERT_EQ(t.landmarks().size(), static_cast<std::size_t>(count) * n_components);
    for (std::size_t k = 0; k < t.landmarks().size(); ++k) {
      // Each component's landmarks lie in it, in the order of the components' first cells.
      const auto label = components[g.index(t.landmarks()[k])];
      EXPECT_EQ(label, static_cast<std::int32_t>(k / count)) << "seed " << seed;
    }
    std::vector<Cell> sources;
    for (int q = 0; q < 3; ++q) {
      if (const auto s = randomTraversable(r, map)) sources.push_back(*s);
    }
    if (!t.landmarks().empty())
      sources.push_back(t.landmarks()[r.uniformInt(0, t.landmarks().size() - 1)]);
    for (const Cell& s : sources) {
      const bool from_landmark =
          std::find(t.landmarks().begin(), t.landmarks().end(), s) != t.landmarks().end();
      const auto dist = dijkstra(map, s, Connectivity::Eight);
      for (std::size_t i = 0; i < dist.size(); ++i) {
        if (dist[i] == kInf) continue;
        const double bound = t.lowerBound(t.distances(g.index(s)), t.distances(i));
        ASSERT_LE(bound, dist[i] * (1 + 1e-6) + 1e-6) << "seed " << seed;
        ASSERT_GE(bound, 0.0);
        if (from_landmark) {
          EXPECT_NEAR(bound, dist[i], 1e-6 * (1 + dist[i])) << "seed " << seed;
          ++exact;
        }
        ++pairs;
      }
    }
  }
  EXPECT_GT(pairs, 10000);
  EXPECT_GT(exact, 1000);
}

TEST(Landmarks, RefusesCountsOutsideOneToThirtyTwo) {
  const PlanningMap map(OccupancyGrid(4, 4, 0.2), noBorder());
  EXPECT_THROW(LandmarkTable(map, 0), std::invalid_argument);
  EXPECT_THROW(LandmarkTable(map, LandmarkTable::kMaxLandmarks + 1), std::invalid_argument);
  EXPECT_NO_THROW(LandmarkTable(map, LandmarkTable::kMaxLandmarks));
}

TEST(Landmarks, OneTablePerMapSharedByItsPlannersAndThreads) {
  const PlanningMap map(OccupancyGrid(30, 20, 0.2));
  std::shared_ptr<const LandmarkTable> a, b;
  std::thread other([&] { a = map.landmarks(4); });
  b = map.landmarks(4);
  other.join();
  EXPECT_EQ(a, b);
  EXPECT_EQ(a->count(), 4);
  EXPECT_NE(map.landmarks(2), a);  // another count, another table
}

TEST(Landmarks, WithAnUnweightedSearchTheCostIsStillOptimalAndFewerNodesAreExpanded) {
  // The bound is admissible for the SDM's penalised cost too (penalties only add to a path's
  // length), so with w = 1 accumulated-mode A* with landmarks finds Dijkstra's cost. On small
  // room maps it expands at least a quarter fewer nodes than with the octile distance alone
  // (0.58x here; deterministic counts).
  std::size_t with = 0, without = 0;
  int checked = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    ofnav::MapGeneratorOptions o;
    o.kind = ofnav::MapKind::Rooms;
    o.width_m = 12;
    o.height_m = 10;
    o.resolution = 0.1;
    o.seed = seed;
    const PlanningMap map(ofnav::generateMap(o), PlanningMapOptions{});
    GridAStarOptions plain = sdmOptions(SdmMode::Accumulated, 0.2, 0.5);
    GridAStarOptions alt = plain;
    alt.sdm->landmarks = 6;
    GridAStar a(map, plain), b(map, alt);
    std::vector<double> penalty(map.grid().cellCount());
    for (std::size_t i = 0; i < penalty.size(); ++i)
      penalty[i] = 0.5 * a.safetyDistanceMatrix().at(i);
    Rng r(seed);
    for (int q = 0; q < 6; ++q) {
      const auto s = randomTraversable(r, map);
      const auto t = randomTraversable(r, map);
      if (!s || !t) continue;
      const PlanRequest req = request(map.grid(), *s, *t);
      const PlanResult ra = a.plan(req), rb = b.plan(req);
      ASSERT_EQ(ra.status, rb.status) << "seed " << seed;
      if (!rb.ok()) continue;
      expectValidPath(map, req, rb, Connectivity::Eight);
      const double expected = dijkstra(map, *s, Connectivity::Eight, penalty)[map.grid().index(*t)];
      EXPECT_NEAR(rb.stats.search_cost, expected, 1e-6 * (1 + expected)) << "seed " << seed;
      with += rb.stats.expansions;
      without += ra.stats.expansions;
      ++checked;
    }
  }
  ASSERT_GE(checked, 50);
  EXPECT_LT(4 * with, 3 * without) << with << " vs " << without << " expansions";
}

TEST(Landmarks, TheWeightedSearchStaysWithinItsBound) {
  // improved-astar's default w = 1.5 with landmarks: a path within 1.5x the penalised optimum,
  // 4-connected too (the 8-connected distances bound 4-connected paths from below).
  int checked = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    Rng r(seed * 31337);
    const OccupancyGrid g =
        randomGrid(r, static_cast<int>(r.uniformInt(3, 30)), static_cast<int>(r.uniformInt(3, 30)),
                   0.2, r.uniform(0.0, 0.3));
    const PlanningMap map(g, PlanningMapOptions{});
    const Connectivity conn = seed % 2 ? Connectivity::Eight : Connectivity::Four;
    GridAStarOptions o = sdmOptions(SdmMode::Accumulated, 0.4, 1.0, conn, 1.5);
    o.sdm->landmarks = 3;
    GridAStar planner(map, o);
    std::vector<double> penalty(g.cellCount());
    for (std::size_t i = 0; i < penalty.size(); ++i)
      penalty[i] = planner.safetyDistanceMatrix().at(i);
    const auto s = randomTraversable(r, map);
    const auto t = randomTraversable(r, map);
    if (!s || !t) continue;
    const PlanRequest req = request(g, *s, *t);
    const PlanResult res = planner.plan(req);
    const double expected = dijkstra(map, *s, conn, penalty)[g.index(*t)];
    if (expected == kInf) {
      EXPECT_EQ(res.status, PlanStatus::NoPath);
      continue;
    }
    ASSERT_TRUE(res.ok()) << "seed " << seed;
    expectValidPath(map, req, res, conn);
    EXPECT_GE(res.stats.search_cost, expected - 1e-9);
    EXPECT_LE(res.stats.search_cost, 1.5 * expected + 1e-6) << "seed " << seed;
    ++checked;
  }
  EXPECT_GE(checked, 25);
}
