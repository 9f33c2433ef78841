// World <-> cell conversion in the ROS convention, with its edge cases pinned down.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "ofnav/map/occupancy_grid.hpp"

using ofnav::Cell;
using ofnav::CellState;
using ofnav::OccupancyGrid;
using ofnav::Pose2;
using ofnav::Vec2;

TEST(OccupancyGrid, RejectsInvalidGeometry) {
  EXPECT_THROW(OccupancyGrid(0, 5, 0.2), std::invalid_argument);
  EXPECT_THROW(OccupancyGrid(5, -1, 0.2), std::invalid_argument);
  EXPECT_THROW(OccupancyGrid(5, 5, 0.0), std::invalid_argument);
  EXPECT_THROW(OccupancyGrid(5, 5, std::nan("")), std::invalid_argument);
  EXPECT_THROW(OccupancyGrid(5, 5, 0.2, Pose2{std::numeric_limits<double>::infinity(), 0, 0}),
               std::invalid_argument);
  // kMaxGridCells = 2^25: 8192 x 4096 is the limit itself, one row more is refused.
  EXPECT_NO_THROW(OccupancyGrid(8192, 4096, 0.2));
  EXPECT_THROW(OccupancyGrid(8192, 4097, 0.2), std::invalid_argument);
  EXPECT_THROW(OccupancyGrid(1 << 30, 1 << 30, 0.2), std::invalid_argument);  // no overflow
}

TEST(OccupancyGrid, CellCentreFollowsRosConvention) {
  // Origin (1, 2) is the lower-left corner of cell (0,0); at 0.2 m/cell the centre of cell
  // (3, 4) is (1 + 3.5*0.2, 2 + 4.5*0.2) = (1.7, 2.9).
  OccupancyGrid g(10, 8, 0.2, Pose2{1.0, 2.0, 0.0});
  const Vec2 c = g.cellCenter({3, 4});
  EXPECT_NEAR(c.x(), 1.7, 1e-12);
  EXPECT_NEAR(c.y(), 2.9, 1e-12);
  EXPECT_EQ(g.worldToCell(c), Cell({3, 4}));
}

TEST(OccupancyGrid, PointsOnCellBordersBelongToTheUpperRightCell) {
  OccupancyGrid g(10, 10, 0.2);
  // x = 0.6 is the border between cells 2 and 3 (0.6 / 0.2 = 3, computed as 2.9999999999999996
  // in floating point); cells are half-open [c, c+1), so it is cell 3.
  EXPECT_EQ(g.worldToCell({0.6, 0.0}), Cell({3, 0}));
  EXPECT_EQ(g.worldToCell({0.4, 0.4}), Cell({2, 2}));
  // The origin itself is the lower-left corner of cell (0,0).
  EXPECT_EQ(g.worldToCell({0.0, 0.0}), Cell({0, 0}));
  // Just below a border stays in the lower cell.
  EXPECT_EQ(g.worldToCell({0.6 - 1e-6, 0.2 - 1e-6}), Cell({2, 0}));
}

TEST(OccupancyGrid, OutsideTheMapIsNullopt) {
  OccupancyGrid g(10, 5, 0.2);              // covers [0, 2) x [0, 1)
  EXPECT_FALSE(g.worldToCell({2.0, 0.5}));  // right edge is outside (half-open)
  EXPECT_FALSE(g.worldToCell({0.5, 1.0}));  // top edge is outside
  EXPECT_TRUE(g.worldToCell({1.999, 0.999}));
  EXPECT_FALSE(g.worldToCell({-1e-9 * 0 - 0.001, 0.5}));  // just left of the origin
  EXPECT_FALSE(g.worldToCell({0.5, -0.3}));
  EXPECT_FALSE(g.worldToCell({std::nan(""), 0.5}));
  EXPECT_FALSE(g.worldToCell({std::numeric_limits<double>::infinity(), 0.5}));
}

TEST(OccupancyGrid, NegativeOriginAndCoordinates) {
  // Origin (-10, -10): the world point (-9.9, -9.7) is 0.1 m right and 0.3 m up of the corner,
  // i.e. grid coordinates (0.5, 1.5) -> cell (0, 1).
  OccupancyGrid g(100, 100, 0.2, Pose2{-10.0, -10.0, 0.0});
  EXPECT_EQ(g.worldToCell({-9.9, -9.7}), Cell({0, 1}));
  EXPECT_FALSE(g.worldToCell({-10.1, -9.7}));
  // -0.05 m: 9.95 m from the corner = 49.75 cells -> cell 49.
  EXPECT_EQ(g.worldToCell({-0.05, -0.05}), Cell({49, 49}));
}

TEST(OccupancyGrid, RotatedOriginRotatesAboutTheOrigin) {
  // Yaw 90 deg: the map's +col axis points along world +y and +row along world -x.
  const double half_pi = std::acos(0.0);
  OccupancyGrid g(10, 10, 0.5, Pose2{2.0, 1.0, half_pi});
  // Centre of cell (1, 0): grid (1.5, 0.5) -> map frame (0.75, 0.25) -> rotated by +90 deg:
  // (-0.25, 0.75) -> world (2 - 0.25, 1 + 0.75) = (1.75, 1.75).
  const Vec2 c = g.cellCenter({1, 0});
  EXPECT_NEAR(c.x(), 1.75, 1e-12);
  EXPECT_NEAR(c.y(), 1.75, 1e-12);
  EXPECT_EQ(g.worldToCell(c), Cell({1, 0}));
  // Nav2's own test map uses yaw = 1.0 rad; round trips hold for every cell.
  OccupancyGrid n(7, 5, 0.05, Pose2{-3.0, 4.0, 1.0});
  for (int r = 0; r < 5; ++r)
    for (int col = 0; col < 7; ++col)
      EXPECT_EQ(n.worldToCell(n.cellCenter({col, r})), Cell({col, r}));
  // A point that is inside the unrotated footprint but outside the rotated one.
  EXPECT_FALSE(g.worldToCell({2.5, 1.5}));  // map frame (0.5, -0.5): below row 0
}

TEST(OccupancyGrid, WorldGridRoundTrip) {
  OccupancyGrid g(40, 30, 0.2, Pose2{-1.3, 0.7, -0.4});
  for (double x = -2.0; x < 8.0; x += 0.37) {
    for (double y = -2.0; y < 8.0; y += 0.41) {
      const Vec2 back = g.gridToWorld(g.worldToGrid({x, y}));
      EXPECT_NEAR(back.x(), x, 1e-12);
      EXPECT_NEAR(back.y(), y, 1e-12);
    }
  }
}

TEST(OccupancyGrid, CountsAndBlockedMaskHonourUnknownPolicy) {
  OccupancyGrid g(3, 1, 1.0);
  g.set({0, 0}, CellState::Free);
  g.set({1, 0}, CellState::Occupied);
  g.set({2, 0}, CellState::Unknown);
  const auto c = g.counts();
  EXPECT_EQ(c.free, 1u);
  EXPECT_EQ(c.occupied, 1u);
  EXPECT_EQ(c.unknown, 1u);
  EXPECT_EQ(g.blockedMask(ofnav::UnknownCells::Occupied), (std::vector<std::uint8_t>{0, 1, 1}));
  EXPECT_EQ(g.blockedMask(ofnav::UnknownCells::Free), (std::vector<std::uint8_t>{0, 1, 0}));
  EXPECT_TRUE(g.isBlocked({2, 0}));
  EXPECT_FALSE(g.isBlocked({2, 0}, ofnav::UnknownCells::Free));
}
