// Everything a planner needs to know about one map, computed once per map and shared.
//
// PlanningMap owns the grid, its distance field and the traversability mask of the inflated
// robot. Building it is O(cells); planners built on it never rescan the map.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <vector>

#include "ofnav/map/distance_field.hpp"
#include "ofnav/map/occupancy_grid.hpp"
#include "ofnav/planning/planner.hpp"

namespace ofnav {

class LandmarkTable;

struct PlanningMapOptions {
  UnknownCells unknown = UnknownCells::Occupied;
  bool border_is_obstacle = true;
  /// A cell is traversable when it is not blocked and its centre is at least this radius [m]
  /// from every obstacle (DistanceField::isClear, exact). 0 plans for a point robot (as the
  /// Moving AI benchmarks do).
  double inflation_radius_m = 0.0;

  /// Throws std::invalid_argument naming the field when a value is out of range.
  void validate() const;
};

class PlanningMap {
 public:
  explicit PlanningMap(OccupancyGrid grid, PlanningMapOptions options = {});

  const OccupancyGrid& grid() const { return grid_; }
  const DistanceField& distanceField() const { return field_; }
  const PlanningMapOptions& options() const { return options_; }

  bool traversable(std::size_t index) const { return traversable_[index] != 0; }
  bool traversable(Cell c) const { return grid_.contains(c) && traversable_[grid_.index(c)] != 0; }
  const std::vector<std::uint8_t>& traversableMask() const { return traversable_; }

  /// True when every point of the segment a -> b is at least `radius` [m] from every obstacle,
  /// i.e. a disc of that radius swept along it touches nothing. It never accepts a segment that
  /// comes closer; it may reject one whose closest approach is within step/2 of the radius
  /// (samples near walls are `step` apart and ask for radius + step/2). Away from obstacles it
  /// steps by the certified free distance (sphere tracing). step <= 0 uses resolution / 4.
  bool segmentFree(const Vec2& a, const Vec2& b, double radius, double step = 0.0) const;

  /// The ALT landmark table with `count` landmarks (planning/landmarks.hpp), built on first use
  /// and then shared by every planner on this map, from any thread.
  std::shared_ptr<const LandmarkTable> landmarks(int count) const;

 private:
  OccupancyGrid grid_;
  PlanningMapOptions options_;
  DistanceField field_;
  std::vector<std::uint8_t> traversable_;
  struct LandmarkCache;
  std::shared_ptr<LandmarkCache> landmark_cache_;
};

/// The cells of a request's endpoints, or why a grid planner must refuse it. Every grid planner
/// makes these checks first, in this order: a non-finite point or a time budget that is not
/// > 0 (InvalidRequest), the start or the goal outside the map, the start or the goal not
/// traversable. `status` is Success when the cells are valid.
struct GridEndpoints {
  PlanStatus status = PlanStatus::Success;
  Cell start{};
  Cell goal{};
};
GridEndpoints gridEndpoints(const PlanningMap& map, const PlanRequest& request);

/// PlanLimits::max_time_s counted from `t0`; none for +inf or more than a year.
class PlanDeadline {
 public:
  using Clock = std::chrono::steady_clock;
  PlanDeadline(Clock::time_point t0, double max_time_s)
      : timed_(max_time_s < 365.0 * 24.0 * 3600.0),
        at_(t0 + std::chrono::duration_cast<Clock::duration>(
                     std::chrono::duration<double>(timed_ ? max_time_s : 0.0))) {}
  /// Reads the clock: a search asks every 1024 expansions.
  bool passed() const { return timed_ && Clock::now() > at_; }

 private:
  bool timed_;
  Clock::time_point at_;
};

/// A planner searching a PlanningMap's grid (A*, SDM-A*, Improved A*, Theta*): plan() checks
/// the endpoints (gridEndpoints), leaves valid ones to search(), and stamps the result with the
/// wall time the whole call took.
class GridPlanner : public GlobalPlanner {
 public:
  PlanResult plan(const PlanRequest& request) final;

 protected:
  /// `map` must outlive the planner.
  explicit GridPlanner(const PlanningMap& map) : map_(map) {}
  /// Fills `result` (path and search statistics) and returns its status.
  virtual PlanStatus search(const PlanRequest& request, const Cell& start, const Cell& goal,
                            const PlanDeadline& deadline, PlanResult& result) = 0;

  const PlanningMap& map_;
};

/// Labels of the 8-connected components of the traversable cells under the grid planners' move
/// rule (no corner cutting), -1 on cells that are not traversable: two cells have the same label
/// exactly when the grid planners find a path between them. O(cells).
std::vector<std::int32_t> traversableComponents(const PlanningMap& map);

}  // namespace ofnav
