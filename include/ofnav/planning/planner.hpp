// The one global-planner interface: a request in, a typed result out.
//
// Every planner (astar, sdm-astar, improved-astar, theta-star, and rrt-star from the optional
// OMPL adapter, include/ofnav/ompl/rrt_star.hpp) implements
// GlobalPlanner::plan(). Failures are a PlanStatus, never a bool; statistics travel with the path.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string_view>
#include <vector>

#include "ofnav/common/parameters.hpp"
#include "ofnav/geometry/types.hpp"

namespace ofnav {

enum class PlanStatus {
  Success,
  InvalidRequest,  ///< NaN/inf coordinates, or a time budget that is not > 0 (NaN, 0, < 0)
  StartOutOfBounds,
  GoalOutOfBounds,
  StartOccupied,  ///< start cell blocked, or closer to an obstacle than the inflation radius
  GoalOccupied,
  NoPath,          ///< the search space was exhausted
  IterationLimit,  ///< PlanLimits::max_expansions (or the sampling planner's iteration budget)
                   ///< was reached without a path
  TimeLimit,       ///< PlanLimits::max_time_s (or the sampling planner's time cap) was reached
                   ///< without a path
};

std::string_view toString(PlanStatus status);

/// Bounds on one plan() call. Every planner honours both.
struct PlanLimits {
  std::size_t max_expansions = 50'000'000;  ///< node expansions (A*) or iterations (sampling)
  double max_time_s = 10.0;  ///< wall-clock budget [s], > 0; +inf (or more than a year) for none

  template <class V>
  void describe(V& v) {
    v.number({"max_time_s", "s", 1e-6, std::numeric_limits<double>::infinity(),
              "wall-clock planning budget (.inf: none)"},
             max_time_s);
    v.integer({"max_expansions", "", 1.0, 1125899906842624.0 /* 2^50 */,
               "node expansions (A*) or iterations (sampling)"},
              max_expansions);
  }
};

struct PlanRequest {
  Vec2 start{0.0, 0.0};  ///< world [m]
  Vec2 goal{0.0, 0.0};   ///< world [m]
  PlanLimits limits{};
  /// Seeds the randomised planners (rrt-star): the same (map, request, seed) gives the same
  /// path, on any thread. The grid planners ignore it. The harness passes a stream of the run
  /// seed (Scenario::instantiate, EpisodeConfig::plan_seed).
  std::uint64_t seed = 0;
};

struct PlanStats {
  std::size_t expansions = 0;  ///< nodes taken off the open list and expanded; sampling:
                               ///< iterations
  std::size_t generated = 0;   ///< successors pushed onto the open list; sampling: tree vertices
  double time_s = 0.0;         ///< wall-clock time of plan() [s]
  double search_cost = 0.0;    ///< cost of the returned path under the search's own cost [m]
};

/// A planned path. waypoints[0] == request.start and waypoints.back() == request.goal.
struct Path {
  std::vector<Vec2> waypoints;  ///< the planner's vertices (key waypoints for improved-astar) [m]
  std::vector<Vec2> dense;      ///< waypoints resampled at PlannerOptions::dense_spacing_m [m]
  /// The raw 8-connected cell path of the grid A* planners (empty for any-angle theta-star and
  /// for sampling planners).
  std::vector<Cell> cells;
};

struct PlanResult {
  PlanStatus status = PlanStatus::NoPath;
  Path path;
  PlanStats stats;
  bool ok() const { return status == PlanStatus::Success; }
};

class GlobalPlanner {
 public:
  virtual ~GlobalPlanner() = default;
  /// The planner's name as the CLI spells it ("astar", "improved-astar", ...).
  virtual std::string_view name() const = 0;
  /// Plans from request.start to request.goal. Not thread-safe: planners own reusable search
  /// buffers, so use one planner per thread.
  virtual PlanResult plan(const PlanRequest& request) = 0;
};

}  // namespace ofnav
