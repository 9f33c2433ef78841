// Tests of the cairo path figure: the PNG is valid, sized as documented, and pixels at known
// world points have the expected colours.
//
// Pixel arithmetic follows the layout documented at the top of src/plot/path_figure.cpp:
//   s      = clamp(max(map_w_px, map_h_px) / 1600, 0.75, 2.5)
//   margin = round(32 s);  title_h = round(1.8 * 32 s) with a title, else 0
//   pixel(x, y) = (margin + (x - xmin) * ppm,  margin + title_h + (ymax - y) * ppm)
// where (xmin, ymax) is the top-left corner of the world bounding box of the map.
#include <unistd.h>

// cairo is a private dependency of ofnav::plot, so its include folder is not on our path;
// cairo.h only includes its siblings, which resolve relative to it.
#include <cairo/cairo.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "ofnav/map/occupancy_grid.hpp"
#include "ofnav/plot/path_figure.hpp"
#include "plot_test_support.hpp"

namespace fs = std::filesystem;
using ofnav::Cell;
using ofnav::CellState;
using ofnav::OccupancyGrid;
using ofnav::Pose2;
using ofnav::Vec2;
using ofnav::plot::PathFigureOptions;
using ofnav::plot::PathSeries;
using ofnav::plot::renderPathFigure;

namespace {

using ofnav::plot::test::isDark;
using ofnav::plot::test::isWhite;
using ofnav::plot::test::Png;
using ofnav::plot::test::Rgb;

::testing::AssertionResult isGrey(const Rgb& c, int level, int tol = 6) {
  if (std::abs(c.r - level) <= tol && std::abs(c.g - level) <= tol &&
      std::abs(c.b - level) <= tol) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure()
         << "rgb(" << c.r << "," << c.g << "," << c.b << ") is not grey " << level;
}
/// Blue (Okabe–Ito #0072B2, 85 % over white is about (38, 135, 189)): blue dominates.
::testing::AssertionResult isBlue(const Rgb& c) {
  if (c.b > c.g + 30 && c.b > c.r + 80) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "rgb(" << c.r << "," << c.g << "," << c.b << ") is not blue";
}
/// Vermillion (#D55E00, 85 % over white is about (219, 118, 38)): red dominates.
::testing::AssertionResult isVermillion(const Rgb& c) {
  if (c.r > c.g + 60 && c.g > c.b + 30) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "rgb(" << c.r << "," << c.g << "," << c.b << ") is not vermillion";
}

class PathFigureTest : public ofnav::plot::test::ScratchDirTest {};

// The main test map: 20 x 10 cells at 0.5 m = 10 m x 5 m, origin (0, 0, 0), so the world
// bounding box is x in [0, 10], y in [0, 5]. At 40 px/m the map is 400 x 200 px, so
// s = clamp(400 / 1600, 0.75, 2.5) = 0.75, margin = round(32 * 0.75) = 24 and without a title
//   pixel(x, y) = (24 + 40 x, 24 + 40 (5 - y)) = (24 + 40 x, 224 - 40 y).
OccupancyGrid testMap() {
  OccupancyGrid g(20, 10, 0.5);
  for (int c = 9; c <= 10; ++c) {
    for (int r = 4; r <= 5; ++r)
      g.set({c, r}, CellState::Occupied);  // x in [4.5, 5.5), y in [2, 3)
  }
  for (int c = 0; c <= 3; ++c) {
    for (int r = 0; r <= 1; ++r) g.set({c, r}, CellState::Unknown);  // x in [0, 2), y in [0, 1)
  }
  return g;
}

std::vector<PathSeries> testSeries() {
  PathSeries blue;  // series 0: a straight horizontal path at y = 4.25
  blue.label = "Basic A*";
  blue.waypoints = {{1.0, 4.25}, {9.0, 4.25}};
  PathSeries vermillion;  // series 1: markers from waypoints, line from `line`, at y = 1.25
  vermillion.label = "Improved A*";
  vermillion.waypoints = {{1.0, 1.25}, {9.0, 1.25}};
  vermillion.line = {{1.0, 1.25}, {5.0, 1.25}, {9.0, 1.25}};
  return {blue, vermillion};
}

const Vec2 kStart{0.5, 3.25};  // pixel (44, 94); its label runs to the right, x ~ 57..110
const Vec2 kGoal{9.5, 0.25};   // pixel (404, 214); its label flips to the left, x ~ 340..386

PathFigureOptions fixedScale(double ppm = 40.0) {
  PathFigureOptions o;
  o.pixels_per_metre = ppm;
  return o;
}

}  // namespace

