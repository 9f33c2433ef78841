#include "ofnav/planning/planning_map.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ofnav {

void PlanningMapOptions::validate() const {
  if (!(std::isfinite(inflation_radius_m) && inflation_radius_m >= 0.0)) {
    throw std::invalid_argument(
        "PlanningMapOptions.inflation_radius_m must be finite and >= 0, got " +
        std::to_string(inflation_radius_m));
  }
}

PlanningMap::PlanningMap(OccupancyGrid grid, PlanningMapOptions options)
    : grid_(std::move(grid)), options_(options) {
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

bool PlanningMap::segmentFree(const Vec2& a, const Vec2& b, double radius, double step) const {
  if (!(step > 0.0)) step = 0.25 * grid_.resolution();
  const double length = (b - a).norm();
  if (!std::isfinite(length)) return false;
  const int n = std::max(1, static_cast<int>(std::ceil(length / step)));
  // The distance to the obstacles is 1-Lipschitz, so between two samples h = length/n apart it
  // is at least (sampled value - h/2): asking for radius + h/2 at every sample guarantees radius
  // everywhere on the segment.
  const double required = radius + 0.5 * length / n;
  for (int i = 0; i <= n; ++i) {
    const Vec2 p = a + (b - a) * (static_cast<double>(i) / n);
    if (!field_.isClear(p, required)) return false;
  }
  return true;
}

}  // namespace ofnav
