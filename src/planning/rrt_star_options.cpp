#include "ofnav/planning/rrt_star_options.hpp"

#include "ofnav/common/validation.hpp"

namespace ofnav {

void RrtStarOptions::validate() const {
  requireInRange(range_m, 0.0, 1e6, "rrt-star", "range_m");
  requireInRange(goal_bias, 0.0, 1.0, "rrt-star", "goal_bias");
  requireInRange(rewire_factor, 1.0, 100.0, "rrt-star", "rewire_factor");
  requireInRange(static_cast<double>(iterations), 1.0, 1e9, "rrt-star", "iterations");
  requireInRange(max_time_s, 1e-6, 3600.0, "rrt-star", "max_time_s");
  requireInRange(dense_spacing_m, 1e-3, 100.0, "rrt-star", "dense_spacing_m");
}

}  // namespace ofnav
