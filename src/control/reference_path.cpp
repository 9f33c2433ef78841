#include "ofnav/control/reference_path.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ofnav {

ReferencePath::ReferencePath(std::vector<Vec2> points) {
  for (const Vec2& p : points) {
    if (!(std::isfinite(p.x()) && std::isfinite(p.y()))) {
      throw std::invalid_argument("ReferencePath: points must be finite");
    }
    if (points_.empty() || (p - points_.back()).squaredNorm() > 0.0) points_.push_back(p);
  }
  if (points_.empty()) throw std::invalid_argument("ReferencePath: needs at least one point");
  cumulative_.push_back(0.0);
  for (std::size_t i = 1; i < points_.size(); ++i) {
    cumulative_.push_back(cumulative_.back() + (points_[i] - points_[i - 1]).norm());
  }
}

std::size_t ReferencePath::segmentAt(double s) const {
  if (points_.size() < 2) return 0;
  const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), s);
  const std::size_t i = static_cast<std::size_t>(it - cumulative_.begin());
  return std::clamp<std::size_t>(i, 1, points_.size() - 1) - 1;
}

Vec2 ReferencePath::pointAt(double s) const {
  if (points_.size() < 2) return points_.front();
  s = std::clamp(s, 0.0, length());
  const std::size_t i = segmentAt(s);
  const double seg = cumulative_[i + 1] - cumulative_[i];
  const double t = seg > 0.0 ? (s - cumulative_[i]) / seg : 0.0;
  return points_[i] + (points_[i + 1] - points_[i]) * t;
}

ReferencePath::Projection ReferencePath::project(const Vec2& p, double s_min, double s_max) const {
  Projection best;
  if (points_.size() < 2) {
    best.point = points_.front();
    best.distance = (p - best.point).norm();
    return best;
  }
  s_min = std::clamp(s_min, 0.0, length());
  s_max = std::clamp(s_max, s_min, length());
  const std::size_t first = segmentAt(s_min);
  const std::size_t last = segmentAt(s_max);
  double best_d2 = 1e300;
  for (std::size_t i = first; i <= last; ++i) {
    const Vec2 a = points_[i];
    const Vec2 ab = points_[i + 1] - a;
    const double len2 = ab.squaredNorm();
    // Clamp the foot of the perpendicular to this segment and to the [s_min, s_max] window.
    double t = len2 > 0.0 ? (p - a).dot(ab) / len2 : 0.0;
    const double seg_len = std::sqrt(len2);
    const double t_lo = seg_len > 0.0 ? std::max(0.0, (s_min - cumulative_[i]) / seg_len) : 0.0;
    const double t_hi = seg_len > 0.0 ? std::min(1.0, (s_max - cumulative_[i]) / seg_len) : 0.0;
    t = std::clamp(t, t_lo, std::max(t_lo, t_hi));
    const Vec2 q = a + ab * t;
    const double d2 = (p - q).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best.s = cumulative_[i] + t * seg_len;
      best.point = q;
    }
  }
  best.distance = std::sqrt(best_d2);
  return best;
}

}  // namespace ofnav
