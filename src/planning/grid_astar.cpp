#include "ofnav/planning/grid_astar.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "ofnav/planning/path_utils.hpp"

namespace ofnav {

std::string_view toString(PlanStatus status) {
  switch (status) {
    case PlanStatus::Success: return "Success";
    case PlanStatus::InvalidRequest: return "InvalidRequest";
    case PlanStatus::StartOutOfBounds: return "StartOutOfBounds";
    case PlanStatus::GoalOutOfBounds: return "GoalOutOfBounds";
    case PlanStatus::StartOccupied: return "StartOccupied";
    case PlanStatus::GoalOccupied: return "GoalOccupied";
    case PlanStatus::NoPath: return "NoPath";
    case PlanStatus::IterationLimit: return "IterationLimit";
    case PlanStatus::TimeLimit: return "TimeLimit";
  }
  return "Unknown";
}

void SdmOptions::validate() const {
  if (!(std::isfinite(safety_distance_m) && safety_distance_m >= 0.0)) {
    throw std::invalid_argument("sdm.safety_distance_m must be finite and >= 0, got " +
                                std::to_string(safety_distance_m));
  }
  if (!(std::isfinite(weight) && weight >= 0.0)) {
    throw std::invalid_argument("sdm.weight must be finite and >= 0, got " + std::to_string(weight));
  }
}

void GridAStarOptions::validate() const {
  if (sdm) sdm->validate();
  if (key_turning_nodes) key_turning_nodes->validate();
  if (!(std::isfinite(dense_spacing_m) && dense_spacing_m > 0.0)) {
    throw std::invalid_argument("dense_spacing_m must be positive and finite, got " +
                                std::to_string(dense_spacing_m));
  }
}

GridAStar::GridAStar(const PlanningMap& map, GridAStarOptions options, std::string name)
    : map_(map), options_(std::move(options)), name_(std::move(name)) {
  options_.validate();
  if (name_.empty()) {
    name_ = options_.key_turning_nodes ? "improved-astar" : options_.sdm ? "sdm-astar" : "astar";
  }
  if (options_.sdm) sdm_ = SafetyDistanceMatrix(map_.distanceField(), options_.sdm->safety_distance_m);
  const std::size_t n = map_.grid().cellCount();
  if (n >= std::numeric_limits<std::uint32_t>::max()) {
    throw std::invalid_argument("GridAStar: maps of 2^32 cells or more are not supported");
  }
  g_.resize(n);
  parent_.resize(n);
  seen_stamp_.assign(n, 0);
  closed_stamp_.assign(n, 0);
}

namespace {

constexpr double kSqrt2 = 1.41421356237309504880;

struct HeapOrder {
  // std::push_heap builds a max-heap; "less" here means "worse": larger f, then smaller g.
  template <class E>
  bool operator()(const E& a, const E& b) const {
    if (a.f != b.f) return a.f > b.f;
    return a.g < b.g;
  }
};

}  // namespace

PlanResult GridAStar::plan(const PlanRequest& request) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  PlanResult result;
  auto finish = [&](PlanStatus s) -> PlanResult {
    result.status = s;
    result.stats.time_s = std::chrono::duration<double>(Clock::now() - t0).count();
    return result;
  };

  const OccupancyGrid& grid = map_.grid();
  const auto& limits = request.limits;
  if (!(std::isfinite(request.start.x()) && std::isfinite(request.start.y()) &&
        std::isfinite(request.goal.x()) && std::isfinite(request.goal.y())) ||
      !(limits.max_time_s > 0.0)) {  // NaN, zero or negative budgets are requests, not timeouts
    return finish(PlanStatus::InvalidRequest);
  }
  const auto start_cell = grid.worldToCell(request.start);
  if (!start_cell) return finish(PlanStatus::StartOutOfBounds);
  const auto goal_cell = grid.worldToCell(request.goal);
  if (!goal_cell) return finish(PlanStatus::GoalOutOfBounds);
  if (!map_.traversable(*start_cell)) return finish(PlanStatus::StartOccupied);
  if (!map_.traversable(*goal_cell)) return finish(PlanStatus::GoalOccupied);

  const int w = grid.width();
  const int h = grid.height();
  const double res = grid.resolution();
  const bool eight = options_.connectivity == Connectivity::Eight;
  const bool use_sdm = options_.sdm.has_value();
  const bool accumulate = use_sdm && options_.sdm->mode == SdmMode::Accumulated;
  const double sdm_weight = use_sdm ? options_.sdm->weight : 0.0;
  const auto& traversable = map_.traversableMask();
  const int goal_col = goal_cell->col;
  const int goal_row = goal_cell->row;

  // Octile distance for 8-connectivity, Manhattan for 4: both exact on an empty grid, hence
  // admissible and consistent.
  auto heuristic = [&](int col, int row) {
    const int dx = std::abs(col - goal_col);
    const int dy = std::abs(row - goal_row);
    if (!eight) return res * (dx + dy);
    const int lo = std::min(dx, dy), hi = std::max(dx, dy);
    return res * (hi + (kSqrt2 - 1.0) * lo);
  };
  auto penalty = [&](std::uint32_t idx) { return use_sdm ? sdm_weight * sdm_.at(idx) : 0.0; };

