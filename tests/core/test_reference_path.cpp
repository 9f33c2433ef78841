// The reference polyline: arc length, projection (with a progress window) and look-ahead.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "ofnav/control/reference_path.hpp"
#include "ofnav/random/rng.hpp"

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

// distanceTo() skips runs of segments by their bounding boxes; it must give the full scan's
// value, project(p).distance, to the last bit, on long folded paths and on points anywhere.
TEST(ReferencePath, DistanceToIsBitIdenticalToTheFullProjection) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    ofnav::Rng r(seed * 104729);
    std::vector<ofnav::Vec2> pts{{r.uniform(-5.0, 5.0), r.uniform(-5.0, 5.0)}};
    const int n = static_cast<int>(r.uniformInt(2, 700));
    for (int i = 1; i < n; ++i) {  // a random walk: it folds back and crosses itself
      const double a = r.uniform(-3.1416, 3.1416), step = r.uniform(0.0, 0.3);
      pts.push_back(pts.back() + step * ofnav::Vec2(std::cos(a), std::sin(a)));
    }
    const ofnav::ReferencePath path(pts);
    for (int k = 0; k < 400; ++k) {
      const ofnav::Vec2 p{r.uniform(-15.0, 15.0), r.uniform(-15.0, 15.0)};
      EXPECT_EQ(path.distanceTo(p), path.project(p).distance) << "seed " << seed << " k " << k;
    }
    // On the path's own vertices the distance is 0.
    for (std::size_t i = 0; i < path.points().size(); i += 37) {
      EXPECT_EQ(path.distanceTo(path.points()[i]), 0.0);
    }
  }
}
