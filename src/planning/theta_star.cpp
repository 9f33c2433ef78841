#include "ofnav/planning/theta_star.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <queue>
#include <stdexcept>

#include "ofnav/common/validation.hpp"
#include "ofnav/planning/path_utils.hpp"

namespace ofnav {

void ThetaStarOptions::validate() const {
  requireInRange(dense_spacing_m, 1e-3, 100.0, "theta-star", "dense_spacing_m");
}

ThetaStar::ThetaStar(const PlanningMap& map, ThetaStarOptions options)
    : GridPlanner(map), options_(options) {
  options_.validate();
  const std::size_t n = map_.grid().cellCount();
  g_.assign(n, 0.0);
  parent_.assign(n, 0);
  seen_.assign(n, 0);
  closed_.assign(n, 0);
}

bool ThetaStar::lineOfSight(std::uint32_t a, std::uint32_t b) const {
  const OccupancyGrid& grid = map_.grid();
  const int w = grid.width();
  const Vec2 pa = grid.cellCenter({static_cast<int>(a % w), static_cast<int>(a / w)});
  const Vec2 pb = grid.cellCenter({static_cast<int>(b % w), static_cast<int>(b / w)});
  return map_.segmentFree(pa, pb, map_.options().inflation_radius_m);
}

PlanStatus ThetaStar::search(const PlanRequest& request, const Cell& start_cell,
                             const Cell& goal_cell, const PlanDeadline& deadline,
                             PlanResult& result) {
  const OccupancyGrid& grid = map_.grid();
  const PlanLimits& limits = request.limits;

  if (stamp_ == 0xffffffffu) {
    std::fill(seen_.begin(), seen_.end(), 0u);
    std::fill(closed_.begin(), closed_.end(), 0u);
    stamp_ = 0;
  }
  ++stamp_;
  const int w = grid.width(), h = grid.height();
  const double res = grid.resolution();
  const auto index = [&](Cell c) { return static_cast<std::uint32_t>(c.row * w + c.col); };
  const std::uint32_t start = index(start_cell), goal = index(goal_cell);
  const auto heuristic = [&](std::uint32_t i) {
    const double dx = static_cast<double>(static_cast<int>(i % w) - goal_cell.col);
    const double dy = static_cast<double>(static_cast<int>(i / w) - goal_cell.row);
    return res * std::sqrt(dx * dx + dy * dy);
  };
  const auto distance = [&](std::uint32_t a, std::uint32_t b) {
    const double dx = static_cast<double>(static_cast<int>(a % w) - static_cast<int>(b % w));
    const double dy = static_cast<double>(static_cast<int>(a / w) - static_cast<int>(b / w));
    return res * std::sqrt(dx * dx + dy * dy);
  };
  // (f, -g, index): ties on f go to the larger g, then the smaller index (deterministic).
  struct Entry {
    double f, g;
    std::uint32_t index;
    bool operator>(const Entry& o) const {
      if (f != o.f) return f > o.f;
      if (g != o.g) return g < o.g;
      return index > o.index;
    }
  };
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  g_[start] = 0.0;
  parent_[start] = start;
  seen_[start] = stamp_;
  open.push({heuristic(start), 0.0, start});
  ++result.stats.generated;
  static constexpr int kDc[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static constexpr int kDr[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  bool found = false;
  while (!open.empty()) {
    const Entry top = open.top();
    open.pop();
    const std::uint32_t cur = top.index;
    if (closed_[cur] == stamp_ || top.g != g_[cur]) continue;  // stale entry
    closed_[cur] = stamp_;
    if (cur == goal) {
      found = true;
      break;
    }
    if (result.stats.expansions >= limits.max_expansions) return PlanStatus::IterationLimit;
    ++result.stats.expansions;
    if ((result.stats.expansions & 1023u) == 0 && deadline.passed()) {
      return PlanStatus::TimeLimit;
    }
    const int col = static_cast<int>(cur % w), row = static_cast<int>(cur / w);
    const std::uint32_t par = parent_[cur];
    for (int k = 0; k < 8; ++k) {
      const int nc = col + kDc[k], nr = row + kDr[k];
      if (nc < 0 || nr < 0 || nc >= w || nr >= h) continue;
      if (!map_.traversable(Cell{nc, nr})) continue;
      if (k >= 4 && (!map_.traversable(Cell{col + kDc[k], row}) ||
                     !map_.traversable(Cell{col, row + kDr[k]}))) {
        continue;
      }
      const std::uint32_t next = static_cast<std::uint32_t>(nr * w + nc);
      if (closed_[next] == stamp_) continue;
      // Path 2 (the any-angle step): straight from cur's parent when it can see next.
      std::uint32_t via = cur;
      double g_new = g_[cur] + distance(cur, next);
      if (par != cur && lineOfSight(par, next)) {
        via = par;
        g_new = g_[par] + distance(par, next);
      }
      if (seen_[next] == stamp_ && g_new >= g_[next]) continue;
      seen_[next] = stamp_;
      g_[next] = g_new;
      parent_[next] = via;
      open.push({g_new + heuristic(next), g_new, next});
      ++result.stats.generated;
    }
  }
  if (!found) return PlanStatus::NoPath;
  std::vector<std::uint32_t> chain;
  for (std::uint32_t i = goal;; i = parent_[i]) {
    chain.push_back(i);
    if (i == start) break;
  }
  std::reverse(chain.begin(), chain.end());
  std::vector<Vec2> points;
  points.reserve(chain.size() + 1);
  for (std::uint32_t i : chain) {
    points.push_back(grid.cellCenter({static_cast<int>(i % w), static_cast<int>(i / w)}));
  }
  if (points.size() == 1) points.push_back(points.front());
  points.front() = request.start;
  points.back() = request.goal;
  result.stats.search_cost = g_[goal];
  result.path.waypoints = points;
  result.path.dense = densify(points, options_.dense_spacing_m);
  return PlanStatus::Success;
}

}  // namespace ofnav
