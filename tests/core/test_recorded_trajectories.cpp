// Replaying recorded tracks: linear interpolation, segment velocities, presence and gaps.
#include <gtest/gtest.h>

#include <cmath>

#include "ofnav/world/recorded_trajectories.hpp"

using ofnav::RecordedTrack;
using ofnav::Vec2;

namespace {
// Samples at t = 0, 0.4, 2.0 s: a 0.4 s segment then a 1.6 s one.
RecordedTrack track() {
  RecordedTrack t;
  t.id = 7;
  t.samples = {{0.0, {0.0, 0.0}}, {0.4, {0.2, 0.0}}, {2.0, {0.2, 0.8}}};
  return t;
}
}  // namespace

TEST(RecordedTrack, InterpolatesLinearlyWithTheSegmentVelocity) {
  // t = 0.1: a quarter of the way from (0,0) to (0.2,0): (0.05, 0), velocity 0.2/0.4 = 0.5 m/s.
  const auto s = ofnav::sampleTrack(track(), 0.1, 2.0, 0.3);
  ASSERT_TRUE(s.present);
  EXPECT_NEAR(s.position.x(), 0.05, 1e-15);
  EXPECT_NEAR(s.velocity.x(), 0.5, 1e-15);
  EXPECT_EQ(s.radius, 0.3);
  // t = 1.2: halfway along the second segment: (0.2, 0.4), velocity (0, 0.8/1.6) = (0, 0.5).
  const auto u = ofnav::sampleTrack(track(), 1.2, 2.0, 0.3);
  ASSERT_TRUE(u.present);
  EXPECT_NEAR(u.position.y(), 0.4, 1e-15);
  EXPECT_NEAR(u.velocity.y(), 0.5, 1e-15);
  // The samples themselves, including the last.
  EXPECT_NEAR(ofnav::sampleTrack(track(), 0.4, 2.0, 0.3).position.x(), 0.2, 1e-15);
  EXPECT_NEAR(ofnav::sampleTrack(track(), 2.0, 2.0, 0.3).position.y(), 0.8, 1e-15);
}

TEST(RecordedTrack, PresentOnlyBetweenFirstAndLastSampleAndAcrossShortGaps) {
  EXPECT_FALSE(ofnav::sampleTrack(track(), -0.01, 2.0, 0.3).present);
  EXPECT_FALSE(ofnav::sampleTrack(track(), 2.01, 2.0, 0.3).present);
  // The 1.6 s segment is a gap when max_gap_s is 1.0 s: absent inside it, present in the first.
  EXPECT_FALSE(ofnav::sampleTrack(track(), 1.2, 1.0, 0.3).present);
  EXPECT_TRUE(ofnav::sampleTrack(track(), 0.2, 1.0, 0.3).present);
  // A NaN time is never present.
  EXPECT_FALSE(ofnav::sampleTrack(track(), std::nan(""), 2.0, 0.3).present);
}

TEST(RecordedMotion, StartsAtItsStartTimeAndAdvances) {
  const RecordedTrack t = track();
  ofnav::RecordedMotion m(t, 0.3, 0.2, 2.0);  // sim time 0 = recording time 0.2 s
  EXPECT_NEAR(m.state().position.x(), 0.1, 1e-15);
  for (int i = 0; i < 10; ++i) m.step(0.1);  // recording time 1.2 s
  EXPECT_NEAR(m.state().position.y(), 0.4, 1e-12);
  for (int i = 0; i < 10; ++i) m.step(0.1);  // 2.2 s: after the last sample
  EXPECT_FALSE(m.state().present);
}

TEST(RecordedTransform, ScalesRotatesThenOffsets) {
  // (1, 0) scaled by 2, rotated by 90 deg -> (0, 2), offset by (3, 4) -> (3, 6).
  const ofnav::RecordedTransform tr{{3.0, 4.0}, 3.14159265358979323846 / 2, 2.0};
  const Vec2 p = tr.apply({1.0, 0.0});
  EXPECT_NEAR(p.x(), 3.0, 1e-12);
  EXPECT_NEAR(p.y(), 6.0, 1e-12);
}
