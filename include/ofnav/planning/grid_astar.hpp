// Grid A*, with the paper's Safety Distance Matrix (sdm-astar) and key-turning-node extraction
// (improved-astar) as options of the same search engine (paper §III).
//
// The search runs on flat per-cell arrays owned by the planner and reused across queries: no heap
// allocation per node. The open list is a binary heap with lazy deletion; ties on f are broken
// towards larger g (deeper nodes), which expands fewer nodes on open maps.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ofnav/planning/key_turning_nodes.hpp"
#include "ofnav/planning/planner.hpp"
#include "ofnav/planning/planning_map.hpp"
#include "ofnav/planning/safety_distance_matrix.hpp"

namespace ofnav {

enum class Connectivity : std::uint8_t { Four = 4, Eight = 8 };

/// How the SDM penalty a*S(n) enters the search.
enum class SdmMode : std::uint8_t {
  /// Literal eq. (1): F'(n) = G(n) + H(n) + a*S(n). The penalty only reorders the open list;
  /// G stays the geometric path length, so a penalised node is merely expanded later.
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
  /// Accumulated by default: measured in docs/planners.md, only it keeps paths off walls.
  SdmMode mode = SdmMode::Accumulated;

  void validate() const;
};

struct GridAStarOptions {
  Connectivity connectivity = Connectivity::Eight;
  /// Enables the Safety Distance Matrix (sdm-astar).
  std::optional<SdmOptions> sdm;
  /// Enables key-turning-node extraction on the result (improved-astar).
  std::optional<KeyTurningNodeOptions> key_turning_nodes;
  /// Spacing of Path::dense [m].
  double dense_spacing_m = 0.1;

  void validate() const;
};

class GridAStar final : public GlobalPlanner {
 public:
  /// `map` must outlive the planner. Builds the SDM table once here when enabled.
  GridAStar(const PlanningMap& map, GridAStarOptions options, std::string name = "");

  std::string_view name() const override { return name_; }
  PlanResult plan(const PlanRequest& request) override;

  const GridAStarOptions& options() const { return options_; }
  /// The SDM table (empty unless options().sdm is set).
  const SafetyDistanceMatrix& safetyDistanceMatrix() const { return sdm_; }

 private:
  struct HeapEntry {
    double f;
    double g;
    std::uint32_t index;
  };

  const PlanningMap& map_;
  GridAStarOptions options_;
  std::string name_;
  SafetyDistanceMatrix sdm_;
  // Per-cell search state, reused across queries. A cell's g/parent are valid only when its
  // stamp equals the current query's stamp, so nothing is cleared between queries.
  std::vector<double> g_;
  std::vector<std::uint32_t> parent_;
  std::vector<std::uint32_t> seen_stamp_;
  std::vector<std::uint32_t> closed_stamp_;
  std::uint32_t stamp_ = 0;
  std::vector<HeapEntry> open_;
};

}  // namespace ofnav
