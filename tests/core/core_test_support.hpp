// Helpers shared by the core test files (random maps and cells drawn from explicit seeds).
#pragma once

#include <optional>

#include "ofnav/map/occupancy_grid.hpp"
#include "ofnav/planning/planning_map.hpp"
#include "ofnav/random/rng.hpp"

namespace ofnav::test {

/// A w x h grid whose cells are occupied independently with probability `density`.
inline OccupancyGrid randomGrid(Rng& r, int w, int h, double res, double density) {
  OccupancyGrid g(w, h, res);
  for (auto& s : g.cells()) s = r.uniform01() < density ? CellState::Occupied : CellState::Free;
  return g;
}

/// A random traversable cell of the map, or nullopt when 1000 draws find none.
inline std::optional<Cell> randomTraversable(Rng& r, const PlanningMap& m) {
  for (int t = 0; t < 1000; ++t) {
    const Cell c{static_cast<int>(r.uniformInt(0, m.grid().width() - 1)),
                 static_cast<int>(r.uniformInt(0, m.grid().height() - 1))};
    if (m.traversable(c)) return c;
  }
  return std::nullopt;
}

}  // namespace ofnav::test
