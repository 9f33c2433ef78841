// Tests of the comparison figure (`ofnav compare`): a valid PNG laid out as documented at the
// top of src/plot/comparison_figure.cpp, each run's path in its own colour, the end marks, and
// the atomic-write and input contracts.
//
// The map is placed as in the path figure: 20 x 10 cells at 0.5 m = 10 m x 5 m at 40 px/m is
// 400 x 200 px, so s = 0.75, margin = 24 and, without a title,
//   pixel(x, y) = (24 + 40 x, 24 + 40 (5 - y)) = (24 + 40 x, 224 - 40 y).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "ofnav/map/occupancy_grid.hpp"
#include "ofnav/plot/comparison_figure.hpp"
#include "plot_test_support.hpp"

namespace fs = std::filesystem;
using ofnav::CellState;
using ofnav::EpisodeOutcome;
using ofnav::EpisodeResult;
using ofnav::ObstacleState;
using ofnav::OccupancyGrid;
using ofnav::Pose2;
using ofnav::TraceStep;
using ofnav::Vec2;
using ofnav::plot::ComparisonFigureOptions;
using ofnav::plot::ComparisonRun;
using ofnav::plot::renderComparisonFigure;

namespace {

using ofnav::plot::test::isDark;
using ofnav::plot::test::isWhite;
using ofnav::plot::test::Png;
using ofnav::plot::test::Rgb;

constexpr double kPpm = 40.0;
int px(double x) {
  return static_cast<int>(std::lround(24 + 40 * x));
}
int py(double y) {
  return static_cast<int>(std::lround(224 - 40 * y));
}

/// Okabe–Ito blue #0072B2 (run 0): blue dominates.
::testing::AssertionResult isBlue(const Rgb& c) {
  if (c.b > c.g + 30 && c.b > c.r + 80) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "rgb(" << c.r << "," << c.g << "," << c.b << ") is not blue";
}
/// Vermillion #D55E00 (run 1): red over green over blue.
::testing::AssertionResult isVermillion(const Rgb& c) {
  if (c.r > c.g + 60 && c.g > c.b + 30) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "rgb(" << c.r << "," << c.g << "," << c.b << ") is not vermillion";
}

// 10 m x 5 m with one block at x in [4.5, 5.5), y in [3, 5).
OccupancyGrid testMap() {
  OccupancyGrid g(20, 10, 0.5);
  for (int c = 9; c <= 10; ++c) {
    for (int r = 6; r <= 9; ++r) g.set({c, r}, CellState::Occupied);
  }
  return g;
}

/// One obstacle, the same in every run (they do not react to the robot): it comes down
/// x = 6.3 from y = 4.5 at 0.5 m/s and stops at y = 2.
ObstacleState obstacleAt(double t, double x = 6.3) {
  ObstacleState o;
  o.position = {x, std::max(2.0, 4.5 - 0.5 * t)};
  o.radius = 0.25;
  return o;
}

/// An episode through `points` at 1 m/s, traced every 0.1 s, ending with `outcome`.
/// `obstacle_x` moves the obstacle's column, as a reacting obstacle might differ between runs.
EpisodeResult episode(const std::vector<Vec2>& points, EpisodeOutcome outcome,
                      double obstacle_x = 6.3) {
  EpisodeResult r;
  r.metrics.outcome = outcome;
  r.reference.dense = {{1.0, 1.0}, {9.0, 1.0}};
  double t = 0.0;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const Vec2 d = points[i + 1] - points[i];
    const int n = static_cast<int>(std::ceil(d.norm() / 0.1));
    for (int k = 0; k < n; ++k) {
      const Vec2 p = points[i] + d * (static_cast<double>(k) / n);
      TraceStep st;
      st.t = t;
      st.pose = Pose2{p.x(), p.y(), std::atan2(d.y(), d.x())};
      st.command.v = 1.0;
      st.obstacles = {obstacleAt(t, obstacle_x)};
      r.trace.push_back(st);
      t += 0.1;
    }
  }
  r.final_pose = Pose2{points.back().x(), points.back().y(), 0.0};
  r.final_time_s = t;
  r.metrics.sim_time_s = t;
  r.final_obstacles = {obstacleAt(t, obstacle_x)};
  if (outcome == EpisodeOutcome::CollisionDynamic) r.collided_obstacle = 0;
  return r;
}

