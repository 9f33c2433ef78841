// The Safety Distance Matrix (paper §III-1, eq. 1-2): window size and S(n) against a naive scan.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "ofnav/map/distance_field.hpp"
#include "ofnav/map/occupancy_grid.hpp"
#include "ofnav/planning/safety_distance_matrix.hpp"
#include "ofnav/random/rng.hpp"

using ofnav::Cell;
using ofnav::CellState;
using ofnav::DistanceField;
using ofnav::DistanceFieldOptions;
using ofnav::OccupancyGrid;
using ofnav::Rng;
using ofnav::SafetyDistanceMatrix;
using ofnav::UnknownCells;

namespace {

// Naive S(n): 1 when any cell of the d x d window centred on n is blocked, or (with a blocked
// border) lies outside the map.
std::uint8_t naiveS(const DistanceField& f, Cell n, int half) {
  for (int r = n.row - half; r <= n.row + half; ++r) {
    for (int c = n.col - half; c <= n.col + half; ++c) {
      const bool inside = c >= 0 && r >= 0 && c < f.width() && r < f.height();
      if (!inside) {
        if (f.options().border_is_obstacle) return 1;
        continue;
      }
      if (f.isBlocked({c, r})) return 1;
    }
  }
  return 0;
}

}  // namespace

TEST(SafetyDistanceMatrix, WindowSizeIsTwiceRoundedHalfWidthPlusOne) {
  OccupancyGrid g(10, 10, 0.2);
  const DistanceField f(g);
  // d = 2*round(L/res) + 1.
  EXPECT_EQ(SafetyDistanceMatrix(f, 0.4).windowSize(), 5);  // round(0.4/0.2 = 2)    = 2 -> 5
  EXPECT_EQ(SafetyDistanceMatrix(f, 0.4).halfWidth(), 2);
  EXPECT_EQ(SafetyDistanceMatrix(f, 0.25).windowSize(), 3);  // round(1.25)           = 1 -> 3
  EXPECT_EQ(SafetyDistanceMatrix(f, 0.0).windowSize(), 1);   // round(0)              = 0 -> 1
  EXPECT_EQ(SafetyDistanceMatrix(f, 0.1).windowSize(), 3);   // round(0.5), half up   = 1 -> 3
  EXPECT_EQ(SafetyDistanceMatrix(f, 0.29).windowSize(), 3);  // round(1.45)           = 1 -> 3
  EXPECT_EQ(SafetyDistanceMatrix(f, 0.31).windowSize(), 5);  // round(1.55)           = 2 -> 5
  EXPECT_EQ(SafetyDistanceMatrix(f, 1.0).windowSize(), 11);  // round(5)              = 5 -> 11
}

TEST(SafetyDistanceMatrix, AWindowWiderThanTheMapIsCappedAtTheMapsSide) {
  // 5e8 m / 0.2 m once overflowed the int half-width (a segfault in `ofnav plan`). Any window
  // at least as wide as the map's longer side (12 cells here) reaches the border from every
  // cell, so it is capped there: the same S as a window of exactly that half-width, which with
  // a blocked border flags every cell, and without one flags every cell while a single cell
  // is blocked.
  OccupancyGrid g(12, 7, 0.2);
  g.set({3, 2}, CellState::Occupied);
  for (const bool border : {true, false}) {
    const DistanceField f(g, {UnknownCells::Occupied, border});
    const SafetyDistanceMatrix huge(f, 5e8);
    EXPECT_EQ(huge.halfWidth(), 12);
    EXPECT_EQ(huge.values(), SafetyDistanceMatrix(f, 12 * 0.2).values());
    for (std::uint8_t v : huge.values()) EXPECT_EQ(v, 1);
  }
}

TEST(SafetyDistanceMatrix, WindowSizeRoundsExactHalvesUp) {
  // L / res that are exact halves in decimal but land just below .5 in binary must still round
  // half up, as d = 2*round(L/res) + 1 does in exact arithmetic:
  //   0.3 / 0.2 = 1.4999999999999998 in double -> round(1.5) = 2 -> 5 (not 3),
  //   0.7 / 0.2 = 3.4999999999999996 in double -> round(3.5) = 4 -> 9 (not 7).
  OccupancyGrid g(10, 10, 0.2);
  const DistanceField f(g);
  EXPECT_EQ(SafetyDistanceMatrix(f, 0.3).windowSize(), 5);
  EXPECT_EQ(SafetyDistanceMatrix(f, 0.7).windowSize(), 9);
  OccupancyGrid g5(10, 10, 0.05);
  const DistanceField f5(g5);
  EXPECT_EQ(SafetyDistanceMatrix(f5, 0.125).windowSize(), 7);  // round(2.5) = 3 -> 7
}

