#include "ofnav/planning/grid_astar.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "ofnav/common/validation.hpp"
#include "ofnav/planning/path_utils.hpp"

namespace ofnav {

std::string_view toString(PlanStatus status) {
  switch (status) {
    case PlanStatus::Success:
      return "Success";
    case PlanStatus::InvalidRequest:
      return "InvalidRequest";
    case PlanStatus::StartOutOfBounds:
      return "StartOutOfBounds";
    case PlanStatus::GoalOutOfBounds:
      return "GoalOutOfBounds";
    case PlanStatus::StartOccupied:
      return "StartOccupied";
    case PlanStatus::GoalOccupied:
      return "GoalOccupied";
    case PlanStatus::NoPath:
      return "NoPath";
    case PlanStatus::IterationLimit:
      return "IterationLimit";
    case PlanStatus::TimeLimit:
      return "TimeLimit";
  }
  return "Unknown";
}

void SdmOptions::validate() const {
  validateTable(*this, "sdm");
}

void GridAStarOptions::validate() const {
  if (sdm) sdm->validate();
  if (key_turning_nodes) key_turning_nodes->validate();
  // [1 mm, 100 m], as in scenario files: finer spacings only multiply points (1e-8 m asked for
  // billions of them).
  requireInRange(dense_spacing_m, 1e-3, 100.0, "", "dense_spacing_m");
}

GridAStar::GridAStar(const PlanningMap& map, GridAStarOptions options, std::string name)
    : GridPlanner(map), options_(std::move(options)), name_(std::move(name)) {
  options_.validate();
  if (name_.empty()) {
    name_ = options_.key_turning_nodes ? "improved-astar" : options_.sdm ? "sdm-astar" : "astar";
  }
  if (options_.sdm)
    sdm_ = SafetyDistanceMatrix(map_.distanceField(), options_.sdm->safety_distance_m);
  const OccupancyGrid& grid = map_.grid();
  padded_width_ = grid.width() + 2;
  const std::size_t n = static_cast<std::size_t>(padded_width_) * (grid.height() + 2);
  if (n >= (std::size_t{1} << 31) || padded_width_ > 0xffff || grid.height() + 2 > 0xffff) {
    throw std::invalid_argument(
        "GridAStar: maps of 2^31 cells or more, or more than 65533 cells on a side, are not "
        "supported");
  }
  cell_class_.assign(n, kBlocked);
  for (int r = 0; r < grid.height(); ++r) {
    for (int c = 0; c < grid.width(); ++c) {
      const std::size_t i = grid.index({c, r});
      if (!map_.traversable(i)) continue;
      const bool penalised = options_.sdm && sdm_.at(i) != 0;
      cell_class_[static_cast<std::size_t>(r + 1) * padded_width_ + (c + 1)] =
          penalised ? kPenalised : kFree;
    }
  }
  nodes_.assign(n, NodeState{0.0, 0, 0});
  // With decrease-key a node is in the heap at most once, so this never grows.
  open_.resize(kHeapPad + n);
  pos_.assign(n, 0);
}

namespace {

constexpr double kSqrt2 = 1.41421356237309504880;

// Ties on f are broken towards smaller h (larger g) by ordering the open list on
// g + (1 + kTieBreak) * h, which keeps the heap's key a single double (one comparison per child)
// instead of an (f, h) pair. This is exact, not approximately optimal: an 8-connected grid path
// costs res * (n + m*sqrt(2)) for integers n, m, and two different such costs C < C' up to
// N cells differ by at least res / (3N) (|p - q*sqrt(2)| >= 1/(3q)), while the weighting can
// only prefer a path whose cost is within kTieBreak * C of the optimum. With kTieBreak = 1e-10
// that admits no other cost for paths shorter than about 1 / (2 sqrt(1e-10)) = 50,000 cells
// (C <= N*sqrt(2) and the gap >= 1/(2*sqrt(2)*N), so eps*N*sqrt(2) < 1/(2*sqrt(2)*N)); 4-connected
// costs are multiples of res and exact up to 10^10 cells. The test suite checks the costs against
// an independent Dijkstra, and `ofnav plan --scen` against Moving AI's optimal lengths.
constexpr double kTieBreak = 1e-10;

template <class Entry>
inline bool heapLess(const Entry& a, const Entry& b) {
  return a.key < b.key;
}

}  // namespace

// The open list is an indexed 4-ary min-heap with decrease-key: each open node is in it once
// (no stale duplicates to pop), and pos_[node] tracks where. Four children share a cache line,
// so a level of sift-down costs about one miss.
void GridAStar::heapSiftUp(std::size_t i, const HeapEntry& e) {
  HeapEntry* v = open_.data() + kHeapPad;
  std::uint32_t* pos = pos_.data();
  while (i > 0) {
    const std::size_t parent = (i - 1) / 4;
    if (!heapLess(e, v[parent])) break;
    v[i] = v[parent];
    pos[v[i].index] = static_cast<std::uint32_t>(i);
    i = parent;
  }
  v[i] = e;
  pos[e.index] = static_cast<std::uint32_t>(i);
}

GridAStar::HeapEntry GridAStar::heapPop() {
  HeapEntry* v = open_.data() + kHeapPad;
  const HeapEntry top = v[0];
  const std::size_t n = --heap_size_;
  const HeapEntry last = v[n];
  if (n == 0) return top;
  std::uint32_t* pos = pos_.data();
  // Floyd's bottom-up deletion: move the smallest child into the hole down to a leaf (3
  // comparisons per level of a full 4-ary node, no comparison with `last`), then sift `last` up
  // from there; it rarely moves, because it came from the bottom.
  std::size_t i = 0;
  while (true) {
    const std::size_t first = 4 * i + 1;
    std::size_t best;
    if (first + 4 <= n) {
      // Branch-free minimum of four: which child wins is unpredictable, so arithmetic on the
      // comparison results beats a branch (a misprediction per comparison otherwise).
      const double k0 = v[first].key, k1 = v[first + 1].key;
      const double k2 = v[first + 2].key, k3 = v[first + 3].key;
      const std::size_t b01 = first + static_cast<std::size_t>(k1 < k0);
      const std::size_t b23 = first + 2 + static_cast<std::size_t>(k3 < k2);
      const double m01 = k1 < k0 ? k1 : k0;
      const double m23 = k3 < k2 ? k3 : k2;
      best = b01 + static_cast<std::size_t>(m23 < m01) * (b23 - b01);
    } else if (first < n) {
      best = first;
      for (std::size_t c = first + 1; c < n; ++c) {
        if (heapLess(v[c], v[best])) best = c;
      }
    } else {
      break;
    }
    v[i] = v[best];
    pos[v[i].index] = static_cast<std::uint32_t>(i);
    i = best;
  }
  heapSiftUp(i, last);
  return top;
}

PlanStatus GridAStar::search(const PlanRequest& request, const Cell& start_cell,
                             const Cell& goal_cell, const PlanDeadline& deadline,
                             PlanResult& result) {
  const OccupancyGrid& grid = map_.grid();
  const auto& limits = request.limits;

  const int W = padded_width_;
  const double res = grid.resolution();
  const bool eight = options_.connectivity == Connectivity::Eight;
  const bool use_sdm = options_.sdm.has_value();
  const bool accumulate = use_sdm && options_.sdm->mode == SdmMode::Accumulated;
  const double sdm_weight = use_sdm ? options_.sdm->weight : 0.0;
  // a*S(n) of eq. (1), by cell class: in accumulated mode it goes into G, else only into F'.
  const double g_penalty[3] = {0.0, 0.0, accumulate ? sdm_weight : 0.0};
  const double f_penalty[3] = {0.0, 0.0, accumulate ? 0.0 : sdm_weight};
  // Plain A* orders on exact F (plus the tie-break); accumulated SDM weights H (SdmOptions);
  // priority mode is the literal eq. (1), unweighted.
  const double hw = (1.0 + kTieBreak) * (accumulate ? options_.sdm->heuristic_weight : 1.0);
  const int goal_col = goal_cell.col + 1;  // padded coordinates
  const int goal_row = goal_cell.row + 1;

  // Octile distance for 8-connectivity, Manhattan for 4: both exact on an empty grid, hence
  // admissible and consistent.
  auto heuristic = [&](int col, int row) {
    const int dx = std::abs(col - goal_col);
    const int dy = std::abs(row - goal_row);
    if (!eight) return res * (dx + dy);
    const int lo = std::min(dx, dy), hi = std::max(dx, dy);
    return res * (hi + (kSqrt2 - 1.0) * lo);
  };

  if (stamp_ >= 0x7fffffffu) {  // 2*stamp+1 would overflow: reset the states once
    for (auto& node : nodes_) node.state = 0;
    stamp_ = 0;
  }
  ++stamp_;
  const std::uint32_t kOpen = 2 * stamp_;
  const std::uint32_t kClosed = kOpen + 1;
  heap_size_ = 0;
  auto padded = [&](Cell c) { return static_cast<std::uint32_t>((c.row + 1) * W + (c.col + 1)); };
  const std::uint32_t start_idx = padded(start_cell);
  const std::uint32_t goal_idx = padded(goal_cell);
  nodes_[start_idx] = NodeState{0.0, start_idx, kOpen};
  {
    const double h0 = heuristic(start_cell.col + 1, start_cell.row + 1);
    heap_size_ = 1;
    heapSiftUp(0, HeapEntry{hw * h0 + f_penalty[cell_class_[start_idx]], start_idx,
                            static_cast<std::uint16_t>(start_cell.col + 1),
                            static_cast<std::uint16_t>(start_cell.row + 1)});
  }

  // Neighbours: 4 orthogonal first, then 4 diagonal.
  static constexpr int kDc[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static constexpr int kDr[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  int offset[8];
  for (int k = 0; k < 8; ++k) offset[k] = kDr[k] * W + kDc[k];
  const int neighbours = eight ? 8 : 4;
  const double step_cost[2] = {res, res * kSqrt2};
  // Budgets beyond a year are "no budget": converting them to clock ticks would overflow.
  const std::uint8_t* cls = cell_class_.data();
  NodeState* nodes = nodes_.data();

  bool found = false;
  while (heap_size_ > 0) {
    const HeapEntry top = heapPop();
    const std::uint32_t cur = top.index;
    NodeState& current = nodes[cur];
    // With a consistent heuristic (and S(n) fixed per node) a popped node's g is final.
    current.state = kClosed;
    if (cur == goal_idx) {
      found = true;
      break;
    }
    if (result.stats.expansions >= limits.max_expansions) return PlanStatus::IterationLimit;
    ++result.stats.expansions;
    if ((result.stats.expansions & 1023u) == 0 && deadline.passed()) {
      return PlanStatus::TimeLimit;
    }
    const int col = top.col;
    const int row = top.row;
    const double g_cur = current.g;
    for (int k = 0; k < neighbours; ++k) {
      const std::uint32_t nidx = cur + offset[k];
      const std::uint8_t c = cls[nidx];
      if (c == kBlocked) continue;
      // No corner cutting: a diagonal (dc, dr) needs the cells (dc, 0) and (0, dr) traversable.
      if (k >= 4 && (cls[cur + kDc[k]] == kBlocked || cls[cur + offset[k] - kDc[k]] == kBlocked)) {
        continue;
      }
      NodeState& next = nodes[nidx];
      if (next.state == kClosed) continue;
      const double g_new = g_cur + step_cost[k >= 4 ? 1 : 0] + g_penalty[c];
      const bool is_open = next.state == kOpen;
      if (is_open && g_new >= next.g) continue;
      next = NodeState{g_new, cur, kOpen};
      const int nc = col + kDc[k];
      const int nr = row + kDr[k];
      // Eq. (1): F'(n) = G(n) + H(n) + a*S(n); in accumulated mode a*S is already inside G.
      const HeapEntry entry{g_new + hw * heuristic(nc, nr) + f_penalty[c], nidx,
                            static_cast<std::uint16_t>(nc), static_cast<std::uint16_t>(nr)};
      if (is_open) {
        heapSiftUp(pos_[nidx], entry);  // decrease-key
      } else {
        heapSiftUp(heap_size_++, entry);
        ++result.stats.generated;
      }
    }
  }
  if (!found) return PlanStatus::NoPath;

  // Reconstruct the cell path, start to goal.
  std::vector<Cell>& cells = result.path.cells;
  for (std::uint32_t i = goal_idx;; i = nodes_[i].parent) {
    cells.push_back(Cell{static_cast<int>(i % static_cast<std::uint32_t>(W)) - 1,
                         static_cast<int>(i / static_cast<std::uint32_t>(W)) - 1});
    if (i == start_idx) break;
  }
  std::reverse(cells.begin(), cells.end());
  result.stats.search_cost = nodes_[goal_idx].g;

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
  return PlanStatus::Success;
}

}  // namespace ofnav