TEST_F(PathFigureTest, WritesAValidPngOfTheExpectedSize) {
  const fs::path file = dir_ / "fig.png";
  renderPathFigure(testMap(), testSeries(), kStart, kGoal, fixedScale(), file);
  ASSERT_TRUE(fs::is_regular_file(file));
  const Png png(file);
  ASSERT_TRUE(png.ok());
  // Width: map right edge 24 + 400 = 424, legend gap round(28 * 0.75) = 21, then the legend
  // (2 * 12 padding + 45 sample + 10.5 gap + the widest label, ~110 px for "Improved A*" at
  // 19.5 px) and the 24 px margin: about 445 + 190 + 24 = 659.
  EXPECT_GE(png.width(), 445 + 100 + 24);
  EXPECT_LE(png.width(), 445 + 400 + 24);
  // Height: map bottom 224, scale bar block 16.5 + 9 + 27.3, margin 24: about 301.
  EXPECT_GE(png.height(), 224 + 24 + 30);
  EXPECT_LE(png.height(), 224 + 24 + 150);
  // Nothing but the figure is left in the folder (no temporaries).
  EXPECT_EQ(filesIn(dir_).size(), 1u);
}

TEST_F(PathFigureTest, PixelsAtKnownWorldPointsHaveTheMapAndSeriesColours) {
  const fs::path file = dir_ / "fig.png";
  renderPathFigure(testMap(), testSeries(), kStart, kGoal, fixedScale(), file);
  const Png png(file);
  ASSERT_TRUE(png.ok());

  // Occupied cell (10, 5): centre (5.25, 2.75) -> (24 + 210, 224 - 110) = (234, 114).
  EXPECT_TRUE(isDark(png.at(234, 114)));
  // Its neighbours across the block: cell (9, 4), centre (4.75, 2.25) -> (214, 134).
  EXPECT_TRUE(isDark(png.at(214, 134)));
  // Free cell (17, 5), far from paths and markers: centre (8.75, 2.75) -> (24 + 350, 114) = (374,
  // 114).
  EXPECT_TRUE(isWhite(png.at(374, 114)));
  // Free cell just left of the block, (8, 5): centre (4.25, 2.75) -> (194, 114).
  EXPECT_TRUE(isWhite(png.at(194, 114)));
  // Unknown cell (2, 1): centre (1.25, 0.75) -> (24 + 50, 224 - 30) = (74, 194); #bbb = 187.
  EXPECT_TRUE(isGrey(png.at(74, 194), 0xBB));

  // Series 0 runs along y = 4.25 -> pixel row 224 - 170 = 54 (the line, 3.5 * 0.75 = 2.6 px
  // wide, covers rows 52.7..55.3). At x = 5 m -> column 224, far from its markers at 64, 384.
  EXPECT_TRUE(isBlue(png.at(224, 54)));
  EXPECT_TRUE(isBlue(png.at(224, 53)));
  // Series 1's line along y = 1.25 -> row 224 - 50 = 174; at x = 5 m -> (224, 174).
  EXPECT_TRUE(isVermillion(png.at(224, 174)));
  // Five pixels off either line it is white again.
  EXPECT_TRUE(isWhite(png.at(224, 60)));
  EXPECT_TRUE(isWhite(png.at(224, 168)));

  // Scale bar: 10 m / 5 = 2 m -> 80 px, from x = 24 to 104. Its top is at
  // round(224 + 22 * 0.75) = round(240.5) = 241, its bar at 241 + 10 * 0.75 = 248.5, 2.25 px
  // wide -> row 248 is inside it.
  EXPECT_TRUE(isDark(png.at(64, 248)));
  EXPECT_TRUE(isDark(png.at(104, 248)));   // the right end tick (x 102.9..105.1)
  EXPECT_TRUE(isWhite(png.at(112, 248)));  // and nothing beyond the 2 m

  // The legend, right of the map (x >= 445), shows both series' colours.
  bool legend_blue = false, legend_vermillion = false;
  for (int y = 0; y < png.height(); ++y) {
    for (int x = 445; x < png.width(); ++x) {
      legend_blue = legend_blue || isBlue(png.at(x, y));
      legend_vermillion = legend_vermillion || isVermillion(png.at(x, y));
    }
  }
  EXPECT_TRUE(legend_blue);
  EXPECT_TRUE(legend_vermillion);
}