/// Run 0 reaches the goal along y = 1; run 1 climbs to y = 2 and hits the obstacle at x = 6.
std::vector<ComparisonRun> twoRuns() {
  return {{"Improved A*-OFMPC", "Improved A*",
           episode({{1.0, 1.0}, {9.0, 1.0}}, EpisodeOutcome::Success)},
          {"Improved A*-DWA", "Improved A*",
           episode({{1.0, 1.0}, {2.0, 2.0}, {6.0, 2.0}}, EpisodeOutcome::CollisionDynamic)}};
}

ComparisonFigureOptions options() {
  ComparisonFigureOptions o;
  o.pixels_per_metre = kPpm;
  return o;
}

class ComparisonFigureTest : public ofnav::plot::test::ScratchDirTest {};

TEST_F(ComparisonFigureTest, WritesAValidPngWithTheLegendRightOfTheMap) {
  const fs::path file = dir_ / "paths.png";
  renderComparisonFigure(testMap(), twoRuns(), {1.0, 1.0}, {9.0, 1.0}, options(), file);
  const Png png(file);
  ASSERT_TRUE(png.ok());
  // Legend right of the map: at least margin + map + gap + some text + margin wide.
  EXPECT_GT(png.width(), 24 + 400 + 21 + 200 + 24);
  // At least as tall as the map plus the scale bar below it (and the margins).
  EXPECT_GE(png.height(), 24 + 200 + 24 + 30);
  EXPECT_LT(png.height(), 24 + 200 + 400);  // two runs and a short key: not much taller
  // Right of the legend's text, the image's right margin is white.
  EXPECT_TRUE(isWhite(png.at(png.width() - 3, png.height() / 2)));
}

TEST_F(ComparisonFigureTest, EachRunIsDrawnInItsColourAndTheMapBeneath) {
  const fs::path file = dir_ / "paths.png";
  renderComparisonFigure(testMap(), twoRuns(), {1.0, 1.0}, {9.0, 1.0}, options(), file);
  const Png png(file);
  ASSERT_TRUE(png.ok());
  EXPECT_TRUE(isBlue(png.at(px(3.5), py(1.0))));        // run 0, between its time marks
  EXPECT_TRUE(isVermillion(png.at(px(3.5), py(2.0))));  // run 1
  EXPECT_TRUE(isDark(png.at(px(5.0), py(4.0))));        // the block
  EXPECT_TRUE(isWhite(png.at(px(8.0), py(3.5))));       // free space away from everything
  // Run 1's collision: an X in its colour at its final pose.
  EXPECT_TRUE(isVermillion(png.at(px(6.0), py(2.0))));
}

TEST_F(ComparisonFigureTest, ATimeoutIsMarkedWithARingInTheRunsColour) {
  std::vector<ComparisonRun> runs = twoRuns();
  runs[0].result = episode({{1.0, 1.0}, {3.0, 1.0}}, EpisodeOutcome::Timeout);
  const fs::path file = dir_ / "paths.png";
  ComparisonFigureOptions o = options();
  o.time_marker_interval_s = 100.0;  // no time marks in the way
  renderComparisonFigure(testMap(), runs, {1.0, 1.0}, {9.0, 1.0}, o, file);
  const Png png(file);
  ASSERT_TRUE(png.ok());
  // The ring (radius 13 s = 9.75 px, 4 s = 3 px wide) around the end at (3, 1): blue on it,
  // not at its centre's right beyond the path's end.
  EXPECT_TRUE(isBlue(png.at(px(3.0), py(1.0) - 10)));
  EXPECT_FALSE(isBlue(png.at(px(3.0) + 5, py(1.0) - 5)));
}

