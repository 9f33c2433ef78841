// Exact Euclidean distance transform: hand-worked grids, border and unknown-cell policies, the
// 1-D transform, exactness against a brute-force search, and the clearance fields.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "ofnav/map/distance_field.hpp"
#include "ofnav/map/occupancy_grid.hpp"
#include "ofnav/random/rng.hpp"

using ofnav::Cell;
using ofnav::CellState;
using ofnav::DistanceField;
using ofnav::DistanceFieldOptions;
using ofnav::distanceTransform1d;
using ofnav::OccupancyGrid;
using ofnav::Pose2;
using ofnav::Rng;
using ofnav::UnknownCells;
using ofnav::Vec2;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

DistanceFieldOptions noBorder() {
  return DistanceFieldOptions{UnknownCells::Occupied, false};
}

// Brute force: centre-to-centre distance [m] to the nearest blocked cell, where with a blocked
// border every cell outside the map counts as blocked (the nearest such cell from (c, r) is the
// one straight across the nearest map edge, min(c+1, W-c, r+1, H-r) cells away).
double bruteDistance(const OccupancyGrid& g, Cell c, const DistanceFieldOptions& o) {
  long long best = std::numeric_limits<long long>::max();
  for (int r = 0; r < g.height(); ++r) {
    for (int col = 0; col < g.width(); ++col) {
      if (!g.isBlocked({col, r}, o.unknown)) continue;
      const long long dx = col - c.col, dy = r - c.row;
      best = std::min(best, dx * dx + dy * dy);
    }
  }
  if (o.border_is_obstacle) {
    const long long e = std::min({c.col + 1, g.width() - c.col, c.row + 1, g.height() - c.row});
    best = std::min(best, e * e);
  }
  if (best == std::numeric_limits<long long>::max()) return kInf;
  return std::sqrt(static_cast<double>(best)) * g.resolution();
}

}  // namespace

// --- distanceTransform1d ------------------------------------------------------------------

TEST(DistanceTransform1d, HandArrays) {
  // Sites (f = 0) at 1 and 5 of 7: d[q] = min((q-1)^2, (q-5)^2) = 1 0 1 4 1 0 1.
  const std::vector<double> f{kInf, 0, kInf, kInf, kInf, 0, kInf};
  std::vector<double> d(7), z(8);
  std::vector<int> v(7);
  distanceTransform1d(f.data(), 7, d.data(), v.data(), z.data());
  EXPECT_EQ(d, (std::vector<double>{1, 0, 1, 4, 1, 0, 1}));
}

TEST(DistanceTransform1d, NonZeroSampledValues) {
  // f = 3 4 0 9 1: d[q] = min_p (q-p)^2 + f[p]
  // q=0: min(3, 1+4, 4+0, 9+9, 16+1) = 3
  // q=1: min(1+3, 4, 1+0, ...) = 1
  // q=2: 0;  q=3: min(1+0, 9, 0+1... f[4]=1 at distance 1 -> 2) = 1
  // q=4: min(4+0, 1+9, 0+1) = 1
  const std::vector<double> f{3, 4, 0, 9, 1};
  std::vector<double> d(5), z(6);
  std::vector<int> v(5);
  distanceTransform1d(f.data(), 5, d.data(), v.data(), z.data());
  EXPECT_EQ(d, (std::vector<double>{3, 1, 0, 1, 1}));
}

TEST(DistanceTransform1d, AllInfinityStaysInfinity) {
  const std::vector<double> f(6, kInf);
  std::vector<double> d(6, 0.0), z(7);
  std::vector<int> v(6);
  distanceTransform1d(f.data(), 6, d.data(), v.data(), z.data());
  for (double x : d) EXPECT_EQ(x, kInf);
}

