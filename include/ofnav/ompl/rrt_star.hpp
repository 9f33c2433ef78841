// `rrt-star`: OMPL's RRT* (Karaman & Frazzoli, "Sampling-based algorithms for optimal motion
// planning", IJRR 2011; ompl::geometric::RRTstar, OMPL 1.5) as a peer baseline of the grid
// planners, in the optional ofnav::ompl adapter (core never links OMPL).
//
// The search space is the map's world rectangle (R^2, the path-length objective). A state is
// valid when it is inside the map and the inflated robot's disc there touches nothing
// (DistanceField::isClear with PlanningMapOptions::inflation_radius_m, the exact test behind the
// grid planners' traversability); a motion is valid when the disc swept along the straight
// segment touches nothing (PlanningMap::segmentFree, the check Theta* and the key-turning-node
// shortcuts use), so every returned segment is free for the inflated robot. A point robot
// (radius 0) is checked with a 1 um disc, so that touching a blocked cell still counts.
//
// Statuses match the grid planners': gridEndpoints() first (InvalidRequest, out of bounds,
// start/goal cell not traversable), then the exact start/goal points themselves (Start/
// GoalOccupied when the disc at the exact point is not clear, which a traversable cell centre
// does not prove). NoPath when the start and goal cells lie in different components of the
// traversable grid (traversableComponents(): exactly when the grid planners exhaust their
// search), without sampling; RRT* cannot prove that no path exists. When the budget ends
// without a path: IterationLimit (the iteration budget) or TimeLimit (the time cap).
//
// Determinism (a project rule: same seed -> same result at any thread count). OMPL draws from
// per-object RNGs that a global seed sequence seeds in construction order, which differs
// between threads. Every plan() builds its own OMPL objects and re-seeds each RNG that drives
// a decision with RNG::setLocalSeed, from independent streams of PlanRequest::seed: the state
// sampler (a RealVectorStateSampler subclass installed through the state space's sampler
// allocator), RRT*'s own RNG (goal bias; a protected member, set in a subclass) and the
// PathSimplifier's (a subclass too). The nearest-neighbour structure (GNAT) picks its pivots
// with an RNG of its own that cannot be seeded, but its queries are exact and sorted by
// distance, so the tree does not depend on them (up to exact distance ties, which continuous
// samples do not produce). The search stops after an iteration budget (deterministic), a cap
// on the thread's CPU time or the request's wall-clock budget, whichever comes first: see
// RrtStarOptions. OMPL's RNG uses the standard library's std::mt19937 and distributions, so a
// seed gives the same path with the same standard library (not necessarily across them, unlike
// ofnav::Rng).
//
// OMPL's log output is silenced (process-wide: ompl::msg::setLogLevel(LOG_NONE), once, when the
// first RrtStar is built or registerPlanners() is called); failures surface as PlanStatus.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "ofnav/planning/planner.hpp"
#include "ofnav/planning/planning_map.hpp"
#include "ofnav/planning/rrt_star_options.hpp"

namespace ofnav::ompl {

class RrtStar final : public GlobalPlanner {
 public:
  /// `map` must outlive the planner. Throws std::invalid_argument for invalid options.
  explicit RrtStar(const PlanningMap& map, RrtStarOptions options = {});
  std::string_view name() const override { return "rrt-star"; }
  /// Builds the OMPL problem afresh on every call, so the result depends only on (map, request,
  /// options) and not on earlier queries.
  PlanResult plan(const PlanRequest& request) override;
  const RrtStarOptions& options() const { return options_; }

 private:
  const PlanningMap& map_;
  RrtStarOptions options_;
  std::vector<std::int32_t> components_;  ///< traversableComponents(map_), for NoPath
};

/// Adds the adapter's planners ("rrt-star") to the planner factory (registerPlanner()).
/// Idempotent and thread-safe (std::call_once); returns the names it registers. Call it
/// explicitly from the program (the CLI's main, the evaluation harness): see
/// planner_factory.hpp for why there is no self-registration.
const std::vector<std::string>& registerPlanners();

}  // namespace ofnav::ompl
