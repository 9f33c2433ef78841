#include "ofnav/planning/planning_map.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>

#include "ofnav/planning/landmarks.hpp"

namespace ofnav {

void PlanningMapOptions::validate() const {
  if (!(std::isfinite(inflation_radius_m) && inflation_radius_m >= 0.0)) {
    throw std::invalid_argument(
        "PlanningMapOptions.inflation_radius_m must be finite and >= 0, got " +
        std::to_string(inflation_radius_m));
  }
}

struct PlanningMap::LandmarkCache {
  std::mutex mutex;
  std::map<int, std::shared_ptr<const LandmarkTable>> tables;
};

PlanningMap::PlanningMap(OccupancyGrid grid, PlanningMapOptions options)
    : grid_(std::move(grid)),
      options_(options),
      landmark_cache_(std::make_shared<LandmarkCache>()) {
  options_.validate();
  field_ =
      DistanceField(grid_, DistanceFieldOptions{options_.unknown, options_.border_is_obstacle});
  traversable_.resize(grid_.cellCount());
  const auto& blocked = field_.blockedMask();
  for (std::size_t i = 0; i < traversable_.size(); ++i) {
    const bool ok =
        blocked[i] == 0 && (options_.inflation_radius_m <= 0.0 ||
                            field_.clearance(grid_.cellAt(i)) >= options_.inflation_radius_m);
    traversable_[i] = ok ? 1 : 0;
  }
}

std::shared_ptr<const LandmarkTable> PlanningMap::landmarks(int count) const {
  // Built under the lock: a second thread asking for the same table waits for the first one's
  // instead of building its own.
  const std::lock_guard<std::mutex> lock(landmark_cache_->mutex);
  auto& table = landmark_cache_->tables[count];
  if (!table) table = std::make_shared<const LandmarkTable>(*this, count);
  return table;
}

bool PlanningMap::segmentFree(const Vec2& a, const Vec2& b, double radius, double step) const {
  if (!(step > 0.0)) step = 0.25 * grid_.resolution();
  const double length = (b - a).norm();
  if (!(std::isfinite(length) && std::isfinite(radius))) return false;
  const Vec2 dir = length > 0.0 ? Vec2((b - a) / length) : Vec2(0.0, 0.0);
  // Sphere tracing. A sample at t whose obstacle distance is D keeps the disc free on
  // [t - (D - radius), t + (D - radius)], because the distance is 1-Lipschitz. `covered` is how
  // far from a the segment is proven free; each new sample must reach back to it, and the next
  // one goes half a step beyond what this one proves, so near walls the samples are one `step`
  // apart (each needing radius + step/2) and in the open they leap ahead.
  const double lookahead = grid_.resolution();  // exact distances are wanted up to need + 1 cell
  double t = 0.0;
  double covered = 0.0;
  while (true) {
    const double need = radius + std::max(0.0, t - covered);
    const double d = field_.distanceLowerBound(a + dir * t, need + lookahead);
    if (d < need) return false;
    covered = t + (d - radius);
    if (covered >= length) return true;
    t = std::min(length, covered + 0.5 * step);
  }
}

PlanResult GridPlanner::plan(const PlanRequest& request) {
  const auto t0 = std::chrono::steady_clock::now();
  const GridEndpoints endpoints = gridEndpoints(map_, request);
  PlanResult result;
  result.status = endpoints.status == PlanStatus::Success
                      ? search(request, endpoints.start, endpoints.goal,
                               PlanDeadline(t0, request.limits.max_time_s), result)
                      : endpoints.status;
  result.stats.time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

GridEndpoints gridEndpoints(const PlanningMap& map, const PlanRequest& request) {
  GridEndpoints e;
  const auto refuse = [&](PlanStatus s) {
    e.status = s;
    return e;
  };
  if (!(std::isfinite(request.start.x()) && std::isfinite(request.start.y()) &&
        std::isfinite(request.goal.x()) && std::isfinite(request.goal.y())) ||
      !(request.limits.max_time_s > 0.0)) {  // NaN, zero or negative budgets are requests
    return refuse(PlanStatus::InvalidRequest);
  }
  const auto start = map.grid().worldToCell(request.start);
  if (!start) return refuse(PlanStatus::StartOutOfBounds);
  const auto goal = map.grid().worldToCell(request.goal);
  if (!goal) return refuse(PlanStatus::GoalOutOfBounds);
  if (!map.traversable(*start)) return refuse(PlanStatus::StartOccupied);
  if (!map.traversable(*goal)) return refuse(PlanStatus::GoalOccupied);
  e.start = *start;
  e.goal = *goal;
  return e;
}

std::vector<std::int32_t> traversableComponents(const PlanningMap& map) {
  const OccupancyGrid& g = map.grid();
  const int w = g.width(), h = g.height();
  std::vector<std::int32_t> label(g.cellCount(), -1);
  std::vector<std::size_t> stack;
  std::int32_t next = 0;
  for (std::size_t seed = 0; seed < label.size(); ++seed) {
    if (label[seed] >= 0 || !map.traversable(seed)) continue;
    label[seed] = next;
    stack.push_back(seed);
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      const int c = static_cast<int>(i % static_cast<std::size_t>(w));
      const int r = static_cast<int>(i / static_cast<std::size_t>(w));
      for (int dr = -1; dr <= 1; ++dr) {
        for (int dc = -1; dc <= 1; ++dc) {
          if (dc == 0 && dr == 0) continue;
          const Cell n{c + dc, r + dr};
          if (n.col < 0 || n.row < 0 || n.col >= w || n.row >= h || !map.traversable(n)) continue;
          if (dc != 0 && dr != 0 &&
              !(map.traversable(Cell{c + dc, r}) && map.traversable(Cell{c, r + dr}))) {
            continue;
          }
          const std::size_t ni = g.index(n);
          if (label[ni] < 0) {
            label[ni] = next;
            stack.push_back(ni);
          }
        }
      }
    }
    ++next;
  }
  return label;
}

}  // namespace ofnav