TEST(DistanceTransform1d, SingleSite) {
  // One site at 3 of 6: d[q] = (q-3)^2 = 9 4 1 0 1 4.
  const std::vector<double> f{kInf, kInf, kInf, 0, kInf, kInf};
  std::vector<double> d(6), z(7);
  std::vector<int> v(6);
  distanceTransform1d(f.data(), 6, d.data(), v.data(), z.data());
  EXPECT_EQ(d, (std::vector<double>{9, 4, 1, 0, 1, 4}));
  // n = 1 with a site and without one.
  double one = 0.0, d1 = -1.0, z1[2];
  int v1[1];
  distanceTransform1d(&one, 1, &d1, v1, z1);
  EXPECT_EQ(d1, 0.0);
  const double inf1 = kInf;
  distanceTransform1d(&inf1, 1, &d1, v1, z1);
  EXPECT_EQ(d1, kInf);
}

TEST(DistanceTransform1d, MatchesBruteForceOnRandomArrays) {
  Rng rng(20240601);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = static_cast<int>(rng.uniformInt(1, 40));
    std::vector<double> f(n);
    for (double& x : f)
      x = rng.uniform01() < 0.3 ? kInf : static_cast<double>(rng.uniformInt(0, 50));
    std::vector<double> d(n), z(n + 1);
    std::vector<int> v(n);
    distanceTransform1d(f.data(), n, d.data(), v.data(), z.data());
    for (int q = 0; q < n; ++q) {
      double best = kInf;
      for (int p = 0; p < n; ++p) best = std::min(best, (q - p) * (q - p) + f[p]);
      ASSERT_EQ(d[q], best) << "trial " << trial << " q " << q;
    }
  }
}

// --- DistanceField: hand-worked grids -----------------------------------------------------

TEST(DistanceField, SingleObstacleWithoutBorder) {
  // 9x7 at 0.2 m/cell, one blocked cell at (4, 3): distance at offset (dx, dy) cells is
  // sqrt(dx^2 + dy^2) * 0.2.
  OccupancyGrid g(9, 7, 0.2);
  g.set({4, 3}, CellState::Occupied);
  const DistanceField f(g, noBorder());
  EXPECT_EQ(f.distance({4, 3}), 0.0);
  EXPECT_NEAR(f.distance({5, 3}), 0.2, 1e-12);    // sqrt(1^2+0^2)*0.2
  EXPECT_NEAR(f.distance({5, 4}), 0.2828, 1e-4);  // sqrt(1^2+1^2)*0.2
  EXPECT_NEAR(f.distance({5, 5}), 0.447, 1e-3);   // sqrt(1^2+2^2)*0.2
  EXPECT_NEAR(f.distance({0, 0}), 1.0, 1e-12);    // sqrt(4^2+3^2)*0.2 = 5*0.2
  EXPECT_NEAR(f.distance({8, 6}), 1.0, 1e-12);    // sqrt(4^2+3^2)*0.2
  EXPECT_NEAR(f.distance({1, 3}), 0.6, 1e-12);    // 3*0.2
  EXPECT_NEAR(f.distance({4, 0}), 0.6, 1e-12);    // 3*0.2
  EXPECT_TRUE(f.isBlocked({4, 3}));
  EXPECT_FALSE(f.isBlocked({4, 4}));
  EXPECT_EQ(f.width(), 9);
  EXPECT_EQ(f.height(), 7);
  EXPECT_DOUBLE_EQ(f.resolution(), 0.2);
}

TEST(DistanceField, TwoObstaclesNearestWins) {
  // 10x1 at 0.5 m/cell, blocked at 0 and 9: cell 3 -> min(3, 6) = 3 cells = 1.5 m;
  // cell 6 -> min(6, 3) = 1.5 m; cell 4 -> min(4, 5) = 2 m.
  OccupancyGrid g(10, 1, 0.5);
  g.set({0, 0}, CellState::Occupied);
  g.set({9, 0}, CellState::Occupied);
  const DistanceField f(g, noBorder());
  EXPECT_DOUBLE_EQ(f.distance({3, 0}), 1.5);
  EXPECT_DOUBLE_EQ(f.distance({6, 0}), 1.5);
  EXPECT_DOUBLE_EQ(f.distance({4, 0}), 2.0);
  EXPECT_DOUBLE_EQ(f.distance({5, 0}), 2.0);
}

