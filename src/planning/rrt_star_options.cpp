#include "ofnav/planning/rrt_star_options.hpp"

#include "ofnav/common/validation.hpp"

namespace ofnav {

void RrtStarOptions::validate() const {
  validateTable(*this, "rrt-star");
  requireInRange(dense_spacing_m, 1e-3, 100.0, "rrt-star", "dense_spacing_m");
}

}  // namespace ofnav
