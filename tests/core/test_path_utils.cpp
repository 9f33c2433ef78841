// Polyline helpers and path metrics, on hand-worked paths.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "ofnav/map/distance_field.hpp"
#include "ofnav/map/occupancy_grid.hpp"
#include "ofnav/planning/path_metrics.hpp"
#include "ofnav/planning/path_utils.hpp"
#include "ofnav/random/rng.hpp"

using ofnav::Vec2;
using Points = std::vector<Vec2>;

namespace {
const double kPi = std::acos(-1.0);
}

// --- polylineLength -----------------------------------------------------------------------

TEST(PolylineLength, HandExamples) {
  EXPECT_EQ(ofnav::polylineLength({}), 0.0);
  EXPECT_EQ(ofnav::polylineLength({{1.0, 2.0}}), 0.0);
  EXPECT_DOUBLE_EQ(ofnav::polylineLength({{0, 0}, {3, 4}}), 5.0);                     // 3-4-5
  EXPECT_DOUBLE_EQ(ofnav::polylineLength({{0, 0}, {1, 0}, {1, 1}}), 2.0);             // 1 + 1
  EXPECT_DOUBLE_EQ(ofnav::polylineLength({{0, 0}, {1, 1}, {1, 1}}), std::sqrt(2.0));  // + 0
  EXPECT_NEAR(ofnav::polylineLength({{0, 0}, {0.2, 0.4}}), 0.447, 1e-3);  // sqrt(1+4)*0.2
}

// --- densify ------------------------------------------------------------------------------

TEST(Densify, SplitsIntoEqualParts) {
  // (0,0) -> (1,0) at spacing 0.3: ceil(1/0.3) = 4 equal parts of 0.25.
  const Points d = ofnav::densify({{0, 0}, {1, 0}}, 0.3);
  ASSERT_EQ(d.size(), 5u);
  for (int k = 0; k <= 4; ++k) {
    EXPECT_DOUBLE_EQ(d[k].x(), 0.25 * k);
    EXPECT_EQ(d[k].y(), 0.0);
  }
}

TEST(Densify, ExactMultipleAddsNoExtraPart) {
  // 0.3 / 0.1 = 2.9999999999999996 in floating point: still 3 parts, not 4.
  const Points d = ofnav::densify({{0, 0}, {0.3, 0}}, 0.1);
  ASSERT_EQ(d.size(), 4u);
  EXPECT_NEAR(d[1].x(), 0.1, 1e-15);
  EXPECT_NEAR(d[2].x(), 0.2, 1e-15);
  // Spacing 1 on a unit segment: the segment itself.
  EXPECT_EQ(ofnav::densify({{0, 0}, {0, 1}}, 1.0), (Points{{0, 0}, {0, 1}}));
  // Spacing larger than the segment: also unchanged.
  EXPECT_EQ(ofnav::densify({{0, 0}, {0, 1}}, 5.0), (Points{{0, 0}, {0, 1}}));
}

TEST(Densify, RefusesMoreThanTenMillionPointsPerSegment) {
  // 1 m at 1e-300 m once overflowed the int point count (a silently wrong path); at 0.99e-7 m
  // it asks for just over the 1e7 allowed.
  EXPECT_THROW(ofnav::densify({{0, 0}, {1, 0}}, 1e-300), std::invalid_argument);
  EXPECT_THROW(ofnav::densify({{0, 0}, {1, 0}}, 0.99e-7), std::invalid_argument);
  EXPECT_EQ(ofnav::densify({{0, 0}, {1, 0}}, 0.5).size(), 3u);
}

TEST(Densify, KeepsVerticesAndHandlesDegenerateInput) {
  EXPECT_TRUE(ofnav::densify({}, 0.1).empty());
  EXPECT_EQ(ofnav::densify({{2, 3}}, 0.1), (Points{{2, 3}}));
  // An L: (0,0) -> (0.5,0) [2 parts of 0.25 at spacing 0.3] -> (0.5,0.6) [2 parts of 0.3].
  const Points d = ofnav::densify({{0, 0}, {0.5, 0}, {0.5, 0.6}}, 0.3);
  ASSERT_EQ(d.size(), 5u);
  EXPECT_EQ(d[2], Vec2(0.5, 0));
  EXPECT_NEAR(d[1].x(), 0.25, 1e-15);
  EXPECT_NEAR(d[3].y(), 0.3, 1e-15);
  // A zero-length segment keeps its (repeated) vertex.
  EXPECT_EQ(ofnav::densify({{0, 0}, {0, 0}}, 0.1), (Points{{0, 0}, {0, 0}}));
}