TEST(DistanceField, BorderIsAWallJustOutsideTheMap) {
  // Empty 7x7 at 0.2 with a blocked border: the virtual wall is one cell outside each edge.
  OccupancyGrid g(7, 7, 0.2);
  const DistanceField f(g);  // border_is_obstacle defaults to true
  EXPECT_TRUE(f.options().border_is_obstacle);
  EXPECT_NEAR(f.distance({3, 3}), 0.8, 1e-12);  // 4 cells to col -1 (and to col 7) = 4*0.2
  EXPECT_NEAR(f.distance({0, 0}), 0.2, 1e-12);  // 1 cell to col -1 / row -1
  EXPECT_NEAR(f.distance({1, 2}), 0.4, 1e-12);  // min(1+1, 2+1) cells = 2*0.2
  EXPECT_NEAR(f.distance({6, 3}), 0.2, 1e-12);  // 1 cell to col 7
  // Never diagonal to the corner: the whole ring outside is blocked, so the straight way out
  // is nearest. Cell (1,1): 2 cells, not sqrt(2^2+2^2).
  EXPECT_NEAR(f.distance({1, 1}), 0.4, 1e-12);
}

TEST(DistanceField, BorderInAOneRowMapIsOneCellAway) {
  // Empty 5x1 at 0.2 with a blocked border. The middle cell (2, 0) is 3 cells from the virtual
  // walls at col -1 and col 5, but the rows just below (row -1) and above (row 1) are outside
  // the map too, so every cell is exactly 1 cell = 0.2 m from the border.
  OccupancyGrid g(5, 1, 0.2);
  const DistanceField f(g);
  for (int c = 0; c < 5; ++c) EXPECT_NEAR(f.distance({c, 0}), 0.2, 1e-12) << c;
  // Without the border the map is empty: +inf everywhere.
  const DistanceField open(g, noBorder());
  for (int c = 0; c < 5; ++c) EXPECT_EQ(open.distance({c, 0}), kInf) << c;
}

TEST(DistanceField, BorderOnlyChangesDistancesNearTheEdge) {
  // 11x11 at 0.2 with one blocked cell at the centre (5,5): without the border, cell (0,5)
  // is 5 cells away = 1.0 m; with it, 1 cell = 0.2 m. The centre's neighbour is 0.2 either way.
  OccupancyGrid g(11, 11, 0.2);
  g.set({5, 5}, CellState::Occupied);
  const DistanceField with(g);
  const DistanceField without(g, noBorder());
  EXPECT_NEAR(without.distance({0, 5}), 1.0, 1e-12);    // 5*0.2
  EXPECT_NEAR(with.distance({0, 5}), 0.2, 1e-12);       // 1*0.2
  EXPECT_NEAR(with.distance({2, 5}), 0.6, 1e-12);       // min(3 to the centre, 3 to col -1)*0.2
  EXPECT_NEAR(without.distance({2, 5}), 0.6, 1e-12);    // 3*0.2
  EXPECT_NEAR(without.distance({0, 0}), 1.4142, 1e-4);  // sqrt(5^2+5^2)*0.2
  EXPECT_NEAR(with.distance({6, 5}), 0.2, 1e-12);
  EXPECT_NEAR(without.distance({6, 5}), 0.2, 1e-12);
}

TEST(DistanceField, EmptyMapWithoutBorderIsInfinite) {
  OccupancyGrid g(6, 4, 0.2);
  const DistanceField f(g, noBorder());
  for (double d : f.distances()) EXPECT_EQ(d, kInf);
  EXPECT_EQ(f.clearance({2, 2}), kInf);
  EXPECT_EQ(f.clearanceAt({0.5, 0.5}), kInf);
}

