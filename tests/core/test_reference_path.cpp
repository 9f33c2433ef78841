// The reference polyline: arc length, projection (with a progress window) and look-ahead.
#include <gtest/gtest.h>

#include <cmath>

#include "ofnav/control/reference_path.hpp"

using ofnav::ReferencePath;
using ofnav::Vec2;

TEST(ReferencePath, ArcLengthAndPoints) {
  // (0,0) -> (3,0) -> (3,4): 3 + 4 = 7 m; a repeated point is dropped.
  const ReferencePath path({{0, 0}, {3, 0}, {3, 0}, {3, 4}});
  EXPECT_EQ(path.points().size(), 3u);
  EXPECT_DOUBLE_EQ(path.length(), 7.0);
  EXPECT_EQ(path.pointAt(1.5), Vec2(1.5, 0));
  EXPECT_EQ(path.pointAt(5.0), Vec2(3, 2));   // 2 m up the second segment
  EXPECT_EQ(path.pointAt(-1.0), Vec2(0, 0));  // clamped
  EXPECT_EQ(path.pointAt(99.0), Vec2(3, 4));
  EXPECT_EQ(path.goal(), Vec2(3, 4));
}

TEST(ReferencePath, ProjectionGivesTheClosestPointAndTheLateralError) {
  const ReferencePath path({{0, 0}, {3, 0}, {3, 4}});
  // (1, 0.5): foot (1, 0), s = 1, error 0.5.
  auto pr = path.project({1.0, 0.5});
  EXPECT_DOUBLE_EQ(pr.s, 1.0);
  EXPECT_DOUBLE_EQ(pr.distance, 0.5);
  // (4, 1): closest to the second segment at (3, 1): s = 3 + 1 = 4, error 1.
  pr = path.project({4.0, 1.0});
  EXPECT_DOUBLE_EQ(pr.s, 4.0);
  EXPECT_DOUBLE_EQ(pr.distance, 1.0);
  // Beyond the start: the start point.
  EXPECT_DOUBLE_EQ(path.project({-2.0, 0.0}).distance, 2.0);
  EXPECT_DOUBLE_EQ(path.distanceTo({3.0, 5.0}), 1.0);
}

TEST(ReferencePath, TheProgressWindowStopsShortcutsOnAFoldedPath) {
  // A U-turn: (0,0) -> (4,0) -> (4,1) -> (0,1). The point (1, 0.6) is closest to the return
  // leg (distance 0.4, s = 4 + 1 + 3 = 8), but a robot that has only progressed to s = 1 must
  // be matched on the way out (distance 0.6, s = 1).
  const ReferencePath path({{0, 0}, {4, 0}, {4, 1}, {0, 1}});
  EXPECT_NEAR(path.project({1.0, 0.6}).s, 8.0, 1e-12);
  const auto pr = path.project({1.0, 0.6}, 0.0, 3.0);
  EXPECT_NEAR(pr.s, 1.0, 1e-12);
  EXPECT_NEAR(pr.distance, 0.6, 1e-12);
}

TEST(ReferencePath, SinglePointAndBadInput) {
  const ReferencePath p({{2, 2}});
  EXPECT_DOUBLE_EQ(p.length(), 0.0);
  EXPECT_DOUBLE_EQ(p.project({2, 3}).distance, 1.0);
  EXPECT_THROW(ReferencePath({}), std::invalid_argument);
  EXPECT_THROW(ReferencePath({{0, 0}, {std::nan(""), 1}}), std::invalid_argument);
}
