// The one-off per-map work, timed at 128^2 ... 1024^2 cells to show it is O(cells)
// (docs/experiments/benchmarks.md). One iteration builds the object once; Complexity(oN)
// fits time = k * N with N = cells, and t/cell is the CPU time divided by the cell count.

#include <benchmark/benchmark.h>

#include <cstdint>
#include <map>
#include <memory>
#include <vector>

#include "ofnav/map/map_generators.hpp"
#include "ofnav/planning/planner_factory.hpp"
#include "ofnav/planning/planning_map.hpp"
#include "ofnav/planning/safety_distance_matrix.hpp"
#include "ofnav/sim/recovery.hpp"

namespace {

constexpr double kResolution = 0.2;      // [m/cell]
constexpr double kInflation = 0.12;      // the paper's robot radius [m]
constexpr double kSafetyDistance = 0.4;  // SdmOptions default L [m]

// Random clutter at 20 % density, seed 7, side x side cells (cached).
const ofnav::OccupancyGrid& gridOfSide(int side) {
  static std::map<int, ofnav::OccupancyGrid> cache;
  auto it = cache.find(side);
  if (it == cache.end()) {
    ofnav::MapGeneratorOptions o;
    o.kind = ofnav::MapKind::Random;
    o.width_m = side * kResolution;
    o.height_m = side * kResolution;
    o.resolution = kResolution;
    o.seed = 7;
    o.density = 0.2;
    it = cache.emplace(side, ofnav::generateMap(o)).first;
  }
  return it->second;
}

ofnav::PlanningMapOptions planningOptions() {
  ofnav::PlanningMapOptions o;
  o.inflation_radius_m = kInflation;
  return o;
}

const ofnav::PlanningMap& planningMapOfSide(int side) {
  static std::map<int, std::unique_ptr<ofnav::PlanningMap>> cache;
  auto& p = cache[side];
  if (!p) p = std::make_unique<ofnav::PlanningMap>(gridOfSide(side), planningOptions());
  return *p;
}

void finish(benchmark::State& state, int side) {
  const auto cells = static_cast<std::int64_t>(side) * side;
  state.SetComplexityN(cells);
  state.counters["cells"] = static_cast<double>(cells);
  state.counters["t/cell"] =
      benchmark::Counter(static_cast<double>(cells), benchmark::Counter::kIsIterationInvariantRate |
                                                         benchmark::Counter::kInvert);
}

// PlanningMap construction: exact Euclidean distance transform + traversability of the
// r = 0.12 m robot. The grid copy handed to the constructor is made with the timer paused.
void BM_PlanningMap(benchmark::State& state) {
  const int side = static_cast<int>(state.range(0));
  const auto& grid = gridOfSide(side);
  for (auto _ : state) {
    state.PauseTiming();
    ofnav::OccupancyGrid copy = grid;
    state.ResumeTiming();
    ofnav::PlanningMap map(std::move(copy), planningOptions());
    benchmark::DoNotOptimize(map.traversableMask().data());
    benchmark::ClobberMemory();
  }
  finish(state, side);
}

// The Safety Distance Matrix (summed-area table), L = 0.4 m: a 5 x 5 window at 0.2 m/cell.
void BM_SafetyDistanceMatrix(benchmark::State& state) {
  const int side = static_cast<int>(state.range(0));
  const auto& map = planningMapOfSide(side);
  for (auto _ : state) {
    ofnav::SafetyDistanceMatrix sdm(map.distanceField(), kSafetyDistance);
    benchmark::DoNotOptimize(sdm.values().data());
    benchmark::ClobberMemory();
  }
  finish(state, side);
}

// makePlanner("improved-astar"): the SDM table plus the planner's four per-cell search arrays.
void BM_ImprovedAStarConstruction(benchmark::State& state) {
  const int side = static_cast<int>(state.range(0));
  const auto& map = planningMapOfSide(side);
  for (auto _ : state) {
    auto planner = ofnav::makePlanner("improved-astar", map);
    benchmark::DoNotOptimize(planner.get());
    benchmark::ClobberMemory();
  }
  finish(state, side);
}

// One replan of the recovery (sim/recovery.hpp): a disc standing against the robot is marked on
// a copy of the grid, the PlanningMap and an Improved A* planner are rebuilt on it, and the
// planner plans from the robot (a quarter of the way across the map) to the goal (three
// quarters across), both on the nearest traversable cells. O(cells) for the rebuild, plus the
// search.
void BM_RecoveryReplan(benchmark::State& state) {
  const int side = static_cast<int>(state.range(0));
  const auto& map = planningMapOfSide(side);
  const auto nearestFree = [&](double fx, double fy) {
    const ofnav::OccupancyGrid& g = map.grid();
    const ofnav::Cell c0{static_cast<int>(fx * side), static_cast<int>(fy * side)};
    for (int r = 0; r < side; ++r) {
      for (int dr = -r; dr <= r; ++dr) {
        for (int dc = -r; dc <= r; ++dc) {
          const ofnav::Cell c{c0.col + dc, c0.row + dr};
          if (map.traversable(c)) return g.cellCenter(c);
        }
      }
    }
    return g.cellCenter(c0);
  };
  const ofnav::Vec2 robot = nearestFree(0.25, 0.5), goal = nearestFree(0.75, 0.5);
  const std::vector<ofnav::ObstacleState> standing{
      {robot + ofnav::Vec2(0.12 + 0.25 + 0.01, 0.0), {0.0, 0.0}, 0.25, true}};
  ofnav::RecoveryOptions options;
  options.enabled = true;
  options.blocked_after_s = 0.0;  // every call replans
  const ofnav::PlannerOnMap planner = [](const ofnav::PlanningMap& m) {
    return ofnav::makePlanner("improved-astar", m);
  };
  bool planned = false;
  for (auto _ : state) {
    ofnav::BlockedRecovery recovery(map, planner, options, 0.12);
    const auto path = recovery.update(0.0, {robot.x(), robot.y(), 0.0}, 0.0, standing, goal, {}, 0);
    planned = path.has_value();
    benchmark::DoNotOptimize(path);
  }
  if (!planned) state.SkipWithError("no path around the disc on this map");
  finish(state, side);
}

BENCHMARK(BM_PlanningMap)
    ->Name("precompute/planning-map")
    ->RangeMultiplier(2)
    ->Range(128, 1024)
    ->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::oN);
BENCHMARK(BM_SafetyDistanceMatrix)
    ->Name("precompute/sdm")
    ->RangeMultiplier(2)
    ->Range(128, 1024)
    ->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::oN);
BENCHMARK(BM_ImprovedAStarConstruction)
    ->Name("precompute/improved-astar-ctor")
    ->RangeMultiplier(2)
    ->Range(128, 1024)
    ->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::oN);
BENCHMARK(BM_RecoveryReplan)
    ->Name("recovery/replan")
    ->RangeMultiplier(2)
    ->Range(128, 512)
    ->Unit(benchmark::kMillisecond);

}  // namespace