TEST(DistanceField, UnknownCellsBlockedOrFreePerOptions) {
  // 7x1 at 0.5 without a border; cell 0 occupied, cell 6 unknown. Cell 4:
  //  - unknown blocked: min(4, 2) cells = 2*0.5 = 1.0 m
  //  - unknown free:    4 cells = 4*0.5 = 2.0 m
  OccupancyGrid g(7, 1, 0.5);
  g.set({0, 0}, CellState::Occupied);
  g.set({6, 0}, CellState::Unknown);
  const DistanceField blocked(g, DistanceFieldOptions{UnknownCells::Occupied, false});
  const DistanceField free(g, DistanceFieldOptions{UnknownCells::Free, false});
  EXPECT_DOUBLE_EQ(blocked.distance({4, 0}), 1.0);
  EXPECT_DOUBLE_EQ(free.distance({4, 0}), 2.0);
  EXPECT_TRUE(blocked.isBlocked({6, 0}));
  EXPECT_FALSE(free.isBlocked({6, 0}));
  EXPECT_EQ(blocked.distance({6, 0}), 0.0);
  EXPECT_DOUBLE_EQ(free.distance({6, 0}), 3.0);  // 6 cells * 0.5
  EXPECT_EQ(blocked.blockedMask(), (std::vector<std::uint8_t>{1, 0, 0, 0, 0, 0, 1}));
  EXPECT_EQ(free.blockedMask(), (std::vector<std::uint8_t>{1, 0, 0, 0, 0, 0, 0}));
}

// --- DistanceField: exactness -------------------------------------------------------------

TEST(DistanceField, ExactAgainstBruteForceOnRandomGrids) {
  // 60 grids, sizes 1..40 x 1..40, densities 0..0.6, with and without a border and with both
  // unknown-cell policies. The EDT must match the O(n^2) nearest-blocked-cell search exactly
  // (both are sqrt of the same integer squared distance times res).
  Rng rng(7);
  int grids = 0;
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    Rng r = rng.split(seed);
    const int w = static_cast<int>(r.uniformInt(1, 40));
    const int h = static_cast<int>(r.uniformInt(1, 40));
    const double density = r.uniform(0.0, 0.6);
    const double res = r.uniform(0.05, 1.0);
    OccupancyGrid g(w, h, res);
    for (auto& s : g.cells()) {
      const double u = r.uniform01();
      s = u < density         ? CellState::Occupied
          : u < density * 1.3 ? CellState::Unknown
                              : CellState::Free;
    }
    const DistanceFieldOptions o{seed % 3 == 0 ? UnknownCells::Free : UnknownCells::Occupied,
                                 seed % 2 == 0};
    const DistanceField f(g, o);
    for (int row = 0; row < h; ++row) {
      for (int col = 0; col < w; ++col) {
        const double expected = bruteDistance(g, {col, row}, o);
        const double got = f.distance({col, row});
        if (expected == kInf) {
          ASSERT_EQ(got, kInf) << "seed " << seed;
        } else {
          ASSERT_NEAR(got, expected, 1e-9)
              << "seed " << seed << " cell " << col << "," << row << " size " << w << "x" << h;
        }
        ASSERT_EQ(f.isBlocked({col, row}), g.isBlocked({col, row}, o.unknown));
      }
    }
    ++grids;
  }
  EXPECT_EQ(grids, 60);
}

// --- clearance() and clearanceAt() ----------------------------------------------------------

