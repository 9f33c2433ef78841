// ofnav::Rng streams and distributions, and the seeded map generators.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "ofnav/map/map_generators.hpp"
#include "ofnav/map/occupancy_grid.hpp"
#include "ofnav/random/rng.hpp"

using ofnav::Cell;
using ofnav::CellState;
using ofnav::MapGeneratorOptions;
using ofnav::MapKind;
using ofnav::OccupancyGrid;
using ofnav::Rng;

namespace {

std::vector<std::uint64_t> draw(Rng r, int n) {
  std::vector<std::uint64_t> v(static_cast<std::size_t>(n));
  for (auto& x : v) x = r.next();
  return v;
}

}  // namespace

// --- Rng ----------------------------------------------------------------------------------

TEST(Rng, SameSeedSameStream) {
  EXPECT_EQ(draw(Rng(42), 1000), draw(Rng(42), 1000));
  Rng a(7), b(7);
  for (int i = 0; i < 1000; ++i) {
    ASSERT_EQ(a.uniform01(), b.uniform01());
    ASSERT_EQ(a.uniformInt(-5, 17), b.uniformInt(-5, 17));
    ASSERT_EQ(a.normal(), b.normal());
  }
}

TEST(Rng, DifferentSeedsDiffer) {
  // Consecutive seeds (the usual way seeds are picked) give unrelated streams: no equal value
  // at the same position in the first 1000 draws of 20 seeds.
  for (std::uint64_t s = 0; s < 20; ++s) {
    const auto a = draw(Rng(s), 1000);
    const auto b = draw(Rng(s + 1), 1000);
    int equal = 0;
    for (std::size_t i = 0; i < a.size(); ++i) equal += a[i] == b[i];
    EXPECT_EQ(equal, 0) << "seeds " << s << ", " << s + 1;
  }
}

TEST(Rng, SplitStreamsDifferAndAreReproducible) {
  const Rng parent(123);
  EXPECT_EQ(draw(parent.split(0), 100), draw(parent.split(0), 100));
  EXPECT_NE(draw(parent.split(0), 100), draw(parent.split(1), 100));
  EXPECT_NE(draw(parent.split(0), 100), draw(parent, 100));
  EXPECT_NE(draw(parent.split(5), 100), draw(Rng(124).split(5), 100));
  // split() is const: the parent stream is unchanged by it.
  Rng p(9);
  const auto before = draw(p, 10);
  (void)p.split(3);
  EXPECT_EQ(draw(p, 10), before);
  // Many split streams of one parent start with pairwise different values.
  std::vector<std::uint64_t> firsts;
  for (std::uint64_t s = 0; s < 200; ++s) firsts.push_back(parent.split(s).next());
  std::sort(firsts.begin(), firsts.end());
  EXPECT_EQ(std::adjacent_find(firsts.begin(), firsts.end()), firsts.end());
}

TEST(Rng, UniformIntBoundsAreInclusive) {
  Rng r(2024);
  bool lo_seen = false, hi_seen = false;
  for (int i = 0; i < 10000; ++i) {
    const auto x = r.uniformInt(-3, 3);
    ASSERT_GE(x, -3);
    ASSERT_LE(x, 3);
    lo_seen |= x == -3;
    hi_seen |= x == 3;
  }
  EXPECT_TRUE(lo_seen);
  EXPECT_TRUE(hi_seen);
  // Degenerate ranges return lo.
  EXPECT_EQ(r.uniformInt(5, 5), 5);
  EXPECT_EQ(r.uniformInt(5, 2), 5);
  // The full 64-bit range does not loop or trap.
  const auto lo = std::numeric_limits<std::int64_t>::min();
  const auto hi = std::numeric_limits<std::int64_t>::max();
  bool negative = false, positive = false;
  for (int i = 0; i < 100; ++i) {
    const auto x = r.uniformInt(lo, hi);
    negative |= x < 0;
    positive |= x > 0;
  }
  EXPECT_TRUE(negative && positive);
  // A range just above 2^63 exercises the rejection threshold.
  for (int i = 0; i < 1000; ++i) {
    const auto x = r.uniformInt(-1, hi);
    ASSERT_GE(x, -1);
  }
}