TEST_F(PathFigureTest, StartAndGoalMarkersAreDrawn) {
  const fs::path file = dir_ / "fig.png";
  renderPathFigure(testMap(), testSeries(), kStart, kGoal, fixedScale(), file);
  const Png png(file);
  ASSERT_TRUE(png.ok());
  // Start (0.5, 3.25) -> (44, 94): green (#009E73) centre.
  const Rgb s = png.at(44, 94);
  EXPECT_TRUE(s.g > s.r + 60 && s.g > s.b + 20) << s.r << "," << s.g << "," << s.b;
  // Goal (9.5, 0.25) -> (404, 214): red star centre.
  const Rgb g = png.at(404, 214);
  EXPECT_TRUE(g.r > g.g + 100 && g.r > g.b + 100) << g.r << "," << g.g << "," << g.b;
}

TEST_F(PathFigureTest, ATitleShiftsTheMapDown) {
  const fs::path plain = dir_ / "plain.png";
  const fs::path titled = dir_ / "titled.png";
  renderPathFigure(testMap(), testSeries(), kStart, kGoal, fixedScale(), plain);
  PathFigureOptions o = fixedScale();
  o.title = "Comparison of paths";
  renderPathFigure(testMap(), testSeries(), kStart, kGoal, o, titled);
  const Png a(plain);
  const Png b(titled);
  ASSERT_TRUE(a.ok());
  ASSERT_TRUE(b.ok());
  // title_h = round(1.8 * 32 * 0.75) = round(43.2) = 43.
  EXPECT_EQ(b.height(), a.height() + 43);
  EXPECT_TRUE(isDark(b.at(234, 114 + 43)));  // the occupied cell (10, 5)
  EXPECT_TRUE(isBlue(b.at(224, 54 + 43)));   // series 0
  // The title's text is somewhere in the band above the map.
  bool ink = false;
  for (int y = 24; y < 24 + 43; ++y) {
    for (int x = 24; x < 424; ++x) ink = ink || isDark(b.at(x, y));
  }
  EXPECT_TRUE(ink);
}

TEST_F(PathFigureTest, RespectsTheOriginYaw) {
  // 4 x 2 cells at 1 m, origin (10, 0) rotated by +90 degrees: grid +col is world +y and grid
  // +row is world -x. Corners: (0,0) -> (10, 0); (4,0) -> (10, 4); (0,2) -> (8, 0);
  // (4,2) -> (8, 4). Bounding box x in [8, 10], y in [0, 4]; at 50 px/m the map is 100 x 200 px,
  // s = 0.75, margin 24:  pixel(x, y) = (24 + 50 (x - 8), 24 + 50 (4 - y)).
  OccupancyGrid g(4, 2, 1.0, Pose2{10.0, 0.0, 3.14159265358979323846 / 2});
  g.set({3, 0}, CellState::Occupied);  // centre grid (3.5, 0.5) -> world (9.5, 3.5)
  g.set({0, 0}, CellState::Unknown);   // centre grid (0.5, 0.5) -> world (9.5, 0.5)
  ASSERT_NEAR(g.cellCenter({3, 0}).x(), 9.5, 1e-12);
  ASSERT_NEAR(g.cellCenter({3, 0}).y(), 3.5, 1e-12);
  const fs::path file = dir_ / "yaw.png";
  // Start (8.5, 2.5) -> (49, 99); goal (9.5, 1.5) -> (99, 149), its label flips left.
  renderPathFigure(g, {}, {8.5, 2.5}, {9.5, 1.5}, fixedScale(50.0), file);
  const Png png(file);
  ASSERT_TRUE(png.ok());
  EXPECT_TRUE(isDark(png.at(99, 49)));         // cell (3, 0): (24 + 75, 24 + 25)
  EXPECT_TRUE(isWhite(png.at(49, 49)));        // cell (3, 1): world (8.5, 3.5)
  EXPECT_TRUE(isGrey(png.at(99, 199), 0xBB));  // cell (0, 0): world (9.5, 0.5)
  EXPECT_TRUE(isWhite(png.at(49, 199)));       // cell (0, 1): world (8.5, 0.5)
  // The map's bounding box is 100 px wide (x 24..124), not 200: the gap between it and the
  // legend (which starts at 124 + round(28 * 0.75) = 145) is blank over the map's full height.
  for (int y = 24; y < 224; y += 10) EXPECT_TRUE(isWhite(png.at(134, y))) << "y = " << y;
}

