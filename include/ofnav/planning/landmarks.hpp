// ALT landmark distances (Goldberg and Harrelson, "Computing the shortest path: A* search meets
// graph theory", SODA 2005) for the grid planners' heuristic on large maps.
//
// For a landmark cell L, the triangle inequality gives |d(L, g) - d(L, n)| <= d(n, g) for every
// pair of cells, so the largest such difference over a few landmarks is a lower bound on the
// path length from n to the goal g that, unlike the octile distance, sees walls. The table holds
// d(L, .) for every traversable cell under the grid planners' move rule (8 neighbours, no corner
// cutting), so the bound holds for 4-connected searches too, and for costs that add penalties to
// the length (the SDM's), which only make paths dearer.
#pragma once

#include <cstddef>
#include <vector>

#include "ofnav/map/occupancy_grid.hpp"

namespace ofnav {

class PlanningMap;

class LandmarkTable {
 public:
  /// Most landmarks a table takes: each costs one Dijkstra over the map and 4 bytes a cell.
  static constexpr int kMaxLandmarks = 32;

  /// Chooses `count` landmarks in each connected component of the traversable cells by farthest
  /// point selection (the first farthest from the component's first cell in row-major order, each
  /// next one farthest from those chosen), deterministically, and stores their distances. O(count
  /// * cells log cells). Throws std::invalid_argument unless 1 <= count <= kMaxLandmarks.
  LandmarkTable(const PlanningMap& map, int count);

  int count() const { return count_; }
  /// The landmarks of every component, in the order chosen.
  const std::vector<Cell>& landmarks() const { return cells_; }
  /// Distances [m] from the landmarks of cell i's component to cell i (grid index), rounded down
  /// to float, then zeros up to stride() entries; all zeros on cells that are not traversable.
  const float* distances(std::size_t i) const { return d_.data() + i * stride_; }
  /// Entries per cell: count() rounded up to a multiple of 4, so the bound runs in 4-wide lanes.
  std::size_t stride() const { return stride_; }

  /// max over landmarks of |d(L, a) - d(L, b)| for the distances() of two cells: a lower bound on
  /// the path length between them when they are in one component (meaningless otherwise, but
  /// finite).
  double lowerBound(const float* a, const float* b) const {
    float m[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    for (std::size_t j = 0; j < stride_; j += 4) {
      for (std::size_t l = 0; l < 4; ++l) {
        const float d = a[j + l] > b[j + l] ? a[j + l] - b[j + l] : b[j + l] - a[j + l];
        m[l] = d > m[l] ? d : m[l];
      }
    }
    const float m01 = m[0] > m[1] ? m[0] : m[1], m23 = m[2] > m[3] ? m[2] : m[3];
    return m01 > m23 ? m01 : m23;
  }

 private:
  int count_ = 0;
  std::size_t stride_ = 0;
  std::vector<Cell> cells_;
  std::vector<float> d_;  ///< d_[i * stride + j]: landmark j of cell i's component to cell i
};

}  // namespace ofnav