TEST(Rng, UniformIntIsRoughlyUniform) {
  // Chi-square over 10 buckets, 100k draws, for 5 seeds: 9 degrees of freedom, critical value
  // 27.88 at p = 0.001. A biased modulo (e.g. without rejection sampling) on a range like
  // [0, 9] would not show here, so a wide range that is not a power of two is also tested by
  // bucketing uniformInt(0, 3 * 2^61 - 1) by its top bits.
  for (std::uint64_t seed : {1u, 2u, 3u, 42u, 1234u}) {
    Rng r(seed);
    std::array<double, 10> counts{};
    const int n = 100000;
    for (int i = 0; i < n; ++i) counts[static_cast<std::size_t>(r.uniformInt(0, 9))] += 1;
    double chi2 = 0.0;
    for (double c : counts) chi2 += (c - n / 10.0) * (c - n / 10.0) / (n / 10.0);
    EXPECT_LT(chi2, 27.88) << "seed " << seed;
    // Huge range: 3 * 2^61 values; buckets of width 3 * 2^61 / 10 are not power-of-two
    // aligned, and a modulo bias would put ~2x mass in the lower third.
    const std::int64_t top = 3 * (std::int64_t{1} << 61) - 1;
    std::array<double, 10> big{};
    for (int i = 0; i < n; ++i) {
      const double u = static_cast<double>(r.uniformInt(0, top)) / (static_cast<double>(top) + 1);
      big[std::min<std::size_t>(9, static_cast<std::size_t>(u * 10))] += 1;
    }
    double chi2b = 0.0;
    for (double c : big) chi2b += (c - n / 10.0) * (c - n / 10.0) / (n / 10.0);
    EXPECT_LT(chi2b, 27.88) << "seed " << seed;
  }
}

TEST(Rng, Uniform01AndUniformRanges) {
  Rng r(77);
  double sum = 0.0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform01();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    const double x = r.uniform(-2.0, 3.0);
    ASSERT_GE(x, -2.0);
    ASSERT_LT(x, 3.0);
  }
  // Mean 1/2, standard error sqrt(1/12 / n) = 0.000913; 5 sigma.
  EXPECT_NEAR(sum / n, 0.5, 5 * std::sqrt(1.0 / 12.0 / n));
}

TEST(Rng, NormalHasZeroMeanAndUnitVariance) {
  // n = 200k: the mean's standard error is 1/sqrt(n) = 0.00224, the sample variance's is
  // sqrt(2/n) = 0.00316 (for a normal). Accept 5 standard errors.
  for (std::uint64_t seed : {5u, 6u, 7u}) {
    Rng r(seed);
    const int n = 200000;
    double sum = 0.0, sum2 = 0.0, sum4 = 0.0;
    int beyond3 = 0;
    for (int i = 0; i < n; ++i) {
      const double x = r.normal();
      ASSERT_TRUE(std::isfinite(x));
      sum += x;
      sum2 += x * x;
      sum4 += x * x * x * x;
      beyond3 += std::abs(x) > 3.0;
    }
    const double mean = sum / n;
    const double var = sum2 / n - mean * mean;
    EXPECT_NEAR(mean, 0.0, 5.0 / std::sqrt(n)) << "seed " << seed;
    EXPECT_NEAR(var, 1.0, 5.0 * std::sqrt(2.0 / n)) << "seed " << seed;
    // Fourth moment 3 (Gaussian tails): standard error sqrt((105 - 9)/n) = 0.0219.
    EXPECT_NEAR(sum4 / n, 3.0, 5.0 * std::sqrt(96.0 / n)) << "seed " << seed;
    // P(|x| > 3) = 0.0027: expected 540, binomial sd 23.2.
    EXPECT_NEAR(beyond3, 540, 5 * 23.2) << "seed " << seed;
  }
}

// --- Generators ---------------------------------------------------------------------------

