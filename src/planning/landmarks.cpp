#include "ofnav/planning/landmarks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "ofnav/planning/planning_map.hpp"

namespace ofnav {

namespace {

constexpr double kSqrt2 = 1.41421356237309504880;

/// The traversable cells in a padded index space (a ring of blocked cells around the grid), so a
/// neighbour is index + offset with no bounds checks, as in GridAStar.
struct PaddedGrid {
  int width = 0;  ///< padded
  std::vector<std::uint8_t> free;
  explicit PaddedGrid(const PlanningMap& map) : width(map.grid().width() + 2) {
    const OccupancyGrid& g = map.grid();
    free.assign(static_cast<std::size_t>(width) * (g.height() + 2), 0);
    for (int r = 0; r < g.height(); ++r) {
      for (int c = 0; c < g.width(); ++c) {
        free[padded(c, r)] = map.traversable(Cell{c, r}) ? 1 : 0;
      }
    }
  }
  std::size_t padded(int c, int r) const {
    return static_cast<std::size_t>(r + 1) * static_cast<std::size_t>(width) +
           static_cast<std::size_t>(c + 1);
  }
};

/// Dijkstra over one component under the grid planners' move rule (8 neighbours, a diagonal
/// step needs both cells beside it free), in padded indices. `dist` is +inf where it has not
/// been; what it reaches is listed in `reached`; the caller resets both.
///
/// The open list is Dial's bucket queue with buckets one cell (res) wide, the shortest step: a
/// cell taken from bucket b has its distance in [b res, (b + 1) res), and every step from it
/// lands in a later bucket, so no cell of bucket b can still improve another, and each is final
/// when its bucket is reached. Steps are res or res sqrt 2 < 2 res, so three buckets in a ring
/// hold everything open. A relaxation is put at least one bucket ahead even where rounding
/// would compute its own, and a cell improved after its turn is queued again, so the distances
/// are exactly the shortest ones in any case; O(cells), with no heap.
void dijkstra(const PaddedGrid& grid, double res, std::uint32_t source, std::vector<double>& dist,
              std::vector<std::uint32_t>& reached) {
  const int w = grid.width;
  const int offset[8] = {1, -1, w, -w, w + 1, w - 1, -w + 1, -w - 1};
  const int across[8] = {0, 0, 0, 0, 1, -1, 1, -1};  // a diagonal's column part
  const double step[2] = {res, res * kSqrt2};
  const std::uint8_t* free = grid.free.data();
  using Entry = std::pair<double, std::uint32_t>;
  std::vector<Entry> bucket[3];
  dist[source] = 0.0;
  reached.push_back(source);
  bucket[0].emplace_back(0.0, source);
  std::size_t open = 1;
  for (std::size_t b = 0; open > 0; ++b) {
    std::vector<Entry>& here = bucket[b % 3];
    open -= here.size();
    for (const auto& [d, i] : here) {
      if (d > dist[i]) continue;  // a stale entry: improved since
      for (int k = 0; k < 8; ++k) {
        const std::uint32_t n = i + static_cast<std::uint32_t>(offset[k]);
        if (!free[n]) continue;
        // No corner cutting: the diagonal's column step and its row step both free.
        if (k >= 4 && !(free[i + static_cast<std::uint32_t>(across[k])] &&
                        free[n - static_cast<std::uint32_t>(across[k])])) {
          continue;
        }
        const double nd = d + step[k >= 4 ? 1 : 0];
        if (!(nd < dist[n])) continue;
        if (dist[n] == std::numeric_limits<double>::infinity()) reached.push_back(n);
        dist[n] = nd;
        const auto at = std::min(std::max(static_cast<std::size_t>(nd / res), b + 1), b + 2);
        bucket[at % 3].emplace_back(nd, n);
        ++open;
      }
    }
    here.clear();
  }
}

/// The largest value of `v` over `cells`, the smallest index on ties.
std::uint32_t argmax(const std::vector<std::uint32_t>& cells, const std::vector<double>& v) {
  std::uint32_t best = cells.front();
  for (std::uint32_t i : cells) {
    if (v[i] > v[best] || (v[i] == v[best] && i < best)) best = i;
  }
  return best;
}

}  // namespace

LandmarkTable::LandmarkTable(const PlanningMap& map, int count) : count_(count) {
  if (count < 1 || count > kMaxLandmarks) {
    throw std::invalid_argument("landmarks: between 1 and " + std::to_string(kMaxLandmarks) +
                                " are supported, got " + std::to_string(count));
  }
  const OccupancyGrid& g = map.grid();
  const PaddedGrid grid(map);
  const auto k = static_cast<std::size_t>(count);
  stride_ = (k + 3) / 4 * 4;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  d_.assign(g.cellCount() * stride_, 0.0f);
  const std::size_t n = grid.free.size();
  std::vector<double> dist(n, kInf), nearest(n, kInf);
  std::vector<std::uint32_t> reached, component;
  std::vector<std::uint8_t> done(n, 0);
  const auto w = static_cast<std::uint32_t>(grid.width);
  const auto cellOf = [&](std::uint32_t i) {
    return Cell{static_cast<int>(i % w) - 1, static_cast<int>(i / w) - 1};
  };
  // Row-major order of the grid is row-major order of the padded space.
  for (std::uint32_t seed = 0; seed < n; ++seed) {
    if (done[seed] || !grid.free[seed]) continue;
    // The component of `seed`, and its cell farthest from it: the first landmark.
    dijkstra(grid, g.resolution(), seed, dist, component);
    std::uint32_t next = argmax(component, dist);
    for (std::uint32_t i : component) {
      done[i] = 1;
      dist[i] = kInf;
    }
    for (std::size_t j = 0; j < k; ++j) {
      cells_.push_back(cellOf(next));
      reached.clear();
      dijkstra(grid, g.resolution(), next, dist, reached);
      for (std::uint32_t i : reached) {
        auto f = static_cast<float>(dist[i]);
        if (static_cast<double>(f) > dist[i]) f = std::nextafter(f, 0.0f);  // round down
        d_[g.index(cellOf(i)) * stride_ + j] = f;
        nearest[i] = std::min(nearest[i], dist[i]);
        dist[i] = kInf;
      }
      next = argmax(component, nearest);
    }
    for (std::uint32_t i : component) nearest[i] = kInf;
    component.clear();
  }
}

}  // namespace ofnav
