// Key-turning-node extraction of Zhai et al. (2024), paper §III-2.
//
// 1. The area method: drop every node whose triangle with its two neighbours has zero area
//    (collinear nodes), computed exactly on integer cell coordinates.
// 2. For each remaining turning node P_k, test the straight segment P_{k-1} -> P_{k+1} against
//    obstacles inflated by robot_radius + margin. If the segment is free P_k is redundant and is
//    removed; otherwise it is a key turning node and stays.
// 3. Repeat step 2 until a full pass removes nothing.
#pragma once

#include <vector>

#include "ofnav/common/parameters.hpp"
#include "ofnav/geometry/types.hpp"

namespace ofnav {

class PlanningMap;

struct KeyTurningNodeOptions {
  /// Robot radius r_r [m] (paper §VIII: 0.12 m). Set from the robot, so not in the table.
  double robot_radius_m = 0.12;
  /// Extra clearance required of shortcut segments [m]. Default: the paper's safe-zone margin
  /// delta = 0.2 m, so a shortcut keeps r_r + delta = 0.32 m from walls (exactly: see
  /// PlanningMap::segmentFree). Measured in docs/experiments/planner_studies.md: with 0.05 m
  /// the shortcuts cut corners closer than plain A* does; with 0.2 m the improved path keeps
  /// more clearance than plain A* on every bundled map, for 0.5-3 more waypoints.
  double margin_m = 0.2;
  /// Sample spacing of the segment check [m]; 0 uses resolution / 4.
  double sample_step_m = 0.0;

  /// The table of a scenario's `planner.key_turning_nodes` block.
  template <class V>
  void describe(V& v) {
    v.number({"margin_m", "m", 0.0, 100.0,
              "clearance beyond the robot radius required of shortcut segments"},
             margin_m);
    v.number({"sample_step_m", "m", 0.0, 100.0,
              "sample spacing of the segment check; 0: resolution / 4"},
             sample_step_m);
  }
  /// Throws std::invalid_argument naming the field, the value and the allowed range.
  void validate() const;
};

/// Step 1 alone: indices of the cells that are not collinear with their neighbours (the first
/// and last are always kept).
std::vector<std::size_t> removeCollinear(const std::vector<Cell>& cells);

/// Steps 2-3 on a polyline of world points (endpoints always kept). Every segment of the
/// result that replaced a removed node is free for the inflated robot.
std::vector<Vec2> extractKeyTurningNodes(const std::vector<Vec2>& points, const PlanningMap& map,
                                         const KeyTurningNodeOptions& options);

}  // namespace ofnav