TEST(DistanceField, ClearanceIsDistanceMinusHalfACell) {
  OccupancyGrid g(9, 7, 0.2);
  g.set({4, 3}, CellState::Occupied);
  const DistanceField f(g, noBorder());
  EXPECT_NEAR(f.clearance({4, 3}), -0.1, 1e-12);  // blocked: -res/2
  EXPECT_NEAR(f.clearance({5, 3}), 0.1, 1e-12);   // 0.2 - 0.1
  EXPECT_NEAR(f.clearance({6, 3}), 0.3, 1e-12);   // 0.4 - 0.1
  EXPECT_NEAR(f.clearance({5, 5}), 0.347, 1e-3);  // sqrt(5)*0.2 - 0.1
  for (int r = 0; r < 7; ++r)
    for (int c = 0; c < 9; ++c)
      EXPECT_NEAR(f.clearance({c, r}), f.isBlocked({c, r}) ? -0.1 : f.distance({c, r}) - 0.1,
                  1e-15);
}

TEST(DistanceField, ClearanceOutsideTheMap) {
  OccupancyGrid g(5, 5, 0.2);
  g.set({2, 2}, CellState::Occupied);
  // With a border: outside is blocked -> -res/2.
  const DistanceField with(g);
  EXPECT_NEAR(with.clearance({-1, 2}), -0.1, 1e-12);
  EXPECT_NEAR(with.clearance({5, 0}), -0.1, 1e-12);
  EXPECT_NEAR(with.clearance({2, 7}), -0.1, 1e-12);
  // Without: the nearest cell inside. (-3, 0) -> (0, 0): sqrt(2^2+2^2)*0.2 - 0.1.
  const DistanceField without(g, noBorder());
  EXPECT_NEAR(without.clearance({-3, 0}), std::sqrt(8.0) * 0.2 - 0.1, 1e-12);
  EXPECT_NEAR(without.clearance({2, -4}), 0.3, 1e-12);  // -> (2, 0): 2*0.2 - 0.1
}

TEST(DistanceField, ClearanceAtIsZeroOnTheFaceOfABlockedCell) {
  // A vertical wall in column 4 of a 9x6 map at 0.25 m/cell (exact in binary, so the face
  // x = 4*0.25 = 1.0 m is hit exactly). Every cell of column 3 is exactly 1 cell from the wall
  // (clearance 0.25 - 0.125 = +0.125), the wall has -0.125, so the bilinear interpolation is
  // exactly 0 half-way between their centres, at any height between row centres.
  OccupancyGrid g(9, 6, 0.25);
  for (int r = 0; r < 6; ++r) g.set({4, r}, CellState::Occupied);
  for (bool border : {true, false}) {
    const DistanceField f(g, DistanceFieldOptions{UnknownCells::Occupied, border});
    for (double y = 0.125; y <= 1.375; y += 0.0625) {
      EXPECT_EQ(f.clearanceAt({1.0, y}), 0.0) << "y " << y;   // left face of the wall
      EXPECT_EQ(f.clearanceAt({1.25, y}), 0.0) << "y " << y;  // right face (column 5 is free)
    }
    // Inside the wall it is negative, a quarter-cell in front of it it is +res/4 * ... :
    // 0.75*0.125 + 0.25*(-0.125) = 0.0625 at x = 0.9375 (a quarter cell left of the face).
    EXPECT_DOUBLE_EQ(f.clearanceAt({0.9375, 0.625}), 0.0625);
    EXPECT_LT(f.clearanceAt({1.125, 0.625}), 0.0);  // wall centre: -0.125
    EXPECT_DOUBLE_EQ(f.clearanceAt({1.125, 0.625}), -0.125);
  }
  // At 0.2 m/cell the face coordinate is not exact in binary: 0 within rounding error.
  OccupancyGrid g2(9, 6, 0.2);
  for (int r = 0; r < 6; ++r) g2.set({4, r}, CellState::Occupied);
  const DistanceField f2(g2);
  for (double y = 0.1; y <= 1.1; y += 0.05) EXPECT_NEAR(f2.clearanceAt({0.8, y}), 0.0, 1e-12);
}

