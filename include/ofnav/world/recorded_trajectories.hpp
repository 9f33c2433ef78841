// Recorded pedestrian trajectories replayed as dynamic obstacles (the `recorded` motion model).
//
// The data are rows `frame_id track_id x y`, the plain format of the public ETH/UCY pedestrian
// datasets (io/recorded_trajectories.hpp reads it). A row's time is
// (frame_id - first frame_id of the file) * seconds_per_frame_id. Between two consecutive
// samples of a track the position is interpolated linearly and the velocity is that segment's;
// a track is present only from its first to its last sample, and across gaps no longer than
// max_gap_s.
#pragma once

#include <vector>

#include "ofnav/world/dynamic_obstacles.hpp"

namespace ofnav {

struct TrajectorySample {
  double t = 0.0;       ///< [s] from the start of the recording
  Vec2 position{0, 0};  ///< [m], after the transform
};

struct RecordedTrack {
  int id = 0;
  std::vector<TrajectorySample> samples;  ///< strictly increasing t
};

/// Maps recorded coordinates into the map frame: p' = offset + scale * R(rotation) * p.
struct RecordedTransform {
  Vec2 offset{0.0, 0.0};  ///< [m]
  double rotation = 0.0;  ///< [rad]
  double scale = 1.0;
  Vec2 apply(const Vec2& p) const;
};

/// The state of a track at recording time t (absent outside its samples and inside gaps longer
/// than max_gap_s).
ObstacleState sampleTrack(const RecordedTrack& track, double t, double max_gap_s, double radius);

/// `recorded`: replays one track, starting at recording time `start_time_s` (sim time 0).
class RecordedMotion final : public ObstacleMotion {
 public:
  RecordedMotion(const RecordedTrack& track, double radius, double start_time_s, double max_gap_s);
  const ObstacleState& state() const override { return state_; }

 private:
  /// A recording is replayed as it was: the robot does not change it.
  void advance(double dt, const RobotDisc* robot) override;
  const RecordedTrack& track_;
  double radius_;
  double t_;
  double max_gap_s_;
  ObstacleState state_;
};

}  // namespace ofnav
