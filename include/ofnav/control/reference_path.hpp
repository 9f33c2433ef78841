// The reference path a local controller tracks: a polyline with arc-length parametrisation,
// projection of the robot onto it, and look-ahead points (shared by every controller).
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

#include "ofnav/geometry/types.hpp"

namespace ofnav {

class ReferencePath {
 public:
  /// Throws std::invalid_argument for an empty polyline or non-finite points. Consecutive
  /// duplicate points are dropped.
  explicit ReferencePath(std::vector<Vec2> points);

  const std::vector<Vec2>& points() const { return points_; }
  double length() const { return cumulative_.back(); }
  const Vec2& goal() const { return points_.back(); }

  struct Projection {
    double s = 0.0;         ///< arc length of the closest point [m]
    Vec2 point{0.0, 0.0};   ///< the closest point [m]
    double distance = 0.0;  ///< |p - point| [m]: the tracking (lateral) error
  };

  /// The closest point of the path to p among arc lengths in [s_min, s_max] (clamped to the
  /// path). Controllers pass a window around their last progress so that a path that folds
  /// back on itself is not short-cut.
  Projection project(const Vec2& p, double s_min = 0.0, double s_max = 1e300) const;

  /// The point at arc length s (clamped to [0, length()]).
  Vec2 pointAt(double s) const;

  /// Distance from p to the whole polyline [m] (the tracking-error metric): project(p).distance
  /// to the last bit, but it skips the runs of segments whose bounding box is farther than the
  /// best so far, so a step costs O(sqrt-ish) of a long path's segments, not all of them.
  double distanceTo(const Vec2& p) const;

 private:
  std::size_t segmentAt(double s) const;
  /// Squared distance from p to segment i's points with arc length in [s_min, s_max], and the
  /// foot's parameter t in [0, 1] on the segment.
  double segmentDistance2(std::size_t i, const Vec2& p, double s_min, double s_max,
                          double& t) const;
  std::vector<Vec2> points_;
  std::vector<double> cumulative_;  ///< arc length at each vertex
  /// Bounding boxes (min corner, max corner) of the runs of kRun segments, slightly inflated.
  static constexpr std::size_t kRun = 16;
  std::vector<std::pair<Vec2, Vec2>> run_boxes_;
};

/// A controller's progress along its reference: the whole path is searched on the first update
/// after reset(), then only a window from 0.25 m behind to 2 m ahead of the last progress, and
/// the progress never runs backwards, so a path that folds back on itself is never short-cut.
/// Shared by every local controller.
class PathProgress {
 public:
  static constexpr double kBehindM = 0.25;  ///< window behind the last progress [m]
  /// Window ahead of it [m]: far more than a robot moves in a control period, far less than the
  /// length of a typical fold of the path.
  static constexpr double kAheadM = 2.0;

  void reset() {
    s_ = 0.0;
    started_ = false;
  }
  /// Projects p and advances the progress; returns the projection (its s may be behind s()).
  ReferencePath::Projection update(const ReferencePath& path, const Vec2& p) {
    const auto proj = started_ ? path.project(p, s_ - kBehindM, s_ + kAheadM) : path.project(p);
    s_ = started_ ? (proj.s > s_ ? proj.s : s_) : proj.s;
    started_ = true;
    return proj;
  }
  /// The arc length reached so far [m].
  double s() const { return s_; }

 private:
  double s_ = 0.0;
  bool started_ = false;
};

}  // namespace ofnav
