#include "ofnav/planning/grid_astar.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <new>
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
  if (jump_points && connectivity != Connectivity::Eight) {
    throw std::invalid_argument(
        "connectivity: jps searches 8-connected grids only, got 4 (use astar for 4)");
  }
  if (jump_points && (sdm || key_turning_nodes)) {
    throw std::invalid_argument(
        "jps needs uniform step costs: it cannot take the SDM penalty or the key turning nodes");
  }
}

GridAStar::GridAStar(const PlanningMap& map, GridAStarOptions options, std::string name)
    : GridPlanner(map), options_(std::move(options)), name_(std::move(name)) {
  options_.validate();
  if (name_.empty()) {
    name_ = options_.jump_points         ? "jps"
            : options_.key_turning_nodes ? "improved-astar"
            : options_.sdm               ? "sdm-astar"
                                         : "astar";
  }
  if (options_.sdm)
    sdm_ = SafetyDistanceMatrix(map_.distanceField(), options_.sdm->safety_distance_m);
  if (options_.sdm && options_.sdm->landmarks > 0)
    landmarks_ = map_.landmarks(options_.sdm->landmarks);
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
  if (options_.jump_points) {
    const int pw = padded_width_, ph = grid.height() + 2;
    row_words_ = (static_cast<std::size_t>(pw) + 128 + 63) / 64 + 1;  // + 1: reads past the end
    col_words_ = (static_cast<std::size_t>(ph) + 128 + 63) / 64 + 1;
    row_bits_.assign(row_words_ * ph, 0);
    col_bits_.assign(col_words_ * pw, 0);
    for (int r = 0; r < ph; ++r) {
      for (int c = 0; c < pw; ++c) {
        if (cell_class_[static_cast<std::size_t>(r) * pw + c] == kBlocked) continue;
        const std::size_t rb = static_cast<std::size_t>(c) + 64,
                          cb = static_cast<std::size_t>(r) + 64;
        row_bits_[r * row_words_ + rb / 64] |= std::uint64_t{1} << (rb % 64);
        col_bits_[c * col_words_ + cb / 64] |= std::uint64_t{1} << (cb % 64);
      }
    }
  }
  cells_ = n;
  const auto allocated = [](void* p) {
    if (!p) throw std::bad_alloc();
    return p;
  };
  nodes_.p.reset(static_cast<NodeState*>(allocated(std::calloc(n, sizeof(NodeState)))));
  const std::size_t heap_bytes = ((kHeapPad + n) * sizeof(HeapEntry) + 63) / 64 * 64;
  open_.p.reset(static_cast<HeapEntry*>(allocated(std::aligned_alloc(64, heap_bytes))));
  pos_.p.reset(static_cast<std::uint32_t*>(allocated(std::malloc(n * sizeof(std::uint32_t)))));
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
  // With landmarks, the larger of that and the landmarks' lower bound (SdmOptions::landmarks).
  const LandmarkTable* alt = landmarks_.get();
  const float* goal_landmarks = alt ? alt->distances(grid.index(goal_cell)) : nullptr;
  const int grid_width = grid.width(), grid_height = grid.height();
  auto heuristic = [&](int col, int row) {
    const int dx = std::abs(col - goal_col);
    const int dy = std::abs(row - goal_row);
    double h;
    if (!eight) {
      h = res * (dx + dy);
    } else {
      const int lo = std::min(dx, dy), hi = std::max(dx, dy);
      h = res * (hi + (kSqrt2 - 1.0) * lo);
    }
    if (alt) {
      const auto i =
          static_cast<std::size_t>(row - 1) * grid_width + static_cast<std::size_t>(col - 1);
      h = std::max(h, alt->lowerBound(alt->distances(i), goal_landmarks));
    }
    return h;
  };

  if (stamp_ >= 0x7fffffffu) {  // 2*stamp+1 would overflow: reset the states once
    for (std::size_t i = 0; i < cells_; ++i) nodes_[i].state = 0;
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

  if (options_.jump_points) {
    const PlanStatus status = jumpPointSearch(start_idx, goal_idx, limits, deadline, result.stats);
    if (status != PlanStatus::Success) return status;
    return finishPath(request, start_idx, goal_idx, result);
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
    if (alt) {
      // The neighbours' landmark distances span three rows of the table, a cache miss or two
      // each: ask for all of them before the first is needed (the rows inside the grid only).
      const int first_col = std::max(col - 2, 0), last_col = std::min(col, grid_width - 1);
      for (int r = std::max(row - 2, 0); r <= std::min(row, grid_height - 1); ++r) {
        const std::size_t line = static_cast<std::size_t>(r) * grid_width;
        __builtin_prefetch(alt->distances(line + static_cast<std::size_t>(first_col)));
        __builtin_prefetch(alt->distances(line + static_cast<std::size_t>(last_col)));
      }
    }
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
  return finishPath(request, start_idx, goal_idx, result);
}

PlanStatus GridAStar::finishPath(const PlanRequest& request, std::uint32_t start_idx,
                                 std::uint32_t goal_idx, PlanResult& result) const {
  const OccupancyGrid& grid = map_.grid();
  const auto W = static_cast<std::uint32_t>(padded_width_);
  // Reconstruct the cell path, start to goal. Jump point search's parents are jump points, so
  // the straight or diagonal run between each and its parent is filled in cell by cell.
  std::vector<Cell>& cells = result.path.cells;
  const auto cellOf = [&](std::uint32_t i) {
    return Cell{static_cast<int>(i % W) - 1, static_cast<int>(i / W) - 1};
  };
  for (std::uint32_t i = goal_idx;; i = nodes_[i].parent) {
    const Cell c = cellOf(i);
    if (i == start_idx) {
      cells.push_back(c);
      break;
    }
    const Cell parent = cellOf(nodes_[i].parent);
    const int dc = (parent.col > c.col) - (parent.col < c.col);
    const int dr = (parent.row > c.row) - (parent.row < c.row);
    for (Cell k = c; k.col != parent.col || k.row != parent.row; k.col += dc, k.row += dr) {
      cells.push_back(k);
    }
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

namespace {

/// Bits [bit, bit + 64) of a bit line (bit i of the result is bit + i).
inline std::uint64_t bits64(const std::uint64_t* line, std::size_t bit) {
  const std::size_t q = bit / 64, r = bit % 64;
  return r == 0 ? line[q] : (line[q] >> r) | (line[q + 1] << (64 - r));
}

}  // namespace

int GridAStar::scan(const std::vector<std::uint64_t>& bits, int line, int pos, int dir,
                    int goal_line, int goal_pos) const {
  const std::size_t words = &bits == &row_bits_ ? row_words_ : col_words_;
  const std::uint64_t* here = bits.data() + static_cast<std::size_t>(line) * words;
  const std::uint64_t* above = here + words;  // the padded ring keeps line +- 1 inside
  const std::uint64_t* below = here - words;
  // Cell x (bit x + 64) is an event when it is blocked, is the goal, or has a forced neighbour:
  // a side cell free while the one behind it (x - dir) is blocked.
  if (dir > 0) {
    for (int s = pos + 1;; s += 64) {  // the window [s, s + 64)
      const std::size_t b = static_cast<std::size_t>(s) + 64;
      const std::uint64_t blocked = ~bits64(here, b);
      const std::uint64_t forced =
          (bits64(above, b) & ~bits64(above, b - 1)) | (bits64(below, b) & ~bits64(below, b - 1));
      std::uint64_t events = blocked | forced;
      if (goal_line == line && goal_pos >= s && goal_pos < s + 64) {
        events |= std::uint64_t{1} << (goal_pos - s);
      }
      if (events != 0) {
        const int i = std::countr_zero(events);
        return (blocked >> i) & 1u ? -1 : s + i;
      }
    }
  }
  for (int e = pos - 1;; e -= 64) {  // the window [e - 63, e], nearest first from the top
    const int s = e - 63;
    const std::size_t b = static_cast<std::size_t>(s + 64);
    const std::uint64_t blocked = ~bits64(here, b);
    const std::uint64_t forced =
        (bits64(above, b) & ~bits64(above, b + 1)) | (bits64(below, b) & ~bits64(below, b + 1));
    std::uint64_t events = blocked | forced;
    if (goal_line == line && goal_pos >= s && goal_pos <= e) {
      events |= std::uint64_t{1} << (goal_pos - s);
    }
    if (events != 0) {
      const int i = 63 - std::countl_zero(events);
      return (blocked >> i) & 1u ? -1 : s + i;
    }
  }
}

// Jump point search with the grid planners' move rule: a diagonal step needs both cells it
// passes between free (no corner cutting). Under that rule a diagonal move has no forced
// neighbours, and a straight move along +x reaches (x, y +- 1) optimally only through x when
// (x - 1, y +- 1) is blocked (the diagonal from behind would cut that corner); a diagonal jump
// stops where one of its two straight sub-jumps finds a jump point. Straight scans read 64
// cells a word (GridAStar::scan).
std::uint32_t GridAStar::jump(std::uint32_t from, int col, int row, int dc, int dr,
                              std::uint32_t goal, std::uint32_t& steps) const {
  const auto W = static_cast<std::uint32_t>(padded_width_);
  const int goal_col = static_cast<int>(goal % W), goal_row = static_cast<int>(goal / W);
  const auto at = [&](int c, int r) {
    return static_cast<std::uint32_t>(r) * W + static_cast<std::uint32_t>(c);
  };
  if (dr == 0) {
    const int c = scan(row_bits_, row, col, dc, goal_row, goal_col);
    if (c < 0) return 0;
    steps = static_cast<std::uint32_t>(std::abs(c - col));
    return at(c, row);
  }
  if (dc == 0) {
    const int r = scan(col_bits_, col, row, dr, goal_col, goal_row);
    if (r < 0) return 0;
    steps = static_cast<std::uint32_t>(std::abs(r - row));
    return at(col, r);
  }
  steps = 0;
  std::uint32_t cur = from;
  const std::int64_t across = dc, up = static_cast<std::int64_t>(dr) * W;
  while (true) {
    if (!isFree(static_cast<std::uint32_t>(cur + across)) ||
        !isFree(static_cast<std::uint32_t>(cur + up))) {
      return 0;  // the diagonal would cut a corner
    }
    const auto next = static_cast<std::uint32_t>(cur + across + up);
    if (!isFree(next)) return 0;
    cur = next;
    col += dc;
    row += dr;
    ++steps;
    if (cur == goal) return cur;
    if (scan(row_bits_, row, col, dc, goal_row, goal_col) >= 0 ||
        scan(col_bits_, col, row, dr, goal_col, goal_row) >= 0) {
      return cur;
    }
  }
}

PlanStatus GridAStar::jumpPointSearch(std::uint32_t start_idx, std::uint32_t goal_idx,
                                      const PlanLimits& limits, const PlanDeadline& deadline,
                                      PlanStats& stats) {
  const auto W = static_cast<std::uint32_t>(padded_width_);
  const double res = map_.grid().resolution();
  const double step_cost[2] = {res, res * kSqrt2};
  const double hw = 1.0 + kTieBreak;
  const int goal_col = static_cast<int>(goal_idx % W), goal_row = static_cast<int>(goal_idx / W);
  const auto heuristic = [&](int col, int row) {
    const int dx = std::abs(col - goal_col), dy = std::abs(row - goal_row);
    return res * (std::max(dx, dy) + (kSqrt2 - 1.0) * std::min(dx, dy));
  };
  const std::uint32_t kOpen = 2 * stamp_;
  const std::uint32_t kClosed = kOpen + 1;
  NodeState* nodes = nodes_.data();
  while (heap_size_ > 0) {
    const HeapEntry top = heapPop();
    const std::uint32_t cur = top.index;
    NodeState& current = nodes[cur];
    current.state = kClosed;
    if (cur == goal_idx) return PlanStatus::Success;
    if (stats.expansions >= limits.max_expansions) return PlanStatus::IterationLimit;
    ++stats.expansions;
    if ((stats.expansions & 1023u) == 0 && deadline.passed()) return PlanStatus::TimeLimit;
    const int col = top.col, row = top.row;
    const double g_cur = current.g;
    // The directions to jump in: all eight from the start; otherwise the ones pruning leaves
    // for the move that arrived here (natural and possibly forced neighbours).
    int dirs[8][2];
    int n = 0;
    const auto add = [&](int dc, int dr) {
      dirs[n][0] = dc;
      dirs[n][1] = dr;
      ++n;
    };
    if (cur == start_idx) {
      for (int dr = -1; dr <= 1; ++dr) {
        for (int dc = -1; dc <= 1; ++dc) {
          if (dc != 0 || dr != 0) add(dc, dr);
        }
      }
    } else {
      const int pc = static_cast<int>(current.parent % W),
                pr = static_cast<int>(current.parent / W);
      const int dc = (col > pc) - (col < pc), dr = (row > pr) - (row < pr);
      if (dc != 0 && dr != 0) {
        add(dc, 0);
        add(0, dr);
        add(dc, dr);
      } else if (dr == 0) {
        add(dc, 0);
        add(0, 1);
        add(0, -1);
        add(dc, 1);
        add(dc, -1);
      } else {
        add(0, dr);
        add(1, 0);
        add(-1, 0);
        add(1, dr);
        add(-1, dr);
      }
    }
    for (int k = 0; k < n; ++k) {
      const int dc = dirs[k][0], dr = dirs[k][1];
      std::uint32_t steps;
      const std::uint32_t jp = jump(cur, col, row, dc, dr, goal_idx, steps);
      if (jp == 0) continue;
      NodeState& next = nodes[jp];
      if (next.state == kClosed) continue;
      const double g_new = g_cur + steps * step_cost[dc != 0 && dr != 0 ? 1 : 0];
      const bool is_open = next.state == kOpen;
      if (is_open && g_new >= next.g) continue;
      next = NodeState{g_new, cur, kOpen};
      const int nc = col + dc * static_cast<int>(steps), nr = row + dr * static_cast<int>(steps);
      const HeapEntry entry{g_new + hw * heuristic(nc, nr), jp, static_cast<std::uint16_t>(nc),
                            static_cast<std::uint16_t>(nr)};
      if (is_open) {
        heapSiftUp(pos_[jp], entry);
      } else {
        heapSiftUp(heap_size_++, entry);
        ++stats.generated;
      }
    }
  }
  return PlanStatus::NoPath;
}

}  // namespace ofnav
