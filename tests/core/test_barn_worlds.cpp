// BARN-style worlds (map/map_generators.hpp, kind barn): the cellular automaton's rules worked by
// hand, the task's layout, determinism, and the guarantee that a path exists, checked by A*.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "ofnav/map/map_generators.hpp"
#include "ofnav/planning/planner_factory.hpp"
#include "ofnav/planning/planning_map.hpp"

namespace ofnav {
namespace {

/// A 5 x 5 field with both lateral edge columns (i = 0 and 4) filled and the given interior.
std::vector<std::uint8_t> field5(std::initializer_list<std::pair<int, int>> filled) {
  std::vector<std::uint8_t> f(25, 0);
  for (int j = 0; j < 5; ++j) f[j * 5 + 0] = f[j * 5 + 4] = 1;
  for (const auto& [i, j] : filled) f[j * 5 + i] = 1;
  return f;
}

TEST(BarnWorlds, ASmoothingPassEmptiesLoneCellsAndFillsCrowdedOnes) {
  // A lone cylinder at (2, 2): no filled neighbour (columns 1 and 3 are empty), < 2: emptied.
  // Cell (1, 2) next to the wall: (0, 1), (0, 2), (0, 3) and (2, 2) = 4 neighbours: unchanged.
  // Edge cell (0, 2): 3 beyond the lateral edge + (0, 1), (0, 3) = 5 > 4: stays a wall. Corner
  // (0, 0): 3 beyond the edge + (0, 1), nothing beyond the end: 4, unchanged (stays filled).
  std::vector<std::uint8_t> lone = field5({{2, 2}});
  smoothBarnField(lone, 5);
  EXPECT_EQ(lone, field5({}));
  // An open ring (1, 1), (2, 1), (3, 1), (1, 2), (3, 2) around (2, 2): 5 filled neighbours of
  // (2, 2), > 4: it fills. (2, 3) sees (1, 2), (3, 2) = 2 and keeps its state (empty).
  std::vector<std::uint8_t> ring = field5({{1, 1}, {2, 1}, {3, 1}, {1, 2}, {3, 2}});
  smoothBarnField(ring, 5);
  EXPECT_EQ(ring[2 * 5 + 2], 1);
  EXPECT_EQ(ring[3 * 5 + 2], 0);
  for (int j = 0; j < 5; ++j) EXPECT_EQ(ring[j * 5 + 0], 1) << j;  // the containment walls
}

MapGeneratorOptions barn(std::uint64_t seed, double fill, int smoothing = 3) {
  MapGeneratorOptions o;
  o.kind = MapKind::Barn;
  o.resolution = 0.05;
  o.seed = seed;
  o.fill_fraction = fill;
  o.smoothing_iterations = smoothing;
  return o;
}

TEST(BarnWorlds, TheTaskIsTenMetresUpTheMiddle) {
  // 30 cells of 0.15 m: 4.5 m wide; start (2.25, 1) facing +y, goal 10 m ahead; map 12 m long
  // (90 x 240 cells of 0.05 m).
  const MapGeneratorOptions o = barn(1, 0.2);
  const BarnTask t = barnTask(o);
  EXPECT_DOUBLE_EQ(t.width_m, 4.5);
  EXPECT_DOUBLE_EQ(t.start.x(), 2.25);
  EXPECT_DOUBLE_EQ(t.start.y(), 1.0);
  EXPECT_DOUBLE_EQ(t.start_yaw, M_PI / 2);
  EXPECT_DOUBLE_EQ((t.goal - t.start).norm(), 10.0);
  const OccupancyGrid g = generateMap(o);
  EXPECT_EQ(g.width(), 90);
  EXPECT_EQ(g.height(), 240);
  // Nothing but the border below the field, nothing but the side walls beyond it.
  for (int r = 1; r < 40; ++r) {
    for (int c = 1; c < 89; ++c) EXPECT_EQ(g.at({c, r}), CellState::Free) << c << " " << r;
  }
  for (int r = 131; r < 239; ++r) {
    for (int c = 1; c < 89; ++c) EXPECT_EQ(g.at({c, r}), CellState::Free) << c << " " << r;
  }
}

std::vector<CellState> cellsOf(const OccupancyGrid& g) {
  return {g.cells().begin(), g.cells().end()};
}

TEST(BarnWorlds, TheSameSeedGivesTheSameWorld) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const OccupancyGrid a = generateMap(barn(seed, 0.25));
    const OccupancyGrid b = generateMap(barn(seed, 0.25));
    const OccupancyGrid c = generateMap(barn(seed + 100, 0.25));
    EXPECT_EQ(cellsOf(a), cellsOf(b)) << seed;
    EXPECT_NE(cellsOf(a), cellsOf(c)) << seed;
  }
}

TEST(BarnWorlds, EveryWorldHasAPathForThePathRadius) {
  // 40 worlds across the shipped set's fill range; A* on the map inflated by path_radius_m
  // (another code path than the generator's flood fill) must find the start-goal path, and
  // the field must hold cylinders besides its walls.
  for (int k = 0; k < 40; ++k) {
    MapGeneratorOptions o = barn(1000 + k, 0.20 + 0.12 * k / 39.0, 2 + k % 3);
    const OccupancyGrid g = generateMap(o);
    const BarnTask t = barnTask(o);
    PlanningMapOptions pm;
    pm.inflation_radius_m = o.path_radius_m;
    const PlanningMap map(g, pm);
    const auto planner = makePlanner("astar", map);
    PlanRequest req;
    req.start = t.start;
    req.goal = t.goal;
    const PlanResult res = planner->plan(req);
    EXPECT_TRUE(res.ok()) << "world " << k << ": " << toString(res.status);
    EXPECT_GT(g.counts().occupied, 2u * 240u + 2u * 90u + 2u * 30u * 9u) << k;
  }
}

TEST(BarnWorlds, AFieldTooDenseForThePathIsAFailureNotALoop) {
  MapGeneratorOptions o = barn(1, 0.6);
  o.max_attempts = 20;
  EXPECT_THROW(generateMap(o), MapGenerationFailed);
}

TEST(BarnWorlds, CoarseCellsCannotResolveTheCylinders) {
  MapGeneratorOptions o = barn(1, 0.2);
  o.resolution = 0.1;  // above cell_m / 2 = 0.075
  try {
    generateMap(o);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("resolution"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ofnav
