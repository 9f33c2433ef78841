// Planning on site-sized maps (1-4 M cells): ofnav's planners side by side with the Boost Graph
// Library's A* and a Dijkstra wavefront (what Nav2's NavFn computes), on the same queries, plus
// each map's one-off set-up (docs/experiments/benchmarks.md, "Large maps").
//
// One iteration of a query benchmark answers the map's whole query set (kQueries pairs drawn
// far apart); the t/query counter divides it out. The maps, the query sets and the exactness
// check (jps, astar and BGL agree on every optimal length) are built once, untimed. The
// set-up benchmarks time what a harness does once per map: the PlanningMap (distance field and
// traversability) and each planner's construction (its per-cell state; the SDM for
// improved-astar).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "bgl_grid.hpp"
#include "ofnav/io/map_loader.hpp"
#include "ofnav/map/map_generators.hpp"
#include "ofnav/planning/landmarks.hpp"
#include "ofnav/planning/path_utils.hpp"
#include "ofnav/planning/planner_factory.hpp"
#include "ofnav/planning/planning_map.hpp"
#include "ofnav/random/rng.hpp"
#ifdef OFNAV_BENCH_HAS_OMPL
#include "ofnav/ompl/rrt_star.hpp"
#endif

namespace {

using ofnav::Cell;
using ofnav::MapKind;
using ofnav::OccupancyGrid;
using ofnav::PlanningMap;

constexpr int kQueries = 8;
constexpr std::uint64_t kQuerySeed = 20261225;
constexpr double kLengthTolerance = 1e-9;  // relative, between optimal lengths

OccupancyGrid generated(MapKind kind, double side_m, double res, std::uint64_t seed,
                        const std::function<void(ofnav::MapGeneratorOptions&)>& tune = {}) {
  ofnav::MapGeneratorOptions o;
  o.kind = kind;
  o.width_m = side_m;
  o.height_m = side_m;
  o.resolution = res;
  o.seed = seed;
  if (tune) tune(o);
  return ofnav::generateMap(o);
}

/// The bundled office map (30 m x 20 m at 0.2 m) at 0.02 m: every cell split into 10 x 10, the
/// same walls and rooms at a real site map's resolution (1500 x 1000 = 1.5 M cells).
OccupancyGrid officeAtTwoCentimetres() {
  const OccupancyGrid coarse = ofnav::io::loadMap(OFNAV_SOURCE_DIR "/maps/office.yaml");
  constexpr int k = 10;
  OccupancyGrid fine(coarse.width() * k, coarse.height() * k, coarse.resolution() / k,
                     coarse.origin());
  for (int r = 0; r < fine.height(); ++r) {
    for (int c = 0; c < fine.width(); ++c) fine.set({c, r}, coarse.at({c / k, r / k}));
  }
  return fine;
}

struct MapSpec {
  const char* name;
  std::function<OccupancyGrid()> make;
  double inflation_radius_m;  ///< 0: a point robot, as the Moving AI benchmarks plan
};

// Moving AI-style maps plan for a point robot; the scenario-like ones for the paper's robot
// (r = 0.12 m), as the harness does.
const std::array<MapSpec, 5> kMaps{{
    {"random-1M",
     [] { return generated(MapKind::Random, 50, 0.05, 7, [](auto& o) { o.density = 0.2; }); }, 0.0},
    {"maze-4M",
     [] {
       return generated(MapKind::Maze, 100, 0.05, 7, [](auto& o) { o.corridor_width_m = 1.2; });
     },
     0.0},
    {"warehouse-1.7M",
     [] {
       return generated(MapKind::Corridors, 39, 0.03, 5, [](auto& o) {
         o.corridor_width_m = 1.6;
         o.block_m = 3.0;
       });
     },
     0.12},
    {"rooms-4M",
     [] {
       return generated(MapKind::Rooms, 100, 0.05, 3, [](auto& o) {
         o.room_min_m = 6.0;
         o.door_width_m = 1.2;
       });
     },
     0.12},
    {"office-x10-1.5M", officeAtTwoCentimetres, 0.12},
}};

struct Setup {
  OccupancyGrid grid;
  std::unique_ptr<PlanningMap> map;
  std::vector<ofnav::PlanRequest> queries;
  std::vector<double> optimal_m;  ///< astar's search_cost per query
  std::unique_ptr<ofnav::bench::BglGraph> bgl;
  std::string error;
};

std::unique_ptr<Setup> buildSetup(const MapSpec& spec) {
  auto s = std::make_unique<Setup>();
  s->grid = spec.make();
  ofnav::PlanningMapOptions pmo;
  pmo.inflation_radius_m = spec.inflation_radius_m;
  s->map = std::make_unique<PlanningMap>(s->grid, pmo);
  const PlanningMap& map = *s->map;
  const OccupancyGrid& g = map.grid();
  // Queries: traversable, at least 60 % of the map's side apart, reachable (by jps).
  auto jps = ofnav::makePlanner("jps", map);
  auto astar = ofnav::makePlanner("astar", map);
  ofnav::Rng rng(kQuerySeed);
  const auto draw = [&] {
    for (;;) {
      const Cell c{static_cast<int>(rng.uniformInt(0, g.width() - 1)),
                   static_cast<int>(rng.uniformInt(0, g.height() - 1))};
      if (map.traversable(c)) return c;
    }
  };
  const double min_apart = 0.6 * std::min(g.width(), g.height());
  for (int attempt = 0; attempt < 1000 && s->queries.size() < kQueries; ++attempt) {
    const Cell a = draw(), b = draw();
    if (std::hypot(a.col - b.col, a.row - b.row) < min_apart) continue;
    ofnav::PlanRequest q;
    q.start = g.cellCenter(a);
    q.goal = g.cellCenter(b);
    q.limits.max_time_s = 1e300;
    if (!jps->plan(q).ok()) continue;
    s->queries.push_back(q);
  }
  if (s->queries.size() < kQueries) {
    s->error = std::string(spec.name) + ": could not draw enough reachable queries";
    return s;
  }
  // The exactness check: astar, jps and BGL's A* agree on every optimal length.
  s->bgl = std::make_unique<ofnav::bench::BglGraph>(ofnav::bench::buildBglGraph(map));
  ofnav::bench::BglAStar bgl(*s->bgl, g.width(), g.resolution());
  for (std::size_t i = 0; i < s->queries.size(); ++i) {
    const auto& q = s->queries[i];
    const double a = astar->plan(q).stats.search_cost;
    const double j = jps->plan(q).stats.search_cost;
    const auto b = bgl.run(static_cast<ofnav::bench::Vertex>(g.index(*g.worldToCell(q.start))),
                           static_cast<ofnav::bench::Vertex>(g.index(*g.worldToCell(q.goal))));
    s->optimal_m.push_back(a);
    if (std::abs(j - a) > kLengthTolerance * a || !b.found ||
        std::abs(b.distance - a) > kLengthTolerance * a) {
      char buf[256];
      std::snprintf(buf, sizeof buf, "%s: query %zu: astar %.12f, jps %.12f, BGL %.12f", spec.name,
                    i, a, j, b.found ? b.distance : -1.0);
      s->error = buf;
      return s;
    }
  }
  return s;
}

const Setup& setupOf(std::size_t i) {
  static std::array<std::unique_ptr<Setup>, kMaps.size()> cache;
  if (!cache[i]) cache[i] = buildSetup(kMaps[i]);
  return *cache[i];
}

void counters(benchmark::State& state, const Setup& s, double expansions, double length) {
  const auto kPer = benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert;
  state.counters["cells"] = static_cast<double>(s.map->grid().cellCount());
  state.counters["exp/query"] = expansions / kQueries;
  state.counters["len_m/query"] = length / kQueries;  // over the solved ones
  state.counters["t/query"] = benchmark::Counter(kQueries, kPer);
}

/// improved-astar with the ALT heuristic (SdmOptions::landmarks).
const int kLandmarks =
    std::getenv("OFNAV_BENCH_LANDMARKS") ? std::atoi(std::getenv("OFNAV_BENCH_LANDMARKS")) : 8;
const std::string kImprovedAlt = "improved-astar-landmarks" + std::to_string(kLandmarks);

/// A benchmark row's planner: a factory name, or kImprovedAlt.
std::unique_ptr<ofnav::GlobalPlanner> plannerFor(const std::string& row, const PlanningMap& map) {
  if (row != kImprovedAlt) return ofnav::makePlanner(row, map);
  ofnav::PlannerSettings settings;
  settings.sdm.landmarks = kLandmarks;
  return ofnav::makePlanner("improved-astar", map, settings);
}

void BM_Query(benchmark::State& state, std::size_t m, const std::string& planner_name) {
  const Setup& s = setupOf(m);
  if (!s.error.empty()) return state.SkipWithError(s.error.c_str());
  auto planner = plannerFor(planner_name, *s.map);
  // Untimed: warms the buffers and gives the counters. A planner that fails a query (rrt-star
  // within its default budget) is timed all the same, and `solved` says how many it answered.
  double expansions = 0.0, length = 0.0, solved = 0.0;
  for (const auto& q : s.queries) {
    ofnav::PlanRequest req = q;
    req.seed = 1;
    const auto r = planner->plan(req);
    expansions += static_cast<double>(r.stats.expansions);
    if (!r.ok()) continue;
    ++solved;
    length += ofnav::polylineLength(r.path.waypoints);
  }
  for (auto _ : state) {
    for (const auto& q : s.queries) {
      ofnav::PlanRequest req = q;
      req.seed = 1;
      auto r = planner->plan(req);
      benchmark::DoNotOptimize(r);
    }
  }
  counters(state, s, expansions, solved > 0 ? length * kQueries / solved : 0.0);
  state.counters["solved"] = solved;
}

void BM_Bgl(benchmark::State& state, std::size_t m, bool dijkstra) {
  const Setup& s = setupOf(m);
  if (!s.error.empty()) return state.SkipWithError(s.error.c_str());
  const OccupancyGrid& g = s.map->grid();
  ofnav::bench::BglAStar bgl(*s.bgl, g.width(), g.resolution(), dijkstra);
  const auto vertex = [&](const ofnav::Vec2& p) {
    return static_cast<ofnav::bench::Vertex>(g.index(*g.worldToCell(p)));
  };
  double expansions = 0.0, length = 0.0;
  for (std::size_t i = 0; i < s.queries.size(); ++i) {
    const auto r = bgl.run(vertex(s.queries[i].start), vertex(s.queries[i].goal));
    if (!r.found || std::abs(r.distance - s.optimal_m[i]) > kLengthTolerance * s.optimal_m[i]) {
      return state.SkipWithError("BGL: a length differs from astar's");
    }
    expansions += static_cast<double>(r.expansions);
    length += r.distance;
  }
  for (auto _ : state) {
    for (const auto& q : s.queries) {
      auto r = bgl.run(vertex(q.start), vertex(q.goal));
      benchmark::DoNotOptimize(r);
    }
  }
  counters(state, s, expansions, length);
}

void BM_SetupPlanningMap(benchmark::State& state, std::size_t m) {
  const Setup& s = setupOf(m);
  ofnav::PlanningMapOptions pmo;
  pmo.inflation_radius_m = kMaps[m].inflation_radius_m;
  for (auto _ : state) {
    PlanningMap map(s.grid, pmo);
    benchmark::DoNotOptimize(map);
  }
  state.counters["cells"] = static_cast<double>(s.grid.cellCount());
}

void BM_SetupPlanner(benchmark::State& state, std::size_t m, const std::string& planner_name) {
  const Setup& s = setupOf(m);
  for (auto _ : state) {
    auto planner = ofnav::makePlanner(planner_name, *s.map);
    benchmark::DoNotOptimize(planner);
  }
  state.counters["cells"] = static_cast<double>(s.grid.cellCount());
}

/// The landmark table, built once per map and shared by its planners (PlanningMap::landmarks).
void BM_SetupLandmarks(benchmark::State& state, std::size_t m) {
  const Setup& s = setupOf(m);
  for (auto _ : state) {
    ofnav::LandmarkTable table(*s.map, kLandmarks);
    benchmark::DoNotOptimize(table);
  }
  state.counters["cells"] = static_cast<double>(s.grid.cellCount());
}

const bool kRegistered = [] {
  std::vector<std::string> planners{"jps", "astar", "improved-astar", kImprovedAlt, "theta-star"};
#ifdef OFNAV_BENCH_HAS_OMPL
  ofnav::ompl::registerPlanners();
  planners.push_back("rrt-star");
#endif
  for (std::size_t m = 0; m < kMaps.size(); ++m) {
    const std::string map = kMaps[m].name;
    benchmark::RegisterBenchmark(("setup/planning-map/" + map).c_str(), BM_SetupPlanningMap, m)
        ->Unit(benchmark::kMillisecond);
    for (const std::string& p : {std::string("astar"), std::string("improved-astar")}) {
      benchmark::RegisterBenchmark(("setup/" + p + "/" + map).c_str(), BM_SetupPlanner, m, p)
          ->Unit(benchmark::kMillisecond);
    }
    benchmark::RegisterBenchmark(
        ("setup/landmarks" + std::to_string(kLandmarks) + "/" + map).c_str(), BM_SetupLandmarks, m)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
    for (const std::string& p : planners) {
      auto* b = benchmark::RegisterBenchmark(("query/" + p + "/" + map).c_str(), BM_Query, m, p)
                    ->Unit(benchmark::kMillisecond);
      // Seconds per query on the 4 M-cell maps: one pass of the query set per repetition.
      if (p == "theta-star" || p == "rrt-star") b->Iterations(1);
    }
    benchmark::RegisterBenchmark(("query/bgl-astar/" + map).c_str(), BM_Bgl, m, false)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("query/bgl-dijkstra/" + map).c_str(), BM_Bgl, m, true)
        ->Unit(benchmark::kMillisecond);
  }
  return true;
}();

}  // namespace