TEST(DistanceField, ClearanceAtEqualsClearanceAtCellCentres) {
  Rng rng(99);
  for (int trial = 0; trial < 10; ++trial) {
    const int w = static_cast<int>(rng.uniformInt(2, 20));
    const int h = static_cast<int>(rng.uniformInt(2, 20));
    OccupancyGrid g(w, h, 0.2, Pose2{rng.uniform(-5, 5), rng.uniform(-5, 5), 0.0});
    for (auto& s : g.cells()) s = rng.uniform01() < 0.2 ? CellState::Occupied : CellState::Free;
    const bool border = trial % 2 == 0;
    const DistanceField f(g, DistanceFieldOptions{UnknownCells::Occupied, border});
    for (int r = 0; r < h; ++r)
      for (int c = 0; c < w; ++c)
        ASSERT_NEAR(f.clearanceAt(g.cellCenter({c, r})), f.clearance({c, r}), 1e-9)
            << "trial " << trial << " cell " << c << "," << r;
  }
}

TEST(DistanceField, ClearanceAtInterpolatesBilinearly) {
  // 3x3 at 1.0 m/cell without a border, blocked (0,0). Clearances (distance - 0.5):
  // (0,0) -0.5, (1,0) 0.5, (0,1) 0.5, (1,1) sqrt(2)-0.5. The point (1.0, 1.0) is the middle of
  // those four centres: the mean, (-0.5 + 0.5 + 0.5 + sqrt(2) - 0.5)/4 = sqrt(2)/4.
  OccupancyGrid g(3, 3, 1.0);
  g.set({0, 0}, CellState::Occupied);
  const DistanceField f(g, noBorder());
  EXPECT_NEAR(f.clearanceAt({1.0, 1.0}), std::sqrt(2.0) / 4.0, 1e-12);
  // (1.5, 0.75): tx = 1 (column 1), ty = 0.25: 0.75*0.5 + 0.25*(sqrt(2)-0.5).
  EXPECT_NEAR(f.clearanceAt({1.5, 0.75}), 0.75 * 0.5 + 0.25 * (std::sqrt(2.0) - 0.5), 1e-12);
  // NaN gives the blocked value.
  EXPECT_EQ(f.clearanceAt({std::nan(""), 1.0}), -0.5);
}

TEST(DistanceField, ClearanceAtOutsideTheMap) {
  OccupancyGrid g(4, 4, 0.5);
  const DistanceField with(g);  // empty map, border: cell (0, r) has clearance 0.5 - 0.25
  // Far outside: -res/2.
  EXPECT_EQ(with.clearanceAt({-3.0, 1.0}), -0.25);
  EXPECT_EQ(with.clearanceAt({1.0, 10.0}), -0.25);
  // On the map's left edge x = 0, between the centre of column 0 (+0.25) and the virtual wall
  // cell at column -1 (-0.25): exactly 0, like a face between free and blocked cells.
  EXPECT_EQ(with.clearanceAt({0.0, 1.0}), 0.0);
  // Without a border an empty map is +inf everywhere, even outside.
  const DistanceField without(g, noBorder());
  EXPECT_EQ(without.clearanceAt({-3.0, 1.0}), kInf);
}