TEST(Densify, PropertiesOnRandomPolylines) {
  ofnav::Rng rng(31337);
  for (int trial = 0; trial < 200; ++trial) {
    Points pts(static_cast<std::size_t>(rng.uniformInt(2, 8)));
    for (auto& p : pts) p = {rng.uniform(-5, 5), rng.uniform(-5, 5)};
    const double spacing = rng.uniform(0.01, 2.0);
    const Points d = ofnav::densify(pts, spacing);
    // Same length (points are on the segments), consecutive points no more than `spacing`
    // apart, and every vertex present in order, each segment split into ceil(len/spacing)
    // equal parts.
    EXPECT_NEAR(ofnav::polylineLength(d), ofnav::polylineLength(pts), 1e-9);
    std::size_t j = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (i > 0) {
        const double len = (pts[i] - pts[i - 1]).norm();
        const auto parts = static_cast<std::size_t>(std::ceil(len / spacing));
        for (std::size_t k = 1; k <= parts; ++k) {
          ASSERT_LT(j + k, d.size());
          EXPECT_NEAR((d[j + k] - d[j + k - 1]).norm(), len / parts, 1e-9);
          EXPECT_LE((d[j + k] - d[j + k - 1]).norm(), spacing + 1e-12);
        }
        j += parts;
      }
      ASSERT_LT(j, d.size());
      EXPECT_EQ(d[j], pts[i]) << "trial " << trial << " vertex " << i;
    }
    EXPECT_EQ(j + 1, d.size());
  }
}

TEST(Densify, InvalidSpacingThrows) {
  const Points p{{0, 0}, {1, 0}};
  EXPECT_THROW(ofnav::densify(p, 0.0), std::invalid_argument);
  EXPECT_THROW(ofnav::densify(p, -0.1), std::invalid_argument);
  EXPECT_THROW(ofnav::densify(p, std::nan("")), std::invalid_argument);
  EXPECT_THROW(ofnav::densify(p, std::numeric_limits<double>::infinity()), std::invalid_argument);
}

// --- headingChanges -----------------------------------------------------------------------

TEST(HeadingChanges, HandExamples) {
  EXPECT_TRUE(ofnav::headingChanges({}).empty());
  EXPECT_TRUE(ofnav::headingChanges({{0, 0}, {1, 0}}).empty());  // one segment, no vertex
  // Left turn of 90 deg, then right turn of 45 deg.
  const auto c = ofnav::headingChanges({{0, 0}, {1, 0}, {1, 1}, {2, 2}});
  ASSERT_EQ(c.size(), 2u);
  EXPECT_NEAR(c[0], kPi / 2, 1e-12);
  EXPECT_NEAR(c[1], -kPi / 4, 1e-12);
  // Straight: exactly zero.
  const auto s = ofnav::headingChanges({{0, 0}, {1, 0}, {2, 0}});
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0], 0.0);
}

TEST(HeadingChanges, ZeroLengthSegmentsAreSkipped) {
  // The repeated (1,0) gives no heading; the turn is measured between the real segments.
  const auto c = ofnav::headingChanges({{0, 0}, {1, 0}, {1, 0}, {1, 0}, {1, 1}});
  ASSERT_EQ(c.size(), 1u);
  EXPECT_NEAR(c[0], kPi / 2, 1e-12);
  // Leading and trailing repeats.
  const auto d = ofnav::headingChanges({{0, 0}, {0, 0}, {0, 1}, {-1, 1}, {-1, 1}});
  ASSERT_EQ(d.size(), 1u);
  EXPECT_NEAR(d[0], kPi / 2, 1e-12);  // from +y (pi/2) to -x (pi)
  EXPECT_TRUE(ofnav::headingChanges({{1, 1}, {1, 1}, {1, 1}}).empty());
}

TEST(HeadingChanges, WrapsAroundPlusMinusPi) {
  // Heading 3pi/4 (up-left) then -3pi/4 (down-left): raw difference -3pi/2, i.e. a left turn
  // of +pi/2 through the -x axis.
  const auto c = ofnav::headingChanges({{0, 0}, {-1, 1}, {-2, 0}});
  ASSERT_EQ(c.size(), 1u);
  EXPECT_NEAR(c[0], kPi / 2, 1e-12);
  // And back: -3pi/4 then 3pi/4 is a right turn of -pi/2.
  const auto d = ofnav::headingChanges({{0, 0}, {-1, -1}, {-2, 0}});
  ASSERT_EQ(d.size(), 1u);
  EXPECT_NEAR(d[0], -kPi / 2, 1e-12);
  // A small turn across the -x axis: 179 deg -> -179 deg is +2 deg.
  const double a = 179.0 * kPi / 180.0;
  const auto e = ofnav::headingChanges({{0, 0},
                                        {std::cos(a), std::sin(a)},
                                        {std::cos(a) + std::cos(-a), std::sin(a) + std::sin(-a)}});
  ASSERT_EQ(e.size(), 1u);
  EXPECT_NEAR(e[0], 2.0 * kPi / 180.0, 1e-9);
  // U-turns are +pi, in (-pi, pi], whichever way round.
  const auto u1 = ofnav::headingChanges({{0, 0}, {1, 0}, {0, 0}});
  const auto u2 = ofnav::headingChanges({{0, 0}, {-1, 0}, {0, 0}});
  ASSERT_EQ(u1.size(), 1u);
  ASSERT_EQ(u2.size(), 1u);
  EXPECT_NEAR(u1[0], kPi, 1e-12);
  EXPECT_NEAR(u2[0], kPi, 1e-12);
  EXPECT_GT(u2[0], 0.0);
}

