#include "ofnav/planning/path_utils.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace ofnav {

double polylineLength(const std::vector<Vec2>& points) {
  double length = 0.0;
  for (std::size_t i = 1; i < points.size(); ++i) length += (points[i] - points[i - 1]).norm();
  return length;
}

std::vector<Vec2> densify(const std::vector<Vec2>& points, double spacing) {
  if (!(std::isfinite(spacing) && spacing > 0.0)) {
    throw std::invalid_argument("densify: spacing must be positive and finite, got " +
                                std::to_string(spacing));
  }
  std::vector<Vec2> out;
  if (points.empty()) return out;
  out.push_back(points.front());
  for (std::size_t i = 1; i < points.size(); ++i) {
    const Vec2 a = points[i - 1];
    const Vec2 b = points[i];
    const double len = (b - a).norm();
    // Bounded before the cast: an out-of-range double-to-int conversion is undefined, and 1e-300
    // m gave a silently wrong path.
    constexpr double kMaxPointsPerSegment = 1e7;
    if (!(len / spacing <= kMaxPointsPerSegment)) {
      std::ostringstream msg;
      msg.precision(6);
      msg << "densify: a segment of " << len << " m at spacing " << spacing
          << " m needs more than 1e7 points";
      throw std::invalid_argument(msg.str());
    }
    const int n = std::max(1, static_cast<int>(std::ceil(len / spacing - 1e-9)));
    for (int k = 1; k < n; ++k) out.push_back(a + (b - a) * (static_cast<double>(k) / n));
    out.push_back(b);
  }
  return out;
}

std::vector<double> headingChanges(const std::vector<Vec2>& points) {
  std::vector<double> changes;
  bool have_heading = false;
  double heading = 0.0;
  for (std::size_t i = 1; i < points.size(); ++i) {
    const Vec2 d = points[i] - points[i - 1];
    if (d.squaredNorm() <= 1e-24) continue;  // zero-length segment: no heading
    const double h = std::atan2(d.y(), d.x());
    if (have_heading) changes.push_back(wrapAngle(h - heading));
    heading = h;
    have_heading = true;
  }
  return changes;
}

}  // namespace ofnav
