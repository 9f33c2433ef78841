// Grid A*, with the paper's Safety Distance Matrix (sdm-astar) and key-turning-node extraction
// (improved-astar) as options of the same search engine (paper §III).
//
// The search runs on flat per-cell arrays owned by the planner and reused across queries: no heap
// allocation per node and no O(cells) reset per query. The open list is an indexed 4-ary heap
// with decrease-key; ties on f are broken towards larger g (deeper nodes), which expands fewer
// nodes on open maps.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "ofnav/common/parameters.hpp"
#include "ofnav/planning/key_turning_nodes.hpp"
#include "ofnav/planning/landmarks.hpp"
#include "ofnav/planning/planner.hpp"
#include "ofnav/planning/planning_map.hpp"
#include "ofnav/planning/safety_distance_matrix.hpp"

namespace ofnav {

enum class Connectivity : std::uint8_t { Four = 4, Eight = 8 };

/// How the SDM penalty a*S(n) enters the search.
enum class SdmMode : std::uint8_t {
  /// Literal eq. (1): F'(n) = G(n) + H(n) + a*S(n), unweighted. The penalty only reorders the
  /// open list; G stays the geometric path length, so a penalised node is merely expanded later.
  Priority,
  /// a*S(n') is added to the cost of every step into n' (as cost-aware planners such as Nav2
  /// Smac do), so G accumulates the penalty and the search trades length against clearance.
  Accumulated,
};

struct SdmOptions {
  /// Safety distance L of eq. (2) [m]. 0.4 m = 2 cells at 0.2 m/cell: a 5 x 5 window, which
  /// flags every cell whose robot disc (r = 0.12 m) would come within the paper's
  /// delta = 0.2 m safe-zone margin of an obstacle (0.12 + 0.2 = 0.32 m, rounded up to cells).
  double safety_distance_m = 0.4;
  /// Weight a of eq. (1) [m of path length per penalised cell].
  double weight = 1.0;
  /// Accumulated by default: measured in docs/experiments/planner_studies.md, only it keeps paths
  /// off walls.
  SdmMode mode = SdmMode::Accumulated;
  /// w in F = G + w*H, in Accumulated mode (plain astar and the literal Priority mode use
  /// w = 1). The penalty makes steps near obstacles cost res + a while H still counts res per
  /// step, so with w = 1 the search degrades towards Dijkstra in clutter (2.4x the expansions
  /// of plain A* on the bundled cluttered map, about 4.5x on a 512 x 512 map at 20 % clutter).
  /// w = 1.5 bounds the penalised cost at 1.5x its optimum; measured in
  /// docs/experiments/planner_studies.md it keeps the clearance gain, and the improved path's
  /// length within 0.7 %, while expanding fewer nodes than plain A* (timings in
  /// docs/experiments/benchmarks.md).
  double heuristic_weight = 1.5;
  /// Landmarks of the ALT heuristic (planning/landmarks.hpp); 0 keeps the octile distance alone.
  /// H becomes the larger of the octile distance and the landmarks' bound, which sees walls: on
  /// maps of millions of cells with rooms or corridors it cuts the nodes expanded many times over,
  /// for a one-off table of 4 bytes a cell per landmark, shared by every planner on the map
  /// (measured in docs/experiments/benchmarks.md, "Large maps"). Paths change with it, since w > 1.
  int landmarks = 0;

  static constexpr ParamChoice<SdmMode> kModes[] = {{"accumulated", SdmMode::Accumulated},
                                                    {"priority", SdmMode::Priority}};
  template <class V>
  void describe(V& v) {
    // 100 m, as in scenario files: a window wider than any map means the same at any size.
    v.number({"safety_distance_m", "m", 0.0, 100.0, "safety distance L of eq. (2)"},
             safety_distance_m);
    v.number({"weight", "m/cell", 0.0, 1e6, "weight a of eq. (1), path length per penalised cell"},
             weight);
    v.choice({"mode", "", 0, 0, "how the penalty enters the search"}, mode,
             std::span<const ParamChoice<SdmMode>>(kModes));
    v.number({"heuristic_weight", "", 1.0, 10.0, "w in F = G + w*H (accumulated mode)"},
             heuristic_weight);
    v.integer({"landmarks", "", 0, 32, "landmarks of the ALT heuristic (0: octile only)"},
              landmarks);
  }
  void validate() const;
};

struct GridAStarOptions {
  Connectivity connectivity = Connectivity::Eight;
  /// Enables the Safety Distance Matrix (sdm-astar).
  std::optional<SdmOptions> sdm;
  /// Enables key-turning-node extraction on the result (improved-astar).
  std::optional<KeyTurningNodeOptions> key_turning_nodes;
  /// Jump point search (jps; Harabor and Grastien, AAAI 2011) in place of expanding every
  /// neighbour: the same optimal octile costs as plain A*, expanding only the jump points. It
  /// needs uniform costs and 8-connectivity, so validate() refuses it with an SDM or with 4.
  bool jump_points = false;
  /// Spacing of Path::dense [m].
  double dense_spacing_m = 0.1;

