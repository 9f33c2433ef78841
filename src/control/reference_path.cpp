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
  // Segment i joins points i and i + 1; a run's box holds every point of its segments. The
  // inflation, far above rounding, keeps each computed foot point inside its box.
  const std::size_t segments = points_.size() - 1;
  for (std::size_t first = 0; first < segments; first += kRun) {
    const std::size_t last = std::min(first + kRun, segments);  // the run's last point index
    Vec2 lo = points_[first], hi = points_[first];
    for (std::size_t i = first + 1; i <= last; ++i) {
      lo = lo.cwiseMin(points_[i]);
      hi = hi.cwiseMax(points_[i]);
    }
    const double pad = 1e-9 * (1.0 + std::max(lo.cwiseAbs().maxCoeff(), hi.cwiseAbs().maxCoeff()));
    run_boxes_.emplace_back(lo.array() - pad, hi.array() + pad);
  }
}

double ReferencePath::segmentDistance2(std::size_t i, const Vec2& p, double s_min, double s_max,
                                       double& t) const {
  const Vec2 a = points_[i];
  const Vec2 ab = points_[i + 1] - a;
  const double len2 = ab.squaredNorm();
  // Clamp the foot of the perpendicular to this segment and to the [s_min, s_max] window.
  t = len2 > 0.0 ? (p - a).dot(ab) / len2 : 0.0;
  const double seg_len = std::sqrt(len2);
  const double t_lo = seg_len > 0.0 ? std::max(0.0, (s_min - cumulative_[i]) / seg_len) : 0.0;
  const double t_hi = seg_len > 0.0 ? std::min(1.0, (s_max - cumulative_[i]) / seg_len) : 0.0;
  t = std::clamp(t, t_lo, std::max(t_lo, t_hi));
  return (p - (a + ab * t)).squaredNorm();
}

double ReferencePath::distanceTo(const Vec2& p) const {
  if (points_.size() < 2) return (p - points_.front()).norm();
  const double s_max = length();  // project()'s default window, clamped as it clamps it
  const std::size_t segments = points_.size() - 1;
  const auto box2 = [&](std::size_t run) {  // squared distance from p to the run's box
    const auto& [lo, hi] = run_boxes_[run];
    const Vec2 d = (lo - p).cwiseMax(p - hi).cwiseMax(Vec2::Zero());
    return d.squaredNorm();
  };
  double best_d2 = 1e300;
  const auto scan = [&](std::size_t run) {
    const std::size_t end = std::min((run + 1) * kRun, segments);
    for (std::size_t i = run * kRun; i < end; ++i) {
      double t;
      best_d2 = std::min(best_d2, segmentDistance2(i, p, 0.0, s_max, t));
    }
  };
  // The nearest box first, for a tight bound; then every run that could hold a nearer point.
  std::size_t nearest = 0;
  double nearest2 = box2(0);
  for (std::size_t run = 1; run < run_boxes_.size(); ++run) {
    const double b = box2(run);
    if (b < nearest2) nearest2 = b, nearest = run;
  }
  scan(nearest);
  for (std::size_t run = 0; run < run_boxes_.size(); ++run) {
    if (run != nearest && box2(run) <= best_d2) scan(run);
  }
  return std::sqrt(best_d2);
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
    double t;
    const double d2 = segmentDistance2(i, p, s_min, s_max, t);
    if (d2 < best_d2) {
      best_d2 = d2;
      const Vec2 ab = points_[i + 1] - points_[i];
      best.s = cumulative_[i] + t * ab.norm();
      best.point = points_[i] + ab * t;
    }
  }
  best.distance = std::sqrt(best_d2);
  return best;
}

}  // namespace ofnav
