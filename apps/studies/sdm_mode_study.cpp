// Measures which SDM mode (paper eq. 1 literal "priority" vs "accumulated") keeps paths away
// from walls, and at what length cost, and how the key-turning-node shortcut margin trades
// waypoints against clearance, over random queries on the bundled maps.
//
//   build/ofnav_sdm_study [--queries N] [--seed S] maps/office.yaml maps/cluttered.yaml ...
//
// Prints one Markdown table (docs/experiments/planner_studies.md quotes it). Queries are drawn
// with ofnav::Rng from the seed among traversable cells at least 10 m apart; unreachable pairs
// are redrawn.
#include <fmt/core.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "ofnav/io/map_loader.hpp"
#include "ofnav/planning/path_metrics.hpp"
#include "ofnav/planning/planner_factory.hpp"
#include "ofnav/random/rng.hpp"

namespace {

struct Config {
  std::string label;
  std::string planner;
  ofnav::SdmMode mode;
  double weight;
  double ktn_margin = 0.05;
  double heuristic_weight = 1.0;
};

struct Sums {
  double min_clearance = 0, mean_clearance = 0, length = 0, waypoints = 0, heading = 0,
         expansions = 0;
  double near_wall = 0;  // share of the dense path closer than r + delta = 0.32 m to a wall
  int n = 0;
};

}  // namespace

int main(int argc, char** argv) {
  int queries = 100;
  std::uint64_t seed = 2024;
  std::vector<std::string> maps;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--queries" && i + 1 < argc) {
      queries = std::atoi(argv[++i]);
    } else if (arg == "--seed" && i + 1 < argc) {
      seed = std::strtoull(argv[++i], nullptr, 10);
    } else {
      maps.push_back(arg);
    }
  }
  if (maps.empty() || queries <= 0) {
    fmt::print(stderr, "usage: ofnav_sdm_study [--queries N] [--seed S] MAP.yaml...\n");
    return 2;
  }
  const std::vector<Config> configs{
      {"astar", "astar", ofnav::SdmMode::Accumulated, 0.0},
      {"priority a=1", "sdm-astar", ofnav::SdmMode::Priority, 1.0},
      {"priority a=5", "sdm-astar", ofnav::SdmMode::Priority, 5.0},
      {"accumulated a=0.2", "sdm-astar", ofnav::SdmMode::Accumulated, 0.2},
      {"accumulated a=1", "sdm-astar", ofnav::SdmMode::Accumulated, 1.0},
      {"accumulated a=5", "sdm-astar", ofnav::SdmMode::Accumulated, 5.0},
      {"accumulated a=1, w=1.5", "sdm-astar", ofnav::SdmMode::Accumulated, 1.0, 0.2, 1.5},
      {"improved, margin 0.05", "improved-astar", ofnav::SdmMode::Accumulated, 1.0, 0.05},
      {"improved, margin 0.10", "improved-astar", ofnav::SdmMode::Accumulated, 1.0, 0.10},
      {"improved, margin 0.20", "improved-astar", ofnav::SdmMode::Accumulated, 1.0, 0.20},
      {"improved, margin 0.30", "improved-astar", ofnav::SdmMode::Accumulated, 1.0, 0.30},
      {"improved, margin 0.20, w=1.5 (default)", "improved-astar", ofnav::SdmMode::Accumulated, 1.0,
       0.20, 1.5},
  };
  fmt::print(
      "| map | configuration | mean min clearance [m] | mean clearance [m] | share of path within "
      "0.32 m of a wall | mean length [m] | mean waypoints | mean total heading change [rad] | "
      "mean expansions |\n");
  fmt::print("|---|---|---|---|---|---|---|---|---|\n");
  try {
    for (const std::string& file : maps) {
      ofnav::PlanningMapOptions mo;
      mo.inflation_radius_m = 0.12;
      const ofnav::PlanningMap map(ofnav::io::loadMap(file), mo);
      const auto& grid = map.grid();
      // Draw the query set once per map, so every configuration plans the same queries.
      ofnav::Rng rng = ofnav::Rng(seed).split(std::hash<std::string>{}(file)&0xffff);
      auto reference = ofnav::makePlanner("astar", map);
      std::vector<ofnav::PlanRequest> requests;
      for (int attempt = 0; attempt < 100 * queries && static_cast<int>(requests.size()) < queries;
           ++attempt) {
        const auto a = static_cast<std::size_t>(
            rng.uniformInt(0, static_cast<std::int64_t>(grid.cellCount()) - 1));
        const auto b = static_cast<std::size_t>(
            rng.uniformInt(0, static_cast<std::int64_t>(grid.cellCount()) - 1));
        if (!map.traversable(a) || !map.traversable(b)) continue;
        ofnav::PlanRequest r{grid.cellCenter(grid.cellAt(a)), grid.cellCenter(grid.cellAt(b)), {}};
        if ((r.goal - r.start).norm() < 10.0) continue;
        if (!reference->plan(r).ok()) continue;
        requests.push_back(r);
      }
      for (const Config& c : configs) {
        ofnav::PlannerSettings settings;
        settings.sdm.mode = c.mode;
        settings.sdm.weight = c.weight;
        settings.key_turning_nodes.margin_m = c.ktn_margin;
        settings.sdm.heuristic_weight = c.heuristic_weight;
        auto planner = ofnav::makePlanner(c.planner, map, settings);
        Sums s;
        for (const auto& r : requests) {
          const auto result = planner->plan(r);
          if (!result.ok()) continue;
          const auto m = ofnav::computePathMetrics(result, map.distanceField());
          s.min_clearance += m.min_clearance_m;
          s.mean_clearance += m.mean_clearance_m;
          s.length += m.length_m;
          s.waypoints += static_cast<double>(m.waypoints);
          s.heading += m.total_heading_change_rad;
          s.expansions += static_cast<double>(m.expansions);
          int near = 0;
          for (const auto& p : result.path.dense)
            near += map.distanceField().obstacleDistance(p) < 0.32 ? 1 : 0;
          s.near_wall += static_cast<double>(near) / static_cast<double>(result.path.dense.size());
          ++s.n;
        }
        const double n = s.n > 0 ? s.n : 1;
        fmt::print("| {} | {} | {:.3f} | {:.3f} | {:.1f}% | {:.2f} | {:.1f} | {:.2f} | {:.0f} |\n",
                   file, c.label, s.min_clearance / n, s.mean_clearance / n,
                   100.0 * s.near_wall / n, s.length / n, s.waypoints / n, s.heading / n,
                   s.expansions / n);
      }
    }
  } catch (const std::exception& e) {
    fmt::print(stderr, "ofnav_sdm_study: error: {}\n", e.what());
    return 2;
  }
  return 0;
}
