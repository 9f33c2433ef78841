// Theta* (Daniel, Nash, Koenig & Felner, "Theta*: Any-Angle Path Planning on Grids", JAIR 2010;
// Nav2 ships one as nav2_theta_star_planner), a peer baseline for the grid planners.
//
// A* on the 8-connected grid of traversable cells (PlanningMap: the cells whose centre clears
// the inflated robot), where a successor s' of s may take s's parent as its own parent when the
// straight segment between their cell centres is free for the inflated robot
// (PlanningMap::segmentFree with the map's inflation radius). Costs are Euclidean, the heuristic
// the straight-line distance, so paths are any-angle: vertices only where the line of sight
// breaks. Like the grid planners it never cuts a blocked corner on a diagonal step.
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include "ofnav/planning/planner.hpp"
#include "ofnav/planning/planning_map.hpp"

namespace ofnav {

struct ThetaStarOptions {
  double dense_spacing_m = 0.1;  ///< spacing of Path::dense [m]
  void validate() const;
};

class ThetaStar final : public GridPlanner {
 public:
  /// `map` must outlive the planner.
  explicit ThetaStar(const PlanningMap& map, ThetaStarOptions options = {});
  std::string_view name() const override { return "theta-star"; }

 private:
  PlanStatus search(const PlanRequest& request, const Cell& start_cell, const Cell& goal_cell,
                    const PlanDeadline& deadline, PlanResult& result) override;
  bool lineOfSight(std::uint32_t a, std::uint32_t b) const;

  ThetaStarOptions options_;
  // Per-cell search state, reused across queries (stamped, never cleared).
  std::vector<double> g_;
  std::vector<std::uint32_t> parent_;
  std::vector<std::uint32_t> seen_;    ///< == stamp_: g_ and parent_ are from this query
  std::vector<std::uint32_t> closed_;  ///< == stamp_: expanded in this query
  std::uint32_t stamp_ = 0;
};

}  // namespace ofnav