TEST_F(PathFigureTest, AutomaticScaleGivesAbout1600PxOnTheLongSide) {
  // 10 m x 5 m at 0.5 m/cell: max(1600 / 10, 2 / 0.5) = 160 px/m -> 1600 x 800 px map, s = 1,
  // margin 32.
  const fs::path file = dir_ / "auto.png";
  renderPathFigure(testMap(), testSeries(), kStart, kGoal, PathFigureOptions{}, file);
  const Png png(file);
  ASSERT_TRUE(png.ok());
  EXPECT_GE(png.width(), 32 + 1600 + 100);
  EXPECT_LE(png.width(), 32 + 1600 + 600);
  EXPECT_GE(png.height(), 32 + 800 + 32);
  EXPECT_LE(png.height(), 32 + 800 + 200);
  // Occupied cell (10, 5), centre (5.25, 2.75) -> (32 + 160 * 5.25, 32 + 160 * 2.25) = (872, 392).
  EXPECT_TRUE(isDark(png.at(872, 392)));
}

TEST_F(PathFigureTest, AutomaticScaleKeepsAtLeastTwoPixelsPerCell) {
  // 1000 x 10 cells at 1 cm = 10 m x 0.1 m: 1600 / 10 = 160 px/m would give 1.6 px per cell,
  // so the scale is 2 / 0.01 = 200 px/m -> a 2000 px wide map.
  const fs::path file = dir_ / "fine.png";
  OccupancyGrid g(1000, 10, 0.01);
  renderPathFigure(g, {}, {0.5, 0.05}, {9.5, 0.05}, PathFigureOptions{}, file);
  const Png png(file);
  ASSERT_TRUE(png.ok());
  EXPECT_GE(png.width(), 2000);
  EXPECT_LE(png.width(), 2000 + 1200);
}

TEST_F(PathFigureTest, SeriesWithoutWaypointMarkersOrWithOnePointStillRender) {
  PathFigureOptions o = fixedScale();
  o.show_waypoints = false;
  std::vector<PathSeries> series = testSeries();
  series.push_back({"single", {{5.0, 4.75}}, {}});
  series.push_back({"empty", {}, {}});
  const fs::path file = dir_ / "nomarkers.png";
  renderPathFigure(testMap(), series, kStart, kGoal, o, file);
  const Png png(file);
  ASSERT_TRUE(png.ok());
  EXPECT_TRUE(isBlue(png.at(224, 54)));
}

TEST_F(PathFigureTest, ReplacesAnExistingFile) {
  const fs::path file = dir_ / "fig.png";
  { std::ofstream(file) << "old"; }
  renderPathFigure(testMap(), testSeries(), kStart, kGoal, fixedScale(), file);
  EXPECT_TRUE(Png(file).ok());
  EXPECT_EQ(filesIn(dir_).size(), 1u);
}

TEST_F(PathFigureTest, AMissingFolderThrowsNamingTheFileAndWritesNothing) {
  expectMissingFolderFails([&](const fs::path& file) {
    renderPathFigure(testMap(), testSeries(), kStart, kGoal, fixedScale(), file);
  });
}

TEST_F(PathFigureTest, AFailedRenameThrowsAndLeavesNoTemporary) {
  expectFailedRenameFails([&](const fs::path& file) {
    renderPathFigure(testMap(), testSeries(), kStart, kGoal, fixedScale(), file);
  });
}

TEST_F(PathFigureTest, AnEmptyGridThrowsNamingTheFileAndWritesNothing) {
  const fs::path file = dir_ / "empty.png";
  try {
    renderPathFigure(OccupancyGrid{}, testSeries(), kStart, kGoal, fixedScale(), file);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
  EXPECT_TRUE(filesIn(dir_).empty());
}

TEST_F(PathFigureTest, InvalidInputThrowsAndWritesNothing) {
  const fs::path file = dir_ / "bad.png";
  EXPECT_THROW(renderPathFigure(testMap(), testSeries(), kStart, kGoal, fixedScale(-1.0), file),
               std::runtime_error);
  EXPECT_THROW(renderPathFigure(testMap(), testSeries(), kStart, kGoal, fixedScale(NAN), file),
               std::runtime_error);
  EXPECT_THROW(renderPathFigure(testMap(), testSeries(), {NAN, 0.0}, kGoal, fixedScale(), file),
               std::runtime_error);
  std::vector<PathSeries> bad = testSeries();
  bad[0].waypoints.push_back({INFINITY, 1.0});
  EXPECT_THROW(renderPathFigure(testMap(), bad, kStart, kGoal, fixedScale(), file),
               std::runtime_error);
  // A scale giving a map beyond cairo's 32767 px limit.
  EXPECT_THROW(renderPathFigure(testMap(), testSeries(), kStart, kGoal, fixedScale(1e4), file),
               std::runtime_error);
  EXPECT_TRUE(filesIn(dir_).empty());
}