  if (++stamp_ == 0) {  // wrapped after 2^32 queries: reset the stamps once
    std::fill(seen_stamp_.begin(), seen_stamp_.end(), 0);
    std::fill(closed_stamp_.begin(), closed_stamp_.end(), 0);
    stamp_ = 1;
  }
  open_.clear();
  const auto start_idx = static_cast<std::uint32_t>(grid.index(*start_cell));
  const auto goal_idx = static_cast<std::uint32_t>(grid.index(*goal_cell));
  g_[start_idx] = 0.0;
  parent_[start_idx] = start_idx;
  seen_stamp_[start_idx] = stamp_;
  {
    const double f0 = heuristic(start_cell->col, start_cell->row) +
                      (accumulate ? 0.0 : penalty(start_idx));
    open_.push_back({f0, 0.0, start_idx});
  }

  // Neighbour offsets: 4 orthogonal first, then 4 diagonal.
  static constexpr int kDc[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static constexpr int kDr[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  const int neighbours = eight ? 8 : 4;
  const double step_cost[2] = {res, res * kSqrt2};
  const bool timed = std::isfinite(limits.max_time_s);
  const auto deadline = t0 + std::chrono::duration_cast<Clock::duration>(
                                 std::chrono::duration<double>(timed ? limits.max_time_s : 0.0));

  bool found = false;
  while (!open_.empty()) {
    std::pop_heap(open_.begin(), open_.end(), HeapOrder{});
    const HeapEntry top = open_.back();
    open_.pop_back();
    const std::uint32_t cur = top.index;
    if (closed_stamp_[cur] == stamp_) continue;  // stale duplicate (lazy deletion)
    if (top.g > g_[cur]) continue;
    closed_stamp_[cur] = stamp_;
    if (cur == goal_idx) {
      found = true;
      break;
    }
    if (result.stats.expansions >= limits.max_expansions) return finish(PlanStatus::IterationLimit);
    ++result.stats.expansions;
    if (timed && (result.stats.expansions & 1023u) == 0 && Clock::now() > deadline) {
      return finish(PlanStatus::TimeLimit);
    }
    const int col = static_cast<int>(cur % static_cast<std::uint32_t>(w));
    const int row = static_cast<int>(cur / static_cast<std::uint32_t>(w));
    const double g_cur = g_[cur];
    for (int k = 0; k < neighbours; ++k) {
      const int nc = col + kDc[k];
      const int nr = row + kDr[k];
      if (nc < 0 || nr < 0 || nc >= w || nr >= h) continue;
      const auto nidx = static_cast<std::uint32_t>(nr * w + nc);
      if (!traversable[nidx]) continue;
      if (k >= 4) {
        // No corner cutting: a diagonal move needs both orthogonal neighbours traversable.
        if (!traversable[static_cast<std::uint32_t>(row * w + nc)] ||
            !traversable[static_cast<std::uint32_t>(nr * w + col)]) {
          continue;
        }
      }
      if (closed_stamp_[nidx] == stamp_) continue;
      double g_new = g_cur + step_cost[k >= 4 ? 1 : 0];
      if (accumulate) g_new += penalty(nidx);
      if (seen_stamp_[nidx] == stamp_ && g_new >= g_[nidx]) continue;
      seen_stamp_[nidx] = stamp_;
      g_[nidx] = g_new;
      parent_[nidx] = cur;
      // Eq. (1): F'(n) = G(n) + H(n) + a*S(n); in accumulated mode a*S is already inside G.
      const double f = g_new + heuristic(nc, nr) + (accumulate ? 0.0 : penalty(nidx));
      open_.push_back({f, g_new, nidx});
      std::push_heap(open_.begin(), open_.end(), HeapOrder{});
      ++result.stats.generated;
    }
  }
  if (!found) return finish(PlanStatus::NoPath);

  // Reconstruct the cell path, start to goal.
  std::vector<Cell>& cells = result.path.cells;
  for (std::uint32_t i = goal_idx;; i = parent_[i]) {
    cells.push_back(grid.cellAt(i));
    if (i == start_idx) break;
  }
  std::reverse(cells.begin(), cells.end());
  result.stats.search_cost = g_[goal_idx];

  // Waypoints: the cell centres, with the exact request endpoints in place of the first and last.
  std::vector<Vec2> points;
  if (options_.key_turning_nodes) {
    const auto kept = removeCollinear(cells);  // area method, exact on cells
    points.reserve(kept.size());
    for (std::size_t i : kept) points.push_back(grid.cellCenter(cells[i]));
  } else {
    points.reserve(cells.size());
    for (const Cell& c : cells) points.push_back(grid.cellCenter(c));
  }
  if (points.size() == 1) points.push_back(points.front());
  points.front() = request.start;
  points.back() = request.goal;
  if (options_.key_turning_nodes) {
    points = extractKeyTurningNodes(points, map_, *options_.key_turning_nodes);
  }
  result.path.waypoints = std::move(points);
  result.path.dense = densify(result.path.waypoints, options_.dense_spacing_m);
  return finish(PlanStatus::Success);
}

}  // namespace ofnav