namespace {

constexpr MapKind kKinds[] = {MapKind::Random, MapKind::Rooms, MapKind::Maze, MapKind::Corridors};

MapGeneratorOptions options(MapKind kind, std::uint64_t seed, double w = 12.0, double h = 10.0) {
  MapGeneratorOptions o;
  o.kind = kind;
  o.seed = seed;
  o.width_m = w;
  o.height_m = h;
  return o;
}

std::vector<CellState> cellsOf(const OccupancyGrid& g) {
  return {g.cells().begin(), g.cells().end()};
}

// Number of 4-connected components of free cells.
int freeComponents(const OccupancyGrid& g) {
  std::vector<int> label(g.cellCount(), -1);
  int components = 0;
  std::vector<std::size_t> stack;
  for (std::size_t i = 0; i < g.cellCount(); ++i) {
    if (g.cells()[i] != CellState::Free || label[i] >= 0) continue;
    label[i] = components;
    stack.push_back(i);
    while (!stack.empty()) {
      const Cell c = g.cellAt(stack.back());
      stack.pop_back();
      const Cell nb[4] = {
          {c.col + 1, c.row}, {c.col - 1, c.row}, {c.col, c.row + 1}, {c.col, c.row - 1}};
      for (const Cell& n : nb) {
        if (!g.contains(n)) continue;
        const std::size_t j = g.index(n);
        if (g.cells()[j] == CellState::Free && label[j] < 0) {
          label[j] = components;
          stack.push_back(j);
        }
      }
    }
    ++components;
  }
  return components;
}

bool borderIsOccupied(const OccupancyGrid& g) {
  for (int c = 0; c < g.width(); ++c)
    if (g.at({c, 0}) != CellState::Occupied || g.at({c, g.height() - 1}) != CellState::Occupied)
      return false;
  for (int r = 0; r < g.height(); ++r)
    if (g.at({0, r}) != CellState::Occupied || g.at({g.width() - 1, r}) != CellState::Occupied)
      return false;
  return true;
}

int occupiedBorderCells(const OccupancyGrid& g) {
  int n = 0;
  for (int c = 0; c < g.width(); ++c)
    for (int r = 0; r < g.height(); ++r)
      if ((c == 0 || r == 0 || c == g.width() - 1 || r == g.height() - 1) &&
          g.at({c, r}) == CellState::Occupied)
        ++n;
  return n;
}

}  // namespace

TEST(MapGenerators, KindNames) {
  for (MapKind k : kKinds) EXPECT_EQ(ofnav::mapKindFromString(ofnav::toString(k)), k);
  EXPECT_EQ(ofnav::toString(MapKind::Maze), "maze");
  EXPECT_THROW(ofnav::mapKindFromString("cave"), std::invalid_argument);
}

TEST(MapGenerators, SameSeedSameMapDifferentSeedDifferentMap) {
  for (MapKind k : kKinds) {
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      const OccupancyGrid a = ofnav::generateMap(options(k, seed));
      const OccupancyGrid b = ofnav::generateMap(options(k, seed));
      const OccupancyGrid c = ofnav::generateMap(options(k, seed + 100));
      EXPECT_EQ(cellsOf(a), cellsOf(b)) << ofnav::toString(k) << " seed " << seed;
      EXPECT_NE(cellsOf(a), cellsOf(c)) << ofnav::toString(k) << " seed " << seed;
      EXPECT_EQ(a.resolution(), 0.2);
      EXPECT_EQ(a.origin(), ofnav::Pose2{});
    }
  }
}

TEST(MapGenerators, SizeIsRoundedMetresOverResolution) {
  // 12.4 / 0.2 = 62, 6.2 / 0.2 = 31; 3.33 / 0.2 = 16.65 -> 17, 5.0 / 0.25 = 20;
  // 4.07 / 0.1 = 40.7 -> 41, 2.93 / 0.1 = 29.3 -> 29.
  struct Case {
    double w, h, res;
    int cols, rows;
  };
  for (const Case& c : {Case{12.4, 6.2, 0.2, 62, 31}, Case{3.33, 5.0, 0.2, 17, 25},
                        Case{5.0, 5.0, 0.25, 20, 20}, Case{4.07, 2.93, 0.1, 41, 29}}) {
    for (MapKind k : kKinds) {
      MapGeneratorOptions o = options(k, 3, c.w, c.h);
      o.resolution = c.res;
      o.wall_thickness_m = std::max(0.2, c.res);  // at least one cell
      const OccupancyGrid g = ofnav::generateMap(o);
      EXPECT_EQ(g.width(), c.cols) << ofnav::toString(k) << " " << c.w;
      EXPECT_EQ(g.height(), c.rows) << ofnav::toString(k) << " " << c.h;
      EXPECT_EQ(g.resolution(), c.res);
    }
  }
}

TEST(MapGenerators, RandomDensityIsNearTheTarget) {
  // Blocks are dropped until the occupied fraction reaches the target, so it ends at or just
  // above it: the last block adds at most 8x8 = 64 cells (obstacle_max_m 1.6 m / 0.2), i.e.
  // < 5 % of the 1500 cells targeted at density 0.15 on a 100x100 map.
  for (double density : {0.15, 0.25, 0.4}) {
    for (bool border : {true, false}) {
      for (std::uint64_t seed = 1; seed <= 10; ++seed) {
        MapGeneratorOptions o = options(MapKind::Random, seed, 20.0, 20.0);
        o.density = density;
        o.border_walls = border;
        const OccupancyGrid g = ofnav::generateMap(o);
        const double fraction =
            static_cast<double>(g.counts().occupied) / static_cast<double>(g.cellCount());
        EXPECT_GE(fraction, density * 0.95) << density << " seed " << seed;
        EXPECT_LE(fraction, density * 1.05) << density << " seed " << seed;
      }
    }
  }
}