TEST(DistanceField, RotatedOriginMapsCorrectly) {
  // Yaw 90 deg about origin (2, 1): the map's +col axis is world +y, +row is world -x.
  // Blocked cell (1, 0): its centre is grid (1.5, 0.5) -> map (0.75, 0.25) at 0.5 m/cell ->
  // world (2 - 0.25, 1 + 0.75) = (1.75, 1.75).
  const double half_pi = std::acos(0.0);
  OccupancyGrid g(6, 6, 0.5, Pose2{2.0, 1.0, half_pi});
  g.set({1, 0}, CellState::Occupied);
  const DistanceField f(g, noBorder());
  EXPECT_NEAR(f.clearanceAt({1.75, 1.75}), -0.25, 1e-12);
  // Cell (4, 0) is 3 cells along +col = 1.5 m along world +y: (1.75, 3.25); clearance 1.5-0.25.
  EXPECT_NEAR(f.clearanceAt({1.75, 3.25}), 1.25, 1e-12);
  // Cell (1, 2) is 2 cells along +row = 1.0 m along world -x: (0.75, 1.75); clearance 1.0-0.25.
  EXPECT_NEAR(f.clearanceAt({0.75, 1.75}), 0.75, 1e-12);
  // The unrotated reading of (1.75, 3.25) would be far from the obstacle; make sure it is not
  // the mirror: world (2.25, 1.75) is outside the rotated map (map frame (0.75, -0.25)), so it
  // takes the value of the nearest inside cell (1, 0) = the obstacle, -0.25.
  EXPECT_NEAR(f.clearanceAt({2.25, 1.75}), -0.25, 1e-12);
  // Arbitrary yaw: clearanceAt at every cell centre equals clearance of that cell.
  OccupancyGrid n(7, 5, 0.05, Pose2{-3.0, 4.0, 1.0});
  n.set({3, 2}, CellState::Occupied);
  n.set({6, 0}, CellState::Occupied);
  const DistanceField fn(n);
  for (int r = 0; r < 5; ++r)
    for (int c = 0; c < 7; ++c)
      EXPECT_NEAR(fn.clearanceAt(n.cellCenter({c, r})), fn.clearance({c, r}), 1e-9)
          << c << "," << r;
}

// --- Exact distance to the blocked squares --------------------------------------------------

namespace {

// Brute force: distance [m] from world point p to every blocked square of the grid and, with a
// blocked border, to the outside of the map, computed in the map frame.
double bruteObstacleDistance(const ofnav::OccupancyGrid& g, const ofnav::Vec2& p, bool border) {
  const ofnav::Vec2 q = g.worldToGrid(p);  // [cells]
  double best = std::numeric_limits<double>::infinity();
  const bool inside = q.x() >= 0 && q.y() >= 0 && q.x() < g.width() && q.y() < g.height();
  if (border) {
    if (!inside) return 0.0;
    best = std::min({q.x(), q.y(), g.width() - q.x(), g.height() - q.y()});
  }
  for (int r = 0; r < g.height(); ++r) {
    for (int c = 0; c < g.width(); ++c) {
      if (!g.isBlocked({c, r})) continue;
      const double dx = std::max({c - q.x(), q.x() - (c + 1.0), 0.0});
      const double dy = std::max({r - q.y(), q.y() - (r + 1.0), 0.0});
      best = std::min(best, std::hypot(dx, dy));
    }
  }
  return best * g.resolution();
}

}  // namespace

TEST(DistanceFieldExact, ConvexCornerIsMeasuredExactly) {
  // One blocked cell (2,2) at 0.2 m/cell covers [0.4, 0.6]^2. Its corner (0.6, 0.6) is at
  // distance 0; the point (0.7, 0.7) is sqrt(0.1^2 + 0.1^2) = 0.1414 m away. The bilinear
  // clearanceAt() over-estimates there (it is 0.354 * res at the corner itself).
  ofnav::OccupancyGrid g(6, 6, 0.2);
  g.set({2, 2}, ofnav::CellState::Occupied);
  const ofnav::DistanceField f(g, {ofnav::UnknownCells::Occupied, false});
  EXPECT_NEAR(f.obstacleDistance({0.6, 0.6}), 0.0, 1e-12);
  EXPECT_NEAR(f.obstacleDistance({0.7, 0.7}), std::sqrt(0.02), 1e-12);
  EXPECT_NEAR(f.clearanceAt({0.6, 0.6}), 0.354 * 0.2, 1e-3);  // the approximation's worst case
  // A face: (0.5, 0.75) is 0.15 m above the top face y = 0.6.
  EXPECT_NEAR(f.obstacleDistance({0.5, 0.75}), 0.15, 1e-12);
  EXPECT_DOUBLE_EQ(f.obstacleDistance({0.5, 0.5}), 0.0);  // inside
  EXPECT_TRUE(f.isClear({0.7, 0.7}, 0.14));
  EXPECT_FALSE(f.isClear({0.7, 0.7}, 0.15));
}

