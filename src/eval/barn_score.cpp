#include "ofnav/eval/barn_score.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ofnav/planning/path_utils.hpp"

namespace ofnav::eval {

double barnScore(bool success, double time_s, double optimal_time_s) {
  if (!(std::isfinite(optimal_time_s) && optimal_time_s > 0.0)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  if (!success) return 0.0;
  return optimal_time_s / std::clamp(time_s, 2.0 * optimal_time_s, 8.0 * optimal_time_s);
}

double optimalTimeS(const PlanningMap& map, const PlannerSettings& settings, Vec2 start, Vec2 goal,
                    double v_max) {
  auto planner = makePlanner("theta-star", map, settings);
  PlanRequest request;
  request.start = start;
  request.goal = goal;
  request.limits.max_time_s = std::numeric_limits<double>::infinity();
  const PlanResult r = planner->plan(request);
  if (!r.ok()) return std::numeric_limits<double>::quiet_NaN();
  return polylineLength(r.path.waypoints) / v_max;
}

}  // namespace ofnav::eval
