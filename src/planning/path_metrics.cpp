#include "ofnav/planning/path_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ofnav/planning/path_utils.hpp"

namespace ofnav {

PathMetrics computePathMetrics(const PlanResult& result, const DistanceField& field) {
  PathMetrics m;
  m.expansions = result.stats.expansions;
  m.planning_time_s = result.stats.time_s;
  if (!result.ok()) return m;
  const auto& wp = result.path.waypoints;
  m.length_m = polylineLength(wp);
  m.waypoints = wp.size();
  for (double change : headingChanges(wp)) {
    const double a = std::abs(change);
    if (a > 1e-6) ++m.turns;
    m.total_heading_change_rad += a;
    m.max_heading_change_rad = std::max(m.max_heading_change_rad, a);
  }
  const auto& dense = result.path.dense.empty() ? wp : result.path.dense;
  if (!dense.empty()) {
    double sum = 0.0;
    m.min_clearance_m = std::numeric_limits<double>::infinity();
    for (const Vec2& p : dense) {
      const double c = field.obstacleDistance(p);
      m.min_clearance_m = std::min(m.min_clearance_m, c);
      sum += c;
    }
    m.mean_clearance_m = sum / static_cast<double>(dense.size());
  }
  return m;
}

}  // namespace ofnav
