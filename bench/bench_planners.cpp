// Query-time micro-benchmarks: ofnav's astar, sdm-astar and improved-astar against the Boost
// Graph Library's astar_search on the same 512 x 512 grids, in the same run
// (docs/experiments/benchmarks.md).
//
// One benchmark iteration runs the whole fixed query set (kQueries start/goal pairs) once, in
// order; "Time" is therefore the time of kQueries queries and the t/query counter divides it out.
// Everything per map (map generation, PlanningMap, the query set, the BGL graph, the
// BGL-vs-ofnav length check) is built once, untimed, and shared by every benchmark of that map.
// Planners are constructed before the timed loop, so the SDM table (a one-off per-map cost timed
// separately in bench_precompute.cpp) is never inside the timing.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "bgl_grid.hpp"
#include "ofnav/map/map_generators.hpp"
#include "ofnav/planning/grid_astar.hpp"
#include "ofnav/planning/path_utils.hpp"
#include "ofnav/planning/planner_factory.hpp"
#include "ofnav/planning/planning_map.hpp"
#include "ofnav/random/rng.hpp"

namespace {

using ofnav::Cell;
using ofnav::MapKind;
using ofnav::PlanningMap;
using ofnav::bench::BglAStar;
using ofnav::bench::BglGraph;
using ofnav::bench::buildBglGraph;
using ofnav::bench::EarlyExitVisitor;
using ofnav::bench::EdgeWeight;
using ofnav::bench::FoundGoal;
using ofnav::bench::OctileHeuristic;
using ofnav::bench::Vertex;

constexpr int kMapCells = 512;               // 512 x 512 cells
constexpr double kResolution = 0.2;          // [m/cell]
constexpr int kQueries = 16;                 // start/goal pairs per map
constexpr double kMinSeparationCells = 300;  // Euclidean distance between start and goal [cells]
constexpr std::uint64_t kQuerySeed = 20240917;
constexpr double kLengthTolerance = 1e-9;  // |BGL distance - ofnav search_cost| [m]

struct SetupSpec {
  const char* name;
  MapKind kind;
  double inflation_radius_m;
  std::uint64_t map_seed;
};

// Point-robot maps (inflation 0: the traversable set is exactly the free cells, as BGL sees it)
// and the paper's robot (r = 0.12 m) on the same random and rooms maps.
constexpr std::array<SetupSpec, 5> kSetups{{
    {"random-r0", MapKind::Random, 0.0, 7},
    {"rooms-r0", MapKind::Rooms, 0.0, 7},
    {"maze-r0", MapKind::Maze, 0.0, 7},
    {"random-r0.12", MapKind::Random, 0.12, 7},
    {"rooms-r0.12", MapKind::Rooms, 0.12, 7},
}};

ofnav::OccupancyGrid makeGrid(const SetupSpec& spec) {
  ofnav::MapGeneratorOptions o;
  o.kind = spec.kind;
  o.width_m = kMapCells * kResolution;
  o.height_m = kMapCells * kResolution;
  o.resolution = kResolution;
  o.seed = spec.map_seed;
  o.density = 0.2;  // random: 20 % of the cells occupied
  return ofnav::generateMap(o);
}

// ---------------------------------------------------------------------------------------------
// Per-map setup, built once and cached.
// ---------------------------------------------------------------------------------------------
struct Query {
  Cell start, goal;
  ofnav::PlanRequest request;  // start/goal at the cell centres
};

struct Setup {
  std::unique_ptr<PlanningMap> map;
  std::vector<Query> queries;
  std::vector<double> astar_cost;  // ofnav astar search_cost per query [m]
  std::unique_ptr<BglGraph> bgl;
  double max_length_delta = 0.0;  // max over queries of |BGL distance - ofnav search_cost| [m]
  std::string error;              // non-empty: every benchmark of this map skips with this message
};

std::unique_ptr<Setup> buildSetup(const SetupSpec& spec) {
  auto s = std::make_unique<Setup>();
  ofnav::PlanningMapOptions pmo;
  pmo.inflation_radius_m = spec.inflation_radius_m;
  s->map = std::make_unique<PlanningMap>(makeGrid(spec), pmo);
  const PlanningMap& map = *s->map;
  const auto& grid = map.grid();

  // Draw the queries: traversable, far apart, and reachable according to a plain ofnav A*.
  auto astar = ofnav::makePlanner("astar", map);
  ofnav::Rng rng(kQuerySeed);
  auto drawCell = [&]() {
    for (;;) {
      const Cell c{static_cast<int>(rng.uniformInt(0, grid.width() - 1)),
                   static_cast<int>(rng.uniformInt(0, grid.height() - 1))};
      if (map.traversable(c)) return c;
    }
  };
  for (int attempt = 0; attempt < 10000 && static_cast<int>(s->queries.size()) < kQueries;
       ++attempt) {
    Query q;
    q.start = drawCell();
    q.goal = drawCell();
    if (std::hypot(q.goal.col - q.start.col, q.goal.row - q.start.row) < kMinSeparationCells)
      continue;
    q.request.start = grid.cellCenter(q.start);
    q.request.goal = grid.cellCenter(q.goal);
    const auto r = astar->plan(q.request);
    if (!r.ok()) continue;
    s->queries.push_back(q);
    s->astar_cost.push_back(r.stats.search_cost);
  }
  if (static_cast<int>(s->queries.size()) < kQueries) {
    s->error = std::string(spec.name) + ": could not draw enough reachable query pairs";
    return s;
  }

  // BGL graph and the length check: BGL's goal distance must equal ofnav's search_cost.
  s->bgl = std::make_unique<BglGraph>(buildBglGraph(map));
  BglAStar bgl(*s->bgl, grid.width(), grid.resolution());
  for (std::size_t i = 0; i < s->queries.size(); ++i) {
    const auto& q = s->queries[i];
    const auto r =
        bgl.run(static_cast<Vertex>(grid.index(q.start)), static_cast<Vertex>(grid.index(q.goal)));
    const double delta = r.found ? std::abs(r.distance - s->astar_cost[i]) : 1e300;
    s->max_length_delta = std::max(s->max_length_delta, delta);
    if (!(delta <= kLengthTolerance)) {
      char buf[256];
      std::snprintf(buf, sizeof buf, "%s: query %zu: BGL distance %.12f != ofnav search_cost %.12f",
                    spec.name, i, r.found ? r.distance : -1.0, s->astar_cost[i]);
      s->error = buf;
      return s;
    }
  }
  return s;
}

const Setup& getSetup(std::size_t i) {
  static std::array<std::unique_ptr<Setup>, kSetups.size()> cache;
  if (!cache[i]) cache[i] = buildSetup(kSetups[i]);
  return *cache[i];
}

void setCounters(benchmark::State& state, double expansions_per_set, double length_per_set) {
  state.counters["queries"] = kQueries;
  state.counters["exp/query"] = expansions_per_set / kQueries;
  state.counters["len_m/query"] = length_per_set / kQueries;
  // Inverted iteration-invariant rates: (CPU time of the run) / (count * iterations), in seconds;
  // the console prints them with an SI prefix ("212ns", "3.1ms").
  const auto kPer = benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert;
  state.counters["t/exp"] = benchmark::Counter(expansions_per_set, kPer);
  state.counters["t/query"] = benchmark::Counter(kQueries, kPer);
}

// ---------------------------------------------------------------------------------------------
// Benchmarks.
// ---------------------------------------------------------------------------------------------
void BM_Ofnav(benchmark::State& state, std::size_t setup_index, const std::string& planner_name,
              ofnav::PlannerSettings settings) {
  const Setup& s = getSetup(setup_index);
  if (!s.error.empty()) {
    state.SkipWithError(s.error.c_str());
    return;
  }
  auto planner = ofnav::makePlanner(planner_name, *s.map, settings);  // untimed: SDM built here
  // Untimed pass: warms the planner's buffers, checks success, and gives the counters.
  double expansions = 0.0, length = 0.0, generated = 0.0;
  for (std::size_t i = 0; i < s.queries.size(); ++i) {
    const auto r = planner->plan(s.queries[i].request);
    if (!r.ok()) {
      state.SkipWithError(
          (planner_name + ": a query failed: " + std::string(ofnav::toString(r.status))).c_str());
      return;
    }
    if (planner_name == "astar" &&
        std::abs(r.stats.search_cost - s.astar_cost[i]) > kLengthTolerance) {
      state.SkipWithError("astar: search_cost differs from the setup run");
      return;
    }
    expansions += static_cast<double>(r.stats.expansions);
    generated += static_cast<double>(r.stats.generated);
    // Geometric length of the returned waypoints (for astar this is the grid path = search_cost;
    // sdm/improved search_cost includes the SDM penalty, so it is not used here).
    length += ofnav::polylineLength(r.path.waypoints);
  }
  // Per-query time against plain astar on the same query (the target is per query):
  // the minimum of 7 runs of each, so scheduler noise does not decide a ratio. Untimed by the
  // benchmark loop, but measured in the same run on the same machine.
  std::vector<double> ratios;
  if (planner_name != "astar") {
    auto astar = ofnav::makePlanner("astar", *s.map);
    auto minTime = [](ofnav::GlobalPlanner& p, const ofnav::PlanRequest& req) {
      double best = std::numeric_limits<double>::infinity();
      for (int k = 0; k < 7; ++k) {
        const auto t0 = std::chrono::steady_clock::now();
        auto r = p.plan(req);
        benchmark::DoNotOptimize(r);
        best = std::min(
            best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      }
      return best;
    };
    for (const auto& q : s.queries)
      ratios.push_back(minTime(*planner, q.request) / minTime(*astar, q.request));
    std::sort(ratios.begin(), ratios.end());
  }
  for (auto _ : state) {
    for (const auto& q : s.queries) {
      auto r = planner->plan(q.request);
      benchmark::DoNotOptimize(r);
    }
  }
  setCounters(state, expansions, length);
  if (!ratios.empty()) {
    state.counters["max_ratio_vs_astar"] = ratios.back();
    state.counters["median_ratio_vs_astar"] = ratios[ratios.size() / 2];
  }
  state.counters["gen/query"] =
      generated /
      kQueries;  // nodes inserted into the open list (decrease-key: at most once per node)
}

void BM_Bgl(benchmark::State& state, std::size_t setup_index) {
  const Setup& s = getSetup(setup_index);
  if (!s.error.empty()) {
    state.SkipWithError(s.error.c_str());
    return;
  }
  const auto& grid = s.map->grid();
  BglAStar bgl(*s.bgl, grid.width(), grid.resolution());
  std::vector<std::pair<Vertex, Vertex>> st;
  for (const auto& q : s.queries) {
    st.emplace_back(static_cast<Vertex>(grid.index(q.start)),
                    static_cast<Vertex>(grid.index(q.goal)));
  }
  double expansions = 0.0, length = 0.0;
  for (const auto& [a, b] : st) {  // untimed warm-up pass, gives the counters
    const auto r = bgl.run(a, b);
    expansions += static_cast<double>(r.expansions);
    length += r.distance;
  }
  for (auto _ : state) {
    for (const auto& [a, b] : st) {
      auto r = bgl.run(a, b);
      benchmark::DoNotOptimize(r);
    }
  }
  setCounters(state, expansions, length);
  state.counters["max_dlen_m"] = s.max_length_delta;  // the setup's BGL-vs-ofnav length check
}

// boost::astar_search as most code calls it: named parameters, predecessor and distance vectors
// allocated per query, cost/colour maps allocated and all V vertices initialised inside BGL.
// For reference only; the fair baseline is BM_Bgl.
void BM_BglStock(benchmark::State& state, std::size_t setup_index) {
  const Setup& s = getSetup(setup_index);
  if (!s.error.empty()) {
    state.SkipWithError(s.error.c_str());
    return;
  }
  const auto& grid = s.map->grid();
  const BglGraph& g = *s.bgl;
  const std::size_t n = boost::num_vertices(g);
  std::vector<Vertex> scratch;
  scratch.reserve(n);
  auto run = [&](Vertex a, Vertex b, std::size_t* expansions) {
    std::vector<Vertex> pred(n);
    std::vector<double> dist(n);
    scratch.clear();
    std::vector<Vertex> path;
    try {
      boost::astar_search(
          g, a, OctileHeuristic(grid.width(), grid.resolution(), b),
          boost::predecessor_map(
              boost::make_iterator_property_map(pred.data(), boost::get(boost::vertex_index, g)))
              .distance_map(boost::make_iterator_property_map(dist.data(),
                                                              boost::get(boost::vertex_index, g)))
              .weight_map(boost::get(&EdgeWeight::w, g))
              .visitor(EarlyExitVisitor(b, expansions, &scratch)));
    } catch (const FoundGoal&) {
      for (Vertex v = b;; v = pred[v]) {
        path.push_back(v);
        if (v == a) break;
      }
    }
    return std::make_pair(dist[b], path.size());
  };
  double expansions = 0.0, length = 0.0;
  for (std::size_t i = 0; i < s.queries.size(); ++i) {
    const auto& q = s.queries[i];
    std::size_t e = 0;
    const auto [d, cells] =
        run(static_cast<Vertex>(grid.index(q.start)), static_cast<Vertex>(grid.index(q.goal)), &e);
    if (cells == 0 || std::abs(d - s.astar_cost[i]) > kLengthTolerance) {
      state.SkipWithError("bgl-astar-stock: distance differs from ofnav search_cost");
      return;
    }
    expansions += static_cast<double>(e);
    length += d;
  }
  std::size_t sink = 0;
  for (auto _ : state) {
    for (const auto& q : s.queries) {
      auto r = run(static_cast<Vertex>(grid.index(q.start)),
                   static_cast<Vertex>(grid.index(q.goal)), &sink);
      benchmark::DoNotOptimize(r);
    }
  }
  setCounters(state, expansions, length);
}

const bool kRegistered = [] {
  for (std::size_t i = 0; i < kSetups.size(); ++i) {
    const std::string map = kSetups[i].name;
    benchmark::RegisterBenchmark(("query/bgl-astar/" + map).c_str(), BM_Bgl, i)
        ->Unit(benchmark::kMillisecond);
    if (map == "random-r0") {
      benchmark::RegisterBenchmark(("query/bgl-astar-stock/" + map).c_str(), BM_BglStock, i)
          ->Unit(benchmark::kMillisecond);
    }
    for (const char* planner : {"astar", "sdm-astar", "improved-astar"}) {
      benchmark::RegisterBenchmark(("query/" + std::string(planner) + "/" + map).c_str(), BM_Ofnav,
                                   i, std::string(planner), ofnav::PlannerSettings{})
          ->Unit(benchmark::kMillisecond);
    }
    if (map.rfind("random", 0) == 0) {
      // For information: the same improved-astar with the literal eq. (1) (SdmMode::Priority,
      // the penalty only reorders the open list) instead of the default Accumulated mode.
      ofnav::PlannerSettings priority;
      priority.sdm.mode = ofnav::SdmMode::Priority;
      benchmark::RegisterBenchmark(("query/improved-astar-priority/" + map).c_str(), BM_Ofnav, i,
                                   std::string("improved-astar"), priority)
          ->Unit(benchmark::kMillisecond);
    }
  }
  return true;
}();

}  // namespace