TEST(SafetyDistanceMatrix, ZeroSafetyDistanceFlagsOnlyBlockedCells) {
  // L = 0: a 1x1 window, so S(n) = 1 exactly on blocked cells, even at the map edge with a
  // blocked border (the window never leaves the map).
  OccupancyGrid g(6, 4, 0.2);
  g.set({0, 0}, CellState::Occupied);
  g.set({3, 2}, CellState::Occupied);
  g.set({5, 3}, CellState::Unknown);
  const DistanceField f(g);
  const SafetyDistanceMatrix sdm(f, 0.0);
  for (std::size_t i = 0; i < g.cellCount(); ++i) {
    EXPECT_EQ(sdm.at(i), f.blockedMask()[i]) << i;
  }
  EXPECT_EQ(sdm.values(), f.blockedMask());
}

TEST(SafetyDistanceMatrix, HandWorkedWindow) {
  // 9x9 at 0.2, one blocked cell at (4, 4), no border, L = 0.4 -> half-width 2 (5x5 window):
  // S = 1 exactly for cells within Chebyshev distance 2 of (4, 4), i.e. cols 2..6, rows 2..6.
  OccupancyGrid g(9, 9, 0.2);
  g.set({4, 4}, CellState::Occupied);
  const DistanceField f(g, DistanceFieldOptions{UnknownCells::Occupied, false});
  const SafetyDistanceMatrix sdm(f, 0.4);
  int ones = 0;
  for (int r = 0; r < 9; ++r) {
    for (int c = 0; c < 9; ++c) {
      const bool expected = std::abs(c - 4) <= 2 && std::abs(r - 4) <= 2;
      EXPECT_EQ(sdm.at(g.index({c, r})), expected ? 1 : 0) << c << "," << r;
      ones += sdm.at(g.index({c, r}));
    }
  }
  EXPECT_EQ(ones, 25);  // 5 x 5
  // With a blocked border the same map also flags the outer two rings (window leaves the map):
  // only cols/rows 2..6 keep their window inside, and of those all are near (4,4) -> all 81.
  const DistanceField fb(g);
  const SafetyDistanceMatrix sb(fb, 0.4);
  for (std::size_t i = 0; i < g.cellCount(); ++i) EXPECT_EQ(sb.at(i), 1) << i;
  // And an empty 9x9 with a border, L = 0.4: only the 5x5 block of cells 2..6 is 0.
  OccupancyGrid e(9, 9, 0.2);
  const SafetyDistanceMatrix se(DistanceField(e), 0.4);
  int zeros = 0;
  for (std::size_t i = 0; i < e.cellCount(); ++i) zeros += se.at(i) == 0;
  EXPECT_EQ(zeros, 25);
  EXPECT_EQ(se.at(e.index({2, 2})), 0);
  EXPECT_EQ(se.at(e.index({1, 4})), 1);
}

TEST(SafetyDistanceMatrix, MatchesNaiveWindowScanOnRandomMaps) {
  const double distances[] = {0.0, 0.1, 0.2, 0.25, 0.4, 0.6, 1.0};
  int maps = 0;
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    Rng r(1000 + seed);
    const int w = static_cast<int>(r.uniformInt(1, 35));
    const int h = static_cast<int>(r.uniformInt(1, 35));
    const double density = r.uniform(0.0, 0.25);
    OccupancyGrid g(w, h, 0.2);
    for (auto& s : g.cells()) {
      const double u = r.uniform01();
      s = u < density          ? CellState::Occupied
          : u < density + 0.03 ? CellState::Unknown
                               : CellState::Free;
    }
    for (bool border : {true, false}) {
      const DistanceFieldOptions o{seed % 2 ? UnknownCells::Occupied : UnknownCells::Free, border};
      const DistanceField f(g, o);
      for (double L : distances) {
        const SafetyDistanceMatrix sdm(f, L);
        const int half = static_cast<int>(std::lround(L / 0.2));
        ASSERT_EQ(sdm.halfWidth(), half);
        ASSERT_EQ(sdm.values().size(), g.cellCount());
        for (int row = 0; row < h; ++row) {
          for (int col = 0; col < w; ++col) {
            ASSERT_EQ(sdm.at(g.index({col, row})), naiveS(f, {col, row}, half))
                << "seed " << seed << " border " << border << " L " << L << " cell " << col << ","
                << row;
          }
        }
      }
    }
    ++maps;
  }
  EXPECT_EQ(maps, 60);
}

TEST(SafetyDistanceMatrix, InvalidSafetyDistanceThrows) {
  OccupancyGrid g(4, 4, 0.2);
  const DistanceField f(g);
  EXPECT_THROW(SafetyDistanceMatrix(f, -0.1), std::invalid_argument);
  EXPECT_THROW(SafetyDistanceMatrix(f, std::nan("")), std::invalid_argument);
  EXPECT_THROW(SafetyDistanceMatrix(f, std::numeric_limits<double>::infinity()),
               std::invalid_argument);
  try {
    SafetyDistanceMatrix(f, -1.0);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("safety_distance_m"), std::string::npos) << e.what();
  }
}