  void validate() const;
};

class GridAStar final : public GridPlanner {
 public:
  /// `map` must outlive the planner. Builds the SDM table once here when enabled.
  GridAStar(const PlanningMap& map, GridAStarOptions options, std::string name = "");

  std::string_view name() const override { return name_; }

  const GridAStarOptions& options() const { return options_; }
  /// The SDM table (empty unless options().sdm is set).
  const SafetyDistanceMatrix& safetyDistanceMatrix() const { return sdm_; }

 private:
  PlanStatus search(const PlanRequest& request, const Cell& start_cell, const Cell& goal_cell,
                    const PlanDeadline& deadline, PlanResult& result) override;
  // The search runs in a padded index space: the grid surrounded by a one-cell ring of
  // non-traversable cells, so neighbour indices are cur + offset with no bounds checks.
  struct HeapEntry {
    double key;           ///< F' of eq. (1), with ties broken towards larger g (grid_astar.cpp)
    std::uint32_t index;  ///< padded index
    std::uint16_t col;    ///< padded column and row, kept here (in what would be padding) so
    std::uint16_t row;    ///< an expansion needs no division to find them
  };
  /// Per-cell search state in one 16-byte record, so a neighbour test touches one cache line.
  /// `state` is 2*stamp for "open in this query" and 2*stamp + 1 for "closed"; anything smaller
  /// is left over from an earlier query, so nothing is cleared between queries.
  struct NodeState {
    double g;
    std::uint32_t parent;
    std::uint32_t state;
  };
  static_assert(std::is_trivially_copyable_v<NodeState> && std::is_trivially_copyable_v<HeapEntry>);
  enum CellClass : std::uint8_t { kBlocked = 0, kFree = 1, kPenalised = 2 };

  GridAStarOptions options_;
  std::string name_;
  SafetyDistanceMatrix sdm_;
  std::shared_ptr<const LandmarkTable> landmarks_;  ///< when options().sdm->landmarks > 0
  int padded_width_ = 0;
  std::vector<std::uint8_t> cell_class_;  ///< CellClass per padded cell
  std::uint32_t stamp_ = 0;
  /// Per-cell arrays from malloc, calloc or aligned_alloc, never written up front: a large
  /// block is mapped from the kernel's zero pages, so only the cells a search reaches become
  /// resident (a 4 M-cell map would otherwise commit 144 MB per planner before its first
  /// query). The element types are trivial, so the raw storage is their array.
  template <class T>
  struct CellArray {
    std::unique_ptr<T[], void (*)(void*)> p{nullptr, &std::free};
    T* data() const { return p.get(); }
    T& operator[](std::size_t i) const { return p[i]; }
  };
  std::size_t cells_ = 0;       ///< padded cells
  CellArray<NodeState> nodes_;  ///< zeroed (calloc): state 0 is "never seen"
  /// The indexed 4-ary min-heap, 64-byte aligned so that with kHeapPad leading unused entries
  /// the four 16-byte children of every heap node fill exactly one cache line. With
  /// decrease-key a node is in it at most once, so it never grows.
  static constexpr std::size_t kHeapPad = 3;
  CellArray<HeapEntry> open_;
  std::size_t heap_size_ = 0;     ///< entries in open_ past kHeapPad
  CellArray<std::uint32_t> pos_;  ///< heap position of each open node (read only when open)

  void heapSiftUp(std::size_t i, const HeapEntry& e);
  HeapEntry heapPop();
  /// The cell path from the parent chain, its cost, the waypoints and the dense path.
  PlanStatus finishPath(const PlanRequest& request, std::uint32_t start_idx, std::uint32_t goal_idx,
                        PlanResult& result) const;
  /// Jump point search's main loop: fills the parent chain of jump points from start to goal.
  PlanStatus jumpPointSearch(std::uint32_t start_idx, std::uint32_t goal_idx,
                             const PlanLimits& limits, const PlanDeadline& deadline,
                             PlanStats& stats);
  /// The first cell from `from` = (col, row) along (dc, dr) that is the goal or a jump point,
  /// with the steps taken to it in `steps`; 0 (a ring cell, never free) when the ray runs into
  /// a wall first.
  std::uint32_t jump(std::uint32_t from, int col, int row, int dc, int dr, std::uint32_t goal,
                     std::uint32_t& steps) const;
  /// A straight scan 64 cells at a time (block-based jump point search, Harabor and Grastien,
  /// ICAPS 2014) along `line` of `bits` from `pos` in direction `dir` (+1 or -1): the position of
  /// the first cell that is the goal (`goal_pos` on `goal_line`) or has a forced neighbour, or
  /// -1 when a blocked cell comes first.
  int scan(const std::vector<std::uint64_t>& bits, int line, int pos, int dir, int goal_line,
           int goal_pos) const;
  bool isFree(std::uint32_t i) const { return cell_class_[i] != kBlocked; }
  /// Jump point search's free cells as bits: by padded row (bit col + 64 of row r's words) and,
  /// transposed, by padded column, with 64 blocked bits before and after every line.
  std::vector<std::uint64_t> row_bits_, col_bits_;
  std::size_t row_words_ = 0, col_words_ = 0;  ///< words per line
};

}  // namespace ofnav
