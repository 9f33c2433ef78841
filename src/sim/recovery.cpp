#include "ofnav/sim/recovery.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "ofnav/common/validation.hpp"

namespace ofnav {

void RecoveryOptions::validate() const {
  validateTable(*this, "recovery");
}

void RecoveryOptions::validateFor(double v_max) const {
  validate();
  if (enabled && !(stopped_speed_mps < v_max)) {
    throw std::invalid_argument("recovery.stopped_speed_mps: " + std::to_string(stopped_speed_mps) +
                                " must be below the robot's v_max " + std::to_string(v_max) +
                                ", or the robot always counts as stopped");
  }
}

PlannerOnMap plannerOnMap(std::string name, PlannerSettings settings) {
  return [name = std::move(name), settings = std::move(settings)](const PlanningMap& map) {
    return makePlanner(name, map, settings);
  };
}

OccupancyGrid markObstacles(const OccupancyGrid& grid, std::span<const ObstacleState> obstacles,
                            double margin_m) {
  OccupancyGrid out = grid;
  const double res = grid.resolution();
  for (const ObstacleState& o : obstacles) {
    if (!o.present) continue;
    const double r = o.radius + margin_m;
    // Every cell whose centre is within r of the obstacle's centre: scan the cells of the
    // disc's bounding box (in grid coordinates, which handles a rotated origin).
    const Vec2 g = grid.worldToGrid(o.position);
    const int reach = static_cast<int>(std::ceil(r / res)) + 1;
    const int c0 = static_cast<int>(std::floor(g.x()));
    const int r0 = static_cast<int>(std::floor(g.y()));
    for (int row = r0 - reach; row <= r0 + reach; ++row) {
      for (int col = c0 - reach; col <= c0 + reach; ++col) {
        const Cell c{col, row};
        if (!grid.contains(c)) continue;
        if ((grid.cellCenter(c) - o.position).norm() <= r) out.set(c, CellState::Occupied);
      }
    }
  }
  return out;
}

namespace {

/// The centre of the traversable cell of `marked` nearest to `p` (within `max_m`) that the robot
/// can reach by a straight hop clear of the original map's walls (`walls.segmentFree` for its
/// radius), or nullopt when there is none. `p` itself when its own cell is traversable.
std::optional<Vec2> nearestReachableStart(const PlanningMap& marked, const PlanningMap& walls,
                                          const Vec2& p, double robot_radius, double max_m) {
  const OccupancyGrid& grid = marked.grid();
  const auto start = grid.worldToCell(p);
  if (!start) return std::nullopt;
  if (marked.traversable(*start)) return p;
  const int reach = static_cast<int>(std::ceil(max_m / grid.resolution()));
  std::optional<Vec2> best;
  double best_d = std::numeric_limits<double>::infinity();
  for (int dr = -reach; dr <= reach; ++dr) {
    for (int dc = -reach; dc <= reach; ++dc) {
      const Cell c{start->col + dc, start->row + dr};
      if (!marked.traversable(c)) continue;
      const Vec2 centre = grid.cellCenter(c);
      const double d = (centre - p).norm();
      if (d <= max_m && d < best_d && walls.segmentFree(p, centre, robot_radius)) {
        best_d = d;
        best = centre;
      }
    }
  }
  return best;
}

}  // namespace

BlockedRecovery::BlockedRecovery(const PlanningMap& map, PlannerOnMap planner_on_map,
                                 RecoveryOptions options, double robot_radius_m)
    : map_(map),
      planner_on_map_(std::move(planner_on_map)),
      options_(options),
      robot_radius_m_(robot_radius_m) {
  options_.validate();
  if (options_.enabled && !planner_on_map_) {
    throw std::invalid_argument("recovery: enabled, but no planner to replan with");
  }
}

std::optional<Path> BlockedRecovery::update(double t, const Pose2& pose, double commanded_speed,
                                            std::span<const ObstacleState> obstacles,
                                            const Vec2& goal, const PlanLimits& limits,
                                            std::uint64_t seed) {
  if (!options_.enabled) return std::nullopt;
  // As Nav2's progress checker, only translation counts: a robot turning in place is not moving
  // off, so it is stopped too.
  if (std::abs(commanded_speed) > options_.stopped_speed_mps) {
    stopped_since_ = -1.0;
    return std::nullopt;
  }
  if (stopped_since_ < 0.0) stopped_since_ = t;
  // t = k dt: 40 x 0.05 s may come out a hair under 2 s, so the comparison has a tolerance.
  constexpr double kTimeTolerance = 1e-9;
  if (t - stopped_since_ < options_.blocked_after_s - kTimeTolerance ||
      replans_ >= options_.max_replans) {
    return std::nullopt;
  }
  // Blocked: wait another blocked_after_s before the next attempt, whatever this one gives.
  stopped_since_ = t;
  const Vec2 p(pose.x, pose.y);
  std::vector<ObstacleState> standing;
  for (const ObstacleState& o : obstacles) {
    if (!o.present || o.velocity.norm() >= options_.standing_speed_mps) continue;
    if ((o.position - p).norm() - o.radius - robot_radius_m_ <= options_.near_m) {
      standing.push_back(o);
    }
  }
  if (standing.empty()) return std::nullopt;
  ++attempts_;
  const auto t0 = std::chrono::steady_clock::now();
  struct Timer {
    std::chrono::steady_clock::time_point t0;
    double& total;
    ~Timer() {
      total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
  } timer{t0, time_s_};
  const PlanningMap marked(markObstacles(map_.grid(), standing, options_.mark_margin_m),
                           map_.options());
  // The robot touches what was marked, so its own cell may not be traversable any more: start
  // from the nearest cell that is and that a straight hop reaches without crossing a wall, and
  // drive there first.
  const auto from = nearestReachableStart(marked, map_, p, robot_radius_m_, 1.0);
  if (!from) return std::nullopt;
  auto planner = planner_on_map_(marked);
  const PlanResult plan = planner->plan(PlanRequest{*from, goal, limits, seed});
  if (!plan.ok() || plan.path.dense.empty()) return std::nullopt;
  Path path = plan.path;
  if ((*from - p).norm() > 1e-9) {
    path.waypoints.insert(path.waypoints.begin(), p);
    path.dense.insert(path.dense.begin(), p);
  }
  ++replans_;
  return path;
}

}  // namespace ofnav