// --- computePathMetrics -------------------------------------------------------------------

TEST(PathMetrics, HandWorkedPathOnATinyMap) {
  // 5x3 at 1 m/cell, no border, blocked (2,2): the square [2,3] x [2,3]. The exact distance
  // from a point to it is hypot(gap in x, gap in y):
  //   (0.5,0.5): hypot(1.5, 1.5) = 2.1213   (1.5,0.5): hypot(0.5, 1.5) = 1.5811
  //   (2.5,0.5): hypot(0, 1.5) = 1.5         (3.5,0.5): hypot(0.5, 1.5) = 1.5811
  //   (3.5,1.5): hypot(0.5, 0.5) = 0.7071
  ofnav::OccupancyGrid g(5, 3, 1.0);
  g.set({2, 2}, ofnav::CellState::Occupied);
  const ofnav::DistanceField field(g, {ofnav::UnknownCells::Occupied, false});
  ofnav::PlanResult r;
  r.status = ofnav::PlanStatus::Success;
  r.path.waypoints = {{0.5, 0.5}, {3.5, 0.5}, {3.5, 1.5}};
  r.path.dense = {{0.5, 0.5}, {1.5, 0.5}, {2.5, 0.5}, {3.5, 0.5}, {3.5, 1.5}};
  r.stats.expansions = 17;
  r.stats.time_s = 0.25;
  const auto m = ofnav::computePathMetrics(r, field);
  EXPECT_DOUBLE_EQ(m.length_m, 4.0);  // 3 + 1
  EXPECT_EQ(m.waypoints, 3u);
  EXPECT_EQ(m.turns, 1u);
  EXPECT_NEAR(m.total_heading_change_rad, kPi / 2, 1e-12);
  EXPECT_NEAR(m.max_heading_change_rad, kPi / 2, 1e-12);
  EXPECT_NEAR(m.min_clearance_m, std::sqrt(0.5), 1e-12);  // 0.7071 at (3.5, 1.5)
  const double mean = (std::sqrt(4.5) + 2 * std::sqrt(2.5) + 1.5 + std::sqrt(0.5)) / 5.0;
  EXPECT_NEAR(m.mean_clearance_m, mean, 1e-12);
  EXPECT_NEAR(m.mean_clearance_m, 1.4981, 1e-4);  // (2.1213 + 2*1.5811 + 1.5 + 0.7071) / 5
  EXPECT_EQ(m.expansions, 17u);
  EXPECT_EQ(m.planning_time_s, 0.25);
}

TEST(PathMetrics, TurnsAndHeadingTotals) {
  // (0,0) (1,0) (1,1) (2,2): +90 deg then -45 deg: 2 turns, total 135 deg, max 90 deg,
  // length 1 + 1 + sqrt(2). The collinear vertex of (0,0) (1,0) (2,0) is no turn.
  ofnav::OccupancyGrid g(10, 10, 0.5);
  const ofnav::DistanceField field(g);
  ofnav::PlanResult r;
  r.status = ofnav::PlanStatus::Success;
  r.path.waypoints = {{0, 0}, {1, 0}, {1, 1}, {2, 2}};
  const auto m = ofnav::computePathMetrics(r, field);
  EXPECT_EQ(m.turns, 2u);
  EXPECT_NEAR(m.total_heading_change_rad, 3 * kPi / 4, 1e-12);
  EXPECT_NEAR(m.max_heading_change_rad, kPi / 2, 1e-12);
  EXPECT_NEAR(m.length_m, 2 + std::sqrt(2.0), 1e-12);
  // Empty dense: the clearance samples are the waypoints. (0,0) is the lower-left map corner,
  // on the blocked border: distance 0.
  EXPECT_EQ(m.min_clearance_m, 0.0);
  r.path.waypoints = {{0, 0}, {1, 0}, {2, 0}};
  const auto s = ofnav::computePathMetrics(r, field);
  EXPECT_EQ(s.turns, 0u);
  EXPECT_EQ(s.total_heading_change_rad, 0.0);
  EXPECT_EQ(s.max_heading_change_rad, 0.0);
}

TEST(PathMetrics, FailedResultGivesZerosAndItsStatistics) {
  ofnav::OccupancyGrid g(4, 4, 0.5);
  const ofnav::DistanceField field(g);
  ofnav::PlanResult r;
  r.status = ofnav::PlanStatus::NoPath;
  r.path.waypoints = {{0.5, 0.5}, {1.5, 1.5}};  // ignored
  r.stats.expansions = 12;
  r.stats.time_s = 0.5;
  const auto m = ofnav::computePathMetrics(r, field);
  EXPECT_EQ(m.length_m, 0.0);
  EXPECT_EQ(m.waypoints, 0u);
  EXPECT_EQ(m.turns, 0u);
  EXPECT_EQ(m.min_clearance_m, 0.0);
  EXPECT_EQ(m.mean_clearance_m, 0.0);
  EXPECT_EQ(m.expansions, 12u);
  EXPECT_EQ(m.planning_time_s, 0.5);
}