TEST(DistanceFieldExact, MatchesBruteForceOnRandomGridsAndPoints) {
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    ofnav::Rng r(seed * 6151);
    const int w = static_cast<int>(r.uniformInt(1, 25));
    const int h = static_cast<int>(r.uniformInt(1, 25));
    const double res = seed % 2 ? 0.2 : 0.05;
    const double yaw = seed % 5 == 0 ? 0.7 : 0.0;
    ofnav::OccupancyGrid g(w, h, res, ofnav::Pose2{-0.3, 0.4, yaw});
    const double density = r.uniform(0.0, 0.3);
    for (auto& s : g.cells())
      s = r.uniform01() < density ? ofnav::CellState::Occupied : ofnav::CellState::Free;
    const bool border = seed % 3 != 0;
    const ofnav::DistanceField f(g, {ofnav::UnknownCells::Occupied, border});
    for (int k = 0; k < 60; ++k) {
      // Points inside the map and up to two cells outside it.
      const ofnav::Vec2 q{r.uniform(-2.0, w + 2.0), r.uniform(-2.0, h + 2.0)};
      const ofnav::Vec2 p = g.gridToWorld(q);
      const double expected = bruteObstacleDistance(g, p, border);
      const double got = f.obstacleDistance(p);
      if (std::isinf(expected)) {
        EXPECT_TRUE(std::isinf(got)) << "seed " << seed;
        continue;
      }
      ASSERT_NEAR(got, expected, 1e-9)
          << "seed " << seed << " point (" << q.x() << ", " << q.y() << ")";
      for (double radius : {0.05, 0.12, 0.32, 1.0}) {
        EXPECT_EQ(f.isClear(p, radius), expected >= radius)
            << "seed " << seed << " radius " << radius << " distance " << expected;
      }
    }
  }
}

// obstacleDistanceBelow(p, limit): the exact distance wherever it is below the limit, and never
// a value below the limit elsewhere (so a running minimum or a threshold test sees no
// difference), on fine maps where the O(1) bound answers most far points.
TEST(DistanceFieldExact, BelowALimitItIsExactAndAboveItNeverUnder) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    ofnav::Rng r(seed * 3571);
    const int w = static_cast<int>(r.uniformInt(40, 120));
    const int h = static_cast<int>(r.uniformInt(40, 120));
    ofnav::OccupancyGrid g(w, h, 0.03);
    const double density = r.uniform(0.001, 0.02);
    for (auto& s : g.cells())
      s = r.uniform01() < density ? ofnav::CellState::Occupied : ofnav::CellState::Free;
    const ofnav::DistanceField f(g, {ofnav::UnknownCells::Occupied, seed % 2 == 0});
    int shortcut = 0;
    for (int k = 0; k < 400; ++k) {
      const ofnav::Vec2 p{r.uniform(0.0, w * 0.03), r.uniform(0.0, h * 0.03)};
      const double exact = f.obstacleDistance(p);
      for (double limit : {0.0, 0.1, 0.3, 1.0, std::numeric_limits<double>::infinity()}) {
        const double got = f.obstacleDistanceBelow(p, limit);
        if (exact < limit) {
          EXPECT_EQ(got, exact) << "seed " << seed << " limit " << limit;
        } else {
          EXPECT_GE(got, limit) << "seed " << seed << " exact " << exact;
          EXPECT_LE(got, exact) << "seed " << seed;  // the shortcut is a lower bound
          shortcut += got != exact;
        }
      }
    }
    EXPECT_GT(shortcut, 0) << "seed " << seed << ": the O(1) bound never answered";
  }
}
