// Path-quality metrics reported for every planner.
#pragma once

#include <cstddef>

#include "ofnav/map/distance_field.hpp"
#include "ofnav/planning/planner.hpp"

namespace ofnav {

struct PathMetrics {
  double length_m = 0.0;                  ///< along the waypoints
  std::size_t waypoints = 0;              ///< number of waypoints
  std::size_t turns = 0;                  ///< interior waypoints with |heading change| > 1e-6 rad
  double total_heading_change_rad = 0.0;  ///< sum of |heading change| over interior waypoints
  double max_heading_change_rad = 0.0;    ///< max of |heading change|
  double min_clearance_m = 0.0;           ///< min of DistanceField::clearanceAt over Path::dense
  double mean_clearance_m = 0.0;          ///< mean of the same samples
  std::size_t expansions = 0;
  double planning_time_s = 0.0;
};

/// Metrics of a successful result (an unsuccessful one gives zeros plus its statistics).
PathMetrics computePathMetrics(const PlanResult& result, const DistanceField& field);

}  // namespace ofnav
