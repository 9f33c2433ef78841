// The one-off per-map work, timed at 128^2 ... 1024^2 cells to show it is O(cells)
// (docs/benchmarks.md). One iteration builds the object once; Complexity(oN) fits time = k * N
// with N = cells, and t/cell is the CPU time divided by the cell count.

#include <benchmark/benchmark.h>

#include <cstdint>
#include <map>
#include <memory>

#include "ofnav/map/map_generators.hpp"
#include "ofnav/planning/planner_factory.hpp"
#include "ofnav/planning/planning_map.hpp"
#include "ofnav/planning/safety_distance_matrix.hpp"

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

}  // namespace