TEST_F(ComparisonFigureTest, ReactingObstaclesAreDrawnFromTheFirstRunNotTheLongest) {
  // Run 1 is the longer (1 -> 9 along y = 1, then up to y = 1.5: 8.5 m against run 0's 8 m),
  // so obstacles that are the same in every run would be drawn from it. Here its obstacle came
  // down x = 8.5 instead of x = 6.3, as a reacting obstacle could: the tracks are then run 0's.
  std::vector<ComparisonRun> runs = {
      {"Improved A*-OFMPC", "Improved A*",
       episode({{1.0, 1.0}, {9.0, 1.0}}, EpisodeOutcome::Success)},
      {"Improved A*-RPP", "Improved A*",
       episode({{1.0, 1.0}, {9.0, 1.0}, {9.0, 1.5}}, EpisodeOutcome::Success, 8.5)}};
  const fs::path file = dir_ / "paths.png";
  ComparisonFigureOptions o = options();
  o.time_marker_interval_s = 100.0;  // no time dots on the tracks
  renderComparisonFigure(testMap(), runs, {1.0, 1.0}, {9.0, 1.0}, o, file);
  const Png png(file);
  ASSERT_TRUE(png.ok());
  EXPECT_FALSE(isWhite(png.at(px(6.3), py(3.5))));  // run 0's obstacle track
  EXPECT_TRUE(isWhite(png.at(px(8.5), py(3.5))));   // run 1's is not drawn
  // With the same obstacle in both runs the tracks are still drawn (from the longer run, which
  // here draws the same column: the legend, not the pixels, would tell the two apart).
  runs[1].result = episode({{1.0, 1.0}, {9.0, 1.0}, {9.0, 1.5}}, EpisodeOutcome::Success);
  renderComparisonFigure(testMap(), runs, {1.0, 1.0}, {9.0, 1.0}, o, file);
  const Png same(file);
  EXPECT_FALSE(isWhite(same.at(px(6.3), py(3.5))));
}

TEST_F(ComparisonFigureTest, ARunWithoutATraceIsOnlyListedAndTheOutputIsDeterministic) {
  std::vector<ComparisonRun> runs = twoRuns();
  runs.push_back({"A*-OFMPC", "A*", EpisodeResult{}});
  runs.back().result.metrics.outcome = EpisodeOutcome::PlanningFailed;
  const fs::path a = dir_ / "a.png", b = dir_ / "b.png";
  renderComparisonFigure(testMap(), runs, {1.0, 1.0}, {9.0, 1.0}, options(), a);
  renderComparisonFigure(testMap(), runs, {1.0, 1.0}, {9.0, 1.0}, options(), b);
  EXPECT_EQ(ofnav::plot::test::readBytes(a), ofnav::plot::test::readBytes(b));
  EXPECT_TRUE(Png(a).ok());
}

TEST_F(ComparisonFigureTest, BadInputThrowsInvalidArgumentAndWritesNothing) {
  const fs::path file = dir_ / "bad.png";
  const auto expectInvalid = [&](const std::vector<ComparisonRun>& runs,
                                 const ComparisonFigureOptions& o, const std::string& what) {
    try {
      renderComparisonFigure(testMap(), runs, {1.0, 1.0}, {9.0, 1.0}, o, file);
      ADD_FAILURE() << "expected std::invalid_argument for " << what;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
    EXPECT_TRUE(filesIn(dir_).empty());
  };
  expectInvalid({}, options(), "no runs");
  std::vector<ComparisonRun> untraced = twoRuns();
  for (auto& r : untraced) r.result.trace.clear();
  expectInvalid(untraced, options(), "no run has a trace");
  ComparisonFigureOptions o = options();
  o.time_marker_interval_s = -1.0;
  expectInvalid(twoRuns(), o, "time_marker_interval_s");
  std::vector<ComparisonRun> nan_pose = twoRuns();
  nan_pose[1].result.trace[3].pose.x = NAN;
  expectInvalid(nan_pose, options(), "run 'Improved A*-DWA': trace step 3");
}

TEST_F(ComparisonFigureTest, AMissingFolderThrowsNamingTheFileAndWritesNothing) {
  expectMissingFolderFails([](const fs::path& file) {
    renderComparisonFigure(testMap(), twoRuns(), {1.0, 1.0}, {9.0, 1.0}, options(), file);
  });
}

TEST_F(ComparisonFigureTest, AFailedRenameThrowsAndLeavesNoTemporary) {
  expectFailedRenameFails([](const fs::path& file) {
    renderComparisonFigure(testMap(), twoRuns(), {1.0, 1.0}, {9.0, 1.0}, options(), file);
  });
}

}  // namespace
