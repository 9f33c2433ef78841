#include "ofnav/world/recorded_trajectories.hpp"

#include <algorithm>
#include <cmath>

namespace ofnav {

Vec2 RecordedTransform::apply(const Vec2& p) const {
  const double c = std::cos(rotation), s = std::sin(rotation);
  return offset + scale * Vec2(c * p.x() - s * p.y(), s * p.x() + c * p.y());
}

ObstacleState sampleTrack(const RecordedTrack& track, double t, double max_gap_s, double radius) {
  ObstacleState out;
  out.radius = radius;
  out.present = false;
  const auto& s = track.samples;
  if (s.empty() || !(t >= s.front().t) || t > s.back().t) return out;
  if (s.size() == 1) {  // a single sample is present only at its own instant
    out.present = t == s.front().t;
    out.position = s.front().position;
    return out;
  }
  // The segment [s[i], s[i+1]] containing t (the last segment includes its end).
  const auto it = std::upper_bound(s.begin(), s.end(), t,
                                   [](double v, const TrajectorySample& x) { return v < x.t; });
  std::size_t i = static_cast<std::size_t>(it - s.begin());
  i = std::clamp<std::size_t>(i, 1, s.size() - 1) - 1;
  const double dt = s[i + 1].t - s[i].t;
  if (dt > max_gap_s) return out;  // inside a gap: the pedestrian is not tracked
  const double u = (t - s[i].t) / dt;
  out.position = s[i].position + (s[i + 1].position - s[i].position) * u;
  out.velocity = (s[i + 1].position - s[i].position) / dt;
  out.present = true;
  return out;
}

RecordedMotion::RecordedMotion(const RecordedTrack& track, double radius, double start_time_s,
                               double max_gap_s)
    : track_(track), radius_(radius), t_(start_time_s), max_gap_s_(max_gap_s) {
  state_ = sampleTrack(track_, t_, max_gap_s_, radius_);
}

void RecordedMotion::advance(double dt, const RobotDisc* /*robot*/) {
  t_ += dt;
  state_ = sampleTrack(track_, t_, max_gap_s_, radius_);
}

}  // namespace ofnav