TEST(MapGenerators, BorderWalls) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    // Rooms and maze are always closed; random and corridors follow border_walls.
    for (MapKind k : kKinds) {
      MapGeneratorOptions o = options(k, seed);
      o.border_walls = true;
      EXPECT_TRUE(borderIsOccupied(ofnav::generateMap(o))) << ofnav::toString(k);
    }
    MapGeneratorOptions o = options(MapKind::Corridors, seed);
    o.border_walls = false;
    // Corridor blocks start one aisle in from every edge, so the whole ring stays free.
    EXPECT_EQ(occupiedBorderCells(ofnav::generateMap(o)), 0) << "seed " << seed;
    o.kind = MapKind::Random;
    const OccupancyGrid g = ofnav::generateMap(o);
    // 2*(60 + 50) - 4 = 216 border cells; at density 0.15 most of them stay free.
    EXPECT_LT(occupiedBorderCells(g), 216 / 2) << "seed " << seed;
  }
}

TEST(MapGenerators, MazeAndRoomsHaveOneConnectedFreeSpace) {
  for (MapKind k : {MapKind::Maze, MapKind::Rooms}) {
    for (std::uint64_t seed = 1; seed <= 40; ++seed) {
      const double w = 8.0 + static_cast<double>(seed % 7) * 2.0;
      const double h = 8.0 + static_cast<double>(seed % 5) * 3.0;
      const OccupancyGrid g = ofnav::generateMap(options(k, seed, w, h));
      ASSERT_GT(g.counts().free, 0u);
      EXPECT_EQ(freeComponents(g), 1)
          << ofnav::toString(k) << " seed " << seed << " " << w << "x" << h;
    }
  }
  // Rooms with wide walls and narrow doors.
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    MapGeneratorOptions o = options(MapKind::Rooms, seed, 24.0, 18.0);
    o.wall_thickness_m = 0.4;
    o.door_width_m = 0.6;
    o.room_min_m = 2.0;
    EXPECT_EQ(freeComponents(ofnav::generateMap(o)), 1) << "seed " << seed;
  }
}

namespace {

void expectRejected(MapGeneratorOptions o, const std::string& field) {
  try {
    o.validate();
    ADD_FAILURE() << field << ": validate() did not throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind(field + " ", 0), 0u)
        << "message does not start with the field '" << field << "': " << e.what();
  }
  EXPECT_THROW(ofnav::generateMap(o), std::invalid_argument);
}

}  // namespace

TEST(MapGenerators, ValidateNamesTheField) {
  EXPECT_NO_THROW(MapGeneratorOptions{}.validate());
  const double nan = std::nan("");
  MapGeneratorOptions o;
  o.density = 1.5;
  expectRejected(o, "density");
  o = {};
  o.density = -0.1;
  expectRejected(o, "density");
  o = {};
  o.resolution = 0.0;
  expectRejected(o, "resolution");
  o = {};
  o.width_m = nan;
  expectRejected(o, "width_m");
  o = {};
  o.height_m = -1.0;
  expectRejected(o, "height_m");
  o = {};
  o.obstacle_max_m = 0.2;  // below obstacle_min_m = 0.4
  expectRejected(o, "obstacle_max_m");
  o = {};
  o.door_width_m = std::numeric_limits<double>::infinity();
  expectRejected(o, "door_width_m");
  o = {};
  o.corridor_width_m = 0.1;  // below one cell
  expectRejected(o, "corridor_width_m");
}

TEST(MapGenerators, ValidateNamesResolutionWhenItIsTheBadValue) {
  // A bad resolution must be reported as the resolution, not as a width that is "outside
  // [nan, 1e5]": the other ranges are relative to the resolution.
  MapGeneratorOptions o;
  o.resolution = std::nan("");
  expectRejected(o, "resolution");
  o.resolution = 200.0;  // above the 100 m/cell limit, and above width_m = 20
  expectRejected(o, "resolution");
  o.resolution = -0.2;
  expectRejected(o, "resolution");
}
