// Tests of the cairo episode figure (Fig. 2): the PNG is valid, and pixels at known world points
// and at the documented colour bar have the expected colours.
//
// Pixel arithmetic follows the layout documented at the top of src/plot/episode_figure.cpp:
//   s      = clamp(max(map_w_px, map_h_px) / 1600, 0.75, 2.5)
//   margin = round(32 s);  title_h = round(1.8 * 32 s) with a title, else 0
//   pixel(x, y) = (margin + (x - xmin) * ppm,  margin + title_h + (ymax - y) * ppm)
//   colour bar: columns [cb_x, cb_x + round(24 s)), rows [cb_y, cb_y + cb_h) with
//   cb_x = margin + map_w + round(28 s), cb_y = margin + title_h, cb_h = max(map_h, round(240 s));
//   row cb_y + i is viridis(1 - (i + 0.5) / cb_h).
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
#include "ofnav/plot/episode_figure.hpp"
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
using ofnav::plot::EpisodeFigureOptions;
using ofnav::plot::renderEpisodeFigure;

namespace {

using ofnav::plot::test::isDark;
using ofnav::plot::test::isWhite;
using ofnav::plot::test::Png;
using ofnav::plot::test::Rgb;

::testing::AssertionResult isColour(const Rgb& c, const Rgb& want, int tol) {
  if (std::abs(c.r - want.r) <= tol && std::abs(c.g - want.g) <= tol &&
      std::abs(c.b - want.b) <= tol) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure()
         << "rgb(" << c.r << "," << c.g << "," << c.b << ") is not rgb(" << want.r << "," << want.g
         << "," << want.b << ") +- " << tol;
}
/// The collision red (#E31A1C = (227, 26, 28)), not the pinkish tint of a translucent disc.
::testing::AssertionResult isRed(const Rgb& c) {
  if (c.r > 180 && c.g < 80 && c.b < 80) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "rgb(" << c.r << "," << c.g << "," << c.b << ") is not red";
}
/// Red clearly dominates (the collided obstacle's translucent red disc).
bool isReddish(const Rgb& c) {
  return c.r > c.g + 25 && c.r > c.b + 25;
}
/// A neutral grey between black and white (the dashed reference).
bool isNeutralGrey(const Rgb& c) {
  return c.r < 0xE0 && c.r > 0x40 && std::abs(c.r - c.g) <= 8 && std::abs(c.g - c.b) <= 8;
}
/// The muted brown of the obstacle trails (#9C755F = (156, 117, 95)), opaque or at 80 % over
/// white (about (176, 145, 127)).
::testing::AssertionResult isTrail(const Rgb& c) {
  if (c.r > c.g + 15 && c.g > c.b + 10 && c.r < 0xD0 && c.r > 0x80)
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "rgb(" << c.r << "," << c.g << "," << c.b << ") is not the trail colour";
}

// matplotlib's viridis at its ends and its middle.
constexpr Rgb kViridisTop{0xFD, 0xE7, 0x25};     // viridis(1)
constexpr Rgb kViridisBottom{0x44, 0x01, 0x54};  // viridis(0)
constexpr Rgb kViridisMiddle{0x21, 0x90, 0x8D};  // viridis(0.5)

class EpisodeFigureTest : public ofnav::plot::test::ScratchDirTest {};

// The test map: 20 x 10 cells at 0.5 m = 10 m x 5 m, origin (0, 0, 0). At 40 px/m the map is
// 400 x 200 px, s = 0.75, margin = 24 and without a title
//   pixel(x, y) = (24 + 40 x, 24 + 40 (5 - y)) = (24 + 40 x, 224 - 40 y).
// The colour bar: cb_x = 24 + 400 + round(21) = 445, width round(18) = 18 (columns 445..462),
// cb_y = 24, cb_h = max(200, round(180)) = 200 (rows 24..223).
OccupancyGrid testMap() {
  OccupancyGrid g(20, 10, 0.5);
  for (int c = 9; c <= 10; ++c) {
    for (int r = 4; r <= 5; ++r)
      g.set({c, r}, CellState::Occupied);  // x in [4.5, 5.5), y in [2, 3)
  }
  return g;
}

const Vec2 kStart{1.0, 4.0};  // pixel (64, 64)
const Vec2 kGoal{3.0, 1.25};  // pixel (144, 174)

// A hand-made episode (the poses need not follow the commands):
//  - the robot drives along y = 4 (pixel row 64; the 2.6 px wide line covers rows 62.7..65.3)
//    from x = 1 to x = 9, one step of 0.5 m per 0.5 s: steps 0..7 (x 1 -> 5) command v = 1,
//    steps 8..15 (x 5 -> 9) command v = 0; trace poses x = 1 + 0.5 i at t = 0.5 i for
//    i = 0..15, final_pose (9, 4) at t = 8. Its 5 s marker is at x = 6 (pixel 264).
//  - obstacle 0 rises along x = 9 from y = 1.5 at t = 0 to y = 3.6 at t = 8 (0.2625 m/s),
//    radius 0.3: its final disc is centred on pixel (384, 80), 12 px in radius; its 5 s marker
//    is at y = 2.8125 -> pixel (384, 111.5).
//  - obstacle 1 moves left along y = 1.4875 (pixel row 164.5) from x = 8.5 at 0.25 m/s, present
//    only while t < 4 (x > 7.5), absent at the end.
//  - the reference runs along y = 4.4875 (pixel row 44.5) from x = 1 to x = 9.
EpisodeResult testEpisode(EpisodeOutcome outcome = EpisodeOutcome::Success) {
  EpisodeResult r;
  r.metrics.outcome = outcome;
  auto obstacles = [](double t) {
    ObstacleState o0;
    o0.position = {9.0, 1.5 + 0.2625 * t};
    o0.velocity = {0.0, 0.2625};
    o0.radius = 0.3;
    ObstacleState o1;
    o1.position = {8.5 - 0.25 * t, 1.4875};
    o1.velocity = {-0.25, 0.0};
    o1.radius = 0.25;
    o1.present = t < 4.0;
    return std::vector<ObstacleState>{o0, o1};
  };
  for (int i = 0; i <= 15; ++i) {
    TraceStep st;
    st.t = 0.5 * i;
    st.pose = Pose2{1.0 + 0.5 * i, 4.0, 0.0};
    st.command = {i < 8 ? 1.0 : 0.0, 0.0};
    st.obstacles = obstacles(st.t);
    r.trace.push_back(st);
  }
  r.final_pose = Pose2{9.0, 4.0, 0.0};
  r.final_time_s = 8.0;
  r.metrics.sim_time_s = 8.0;
  r.metrics.steps = 16;
  r.final_obstacles = obstacles(8.0);
  if (outcome == EpisodeOutcome::CollisionDynamic) r.collided_obstacle = 0;
  for (int k = 0; k <= 80; ++k) r.reference.dense.push_back({1.0 + 0.1 * k, 4.4875});
  r.reference.waypoints = {{1.0, 4.4875}, {9.0, 4.4875}};
  return r;
}

EpisodeFigureOptions fixedScale(double ppm = 40.0) {
  EpisodeFigureOptions o;
  o.pixels_per_metre = ppm;
  return o;
}

}  // namespace

TEST_F(EpisodeFigureTest, WritesAValidPngOfTheExpectedSize) {
  const fs::path file = dir_ / "fig.png";
  renderEpisodeFigure(testMap(), testEpisode(), kStart, kGoal, fixedScale(), file);
  ASSERT_TRUE(fs::is_regular_file(file));
  const Png png(file);
  ASSERT_TRUE(png.ok());
  // Width: the colour bar ends at 463, then ticks, labels, "speed [m/s]" and the legend
  // ("executed path" is its widest label) and the margin.
  EXPECT_GE(png.width(), 463 + 150 + 24);
  EXPECT_LE(png.width(), 463 + 450 + 24);
  // Height: map bottom 224 plus the scale bar block and the margin.
  EXPECT_GE(png.height(), 224 + 24 + 30);
  EXPECT_LE(png.height(), 224 + 24 + 150);
  EXPECT_EQ(filesIn(dir_).size(), 1u);  // no temporaries
}

TEST_F(EpisodeFigureTest, PathSegmentsHaveTheColourOfTheirCommandedSpeed) {
  const fs::path file = dir_ / "fig.png";
  renderEpisodeFigure(testMap(), testEpisode(), kStart, kGoal, fixedScale(), file);
  const Png png(file);
  ASSERT_TRUE(png.ok());
  // v = v_max = speed_max_mps along x in [1, 5]: at x = 3 -> (144, 64), and one row up.
  EXPECT_TRUE(isColour(png.at(144, 64), kViridisTop, 1));
  EXPECT_TRUE(isColour(png.at(144, 63), kViridisTop, 1));
  EXPECT_TRUE(isColour(png.at(200, 64), kViridisTop, 1));  // x = 4.4
  // v = 0 along x in [5, 9]: at x = 7 -> (304, 64) (away from the 5 s marker at 264).
  EXPECT_TRUE(isColour(png.at(304, 64), kViridisBottom, 1));
  EXPECT_TRUE(isColour(png.at(340, 63), kViridisBottom, 1));  // x = 7.9
  // A few pixels off the path it is white.
  EXPECT_TRUE(isWhite(png.at(144, 70)));
  EXPECT_TRUE(isWhite(png.at(304, 58)));
}

TEST_F(EpisodeFigureTest, TheColourScaleFollowsSpeedMax) {
  // With speed_max_mps = 2, v = 1 is the middle of the scale; v = 0 is still the bottom.
  EpisodeFigureOptions o = fixedScale();
  o.speed_max_mps = 2.0;
  const fs::path file = dir_ / "fig.png";
  renderEpisodeFigure(testMap(), testEpisode(), kStart, kGoal, o, file);
  const Png png(file);
  ASSERT_TRUE(png.ok());
  EXPECT_TRUE(isColour(png.at(144, 64), kViridisMiddle, 1));
  EXPECT_TRUE(isColour(png.at(304, 64), kViridisBottom, 1));
  // Faster than speed_max is drawn as the top colour.
  o.speed_max_mps = 0.5;
  renderEpisodeFigure(testMap(), testEpisode(), kStart, kGoal, o, file);
  const Png clamped(file);
  ASSERT_TRUE(clamped.ok());
  EXPECT_TRUE(isColour(clamped.at(144, 64), kViridisTop, 1));
}

TEST_F(EpisodeFigureTest, TheColourBarIsRightOfTheMap) {
  const fs::path file = dir_ / "fig.png";
  renderEpisodeFigure(testMap(), testEpisode(), kStart, kGoal, fixedScale(), file);
  const Png png(file);
  ASSERT_TRUE(png.ok());
  // Columns 445..462, rows 24..223: row 24 is viridis(0.9975), row 223 viridis(0.0025),
  // row 124 viridis(0.4975).
  for (int x : {445, 454, 462}) {
    EXPECT_TRUE(isColour(png.at(x, 24), kViridisTop, 3)) << "x = " << x;
    EXPECT_TRUE(isColour(png.at(x, 223), kViridisBottom, 3)) << "x = " << x;
    EXPECT_TRUE(isColour(png.at(x, 124), kViridisMiddle, 3)) << "x = " << x;
  }
  // The colour goes monotonically from yellow (top) to purple (bottom): green falls.
  for (int y = 24; y + 10 < 224; y += 10) EXPECT_GT(png.at(454, y).g, png.at(454, y + 10).g);
  // Its 1 px frame just outside, and white between the map and the frame.
  EXPECT_TRUE(isDark(png.at(444, 124)));
  EXPECT_TRUE(isDark(png.at(463, 124)));
  EXPECT_TRUE(isDark(png.at(454, 23)));
  EXPECT_TRUE(isDark(png.at(454, 224)));
  EXPECT_TRUE(isWhite(png.at(435, 124)));
  // Tick labels (text) right of the bar, e.g. "0.5" around its middle row.
  bool ink = false;
  for (int y = 114; y < 134; ++y) {
    for (int x = 470; x < 510; ++x) ink = ink || isDark(png.at(x, y));
  }
  EXPECT_TRUE(ink);
}

TEST_F(EpisodeFigureTest, ACollisionIsMarkedWithARedXAtTheFinalPose) {
  const fs::path file = dir_ / "hit.png";
  renderEpisodeFigure(testMap(), testEpisode(EpisodeOutcome::CollisionDynamic), kStart, kGoal,
                      fixedScale(), file);
  const Png png(file);
  ASSERT_TRUE(png.ok());
  // final_pose (9, 4) -> (384, 64): the centre of the X. Its arms reach max(1.4 * 4.8, 12 * 0.75)
  // = 9 px along the diagonals; (377, 57) is 6.5 px up-left on one of them.
  EXPECT_TRUE(isRed(png.at(384, 64)));
  EXPECT_TRUE(isRed(png.at(383, 63)));
  EXPECT_TRUE(isRed(png.at(377, 57)));
  EXPECT_TRUE(isRed(png.at(390, 57)));  // up-right arm
  // The collided obstacle 0's final disc (centre (384, 80), r = 12 px) is highlighted in red.
  EXPECT_TRUE(isReddish(png.at(392, 82)));
  EXPECT_TRUE(isReddish(png.at(376, 86)));
  // The legend has a "collision" entry with a red X somewhere right of the colour bar labels.
  bool legend_red = false;
  for (int y = 0; y < png.height(); ++y) {
    for (int x = 530; x < png.width(); ++x) legend_red = legend_red || isRed(png.at(x, y));
  }
  EXPECT_TRUE(legend_red);
}

TEST_F(EpisodeFigureTest, AStaticCollisionIsMarkedToo) {
  const fs::path file = dir_ / "hit.png";
  renderEpisodeFigure(testMap(), testEpisode(EpisodeOutcome::CollisionStatic), kStart, kGoal,
                      fixedScale(), file);
  const Png png(file);
  ASSERT_TRUE(png.ok());
  EXPECT_TRUE(isRed(png.at(384, 64)));
  EXPECT_TRUE(isRed(png.at(377, 57)));
  // No obstacle was hit: obstacle 0's disc keeps its neutral tint.
  EXPECT_FALSE(isReddish(png.at(392, 82)));
}

TEST_F(EpisodeFigureTest, NoCollisionMarkerWithoutACollision) {
  for (EpisodeOutcome outcome : {EpisodeOutcome::Success, EpisodeOutcome::Timeout}) {
    const fs::path file = dir_ / "ok.png";
    EpisodeResult r = testEpisode(outcome);
    r.collided_obstacle = 0;  // ignored without a collision outcome
    renderEpisodeFigure(testMap(), r, kStart, kGoal, fixedScale(), file);
    const Png png(file);
    ASSERT_TRUE(png.ok());
    // The robot's footprint (r = 0.12 m = 4.8 px, dark outline, translucent fill) is there...
    EXPECT_FALSE(isWhite(png.at(384, 64)));
    EXPECT_FALSE(isRed(png.at(384, 64)));
    // ... but no X, and no red anywhere on the map (the goal star is the only red thing).
    EXPECT_TRUE(isWhite(png.at(377, 57)));
    EXPECT_TRUE(isWhite(png.at(390, 57)));
    EXPECT_FALSE(isReddish(png.at(392, 82)));
    int red = 0;
    for (int y = 24; y < 224; ++y) {
      for (int x = 24; x < 424; ++x) {
        if ((x - 144) * (x - 144) + (y - 174) * (y - 174) <= 15 * 15) continue;  // the goal star
        red += isRed(png.at(x, y)) ? 1 : 0;
      }
    }
    EXPECT_EQ(red, 0);
  }
}

TEST_F(EpisodeFigureTest, ObstacleTrailsAreDrawnOnlyWhilePresent) {
  const fs::path file = dir_ / "fig.png";
  EpisodeFigureOptions o = fixedScale();
  o.trail_marker_interval_s = 0.0;
  renderEpisodeFigure(testMap(), testEpisode(), kStart, kGoal, o, file);
  const Png png(file);
  ASSERT_TRUE(png.ok());
  // Obstacle 1 along row 164 (the 1.2 px line covers 163.9..165.1): present at x = 8 -> 344
  // and up to its last present sample at t = 3.5, x = 7.625 -> 329 ...
  EXPECT_TRUE(isTrail(png.at(344, 164)));
  EXPECT_TRUE(isTrail(png.at(334, 164)));  // x = 7.75
  // ... absent from t = 4 on: nothing at x = 7.4, 7 or 6.8, and no final disc.
  EXPECT_TRUE(isWhite(png.at(320, 164)));
  EXPECT_TRUE(isWhite(png.at(304, 164)));
  EXPECT_TRUE(isWhite(png.at(296, 164)));
  // Obstacle 0's final disc at (384, 80), r = 12: translucent fill (not white, not dark) and an
  // outline at 12 px from its centre.
  const Rgb fill = png.at(392, 82);
  EXPECT_FALSE(isWhite(fill));
  EXPECT_GT(fill.r, 0xC0);
  EXPECT_TRUE(isWhite(png.at(384 + 16, 80)));
}

TEST_F(EpisodeFigureTest, TimeMarkersAreDrawnEveryInterval) {
  // Obstacle 0's 5 s marker is a dot of radius 3.5 * 0.75 = 2.6 px on (384, 111.5); pixel
  // (382, 111) lies inside it but off the 1.2 px trail line along x = 384. Labels go right.
  const fs::path with = dir_ / "with.png";
  const fs::path without = dir_ / "without.png";
  renderEpisodeFigure(testMap(), testEpisode(), kStart, kGoal, fixedScale(), with);
  EpisodeFigureOptions o = fixedScale();
  o.trail_marker_interval_s = 0.0;
  renderEpisodeFigure(testMap(), testEpisode(), kStart, kGoal, o, without);
  const Png a(with);
  const Png b(without);
  ASSERT_TRUE(a.ok());
  ASSERT_TRUE(b.ok());
  EXPECT_TRUE(isTrail(a.at(382, 111)));
  EXPECT_TRUE(isWhite(b.at(382, 111)));
  // The robot's 5 s marker at x = 6 -> (264, 64): a white dot with a dark outline on the path.
  EXPECT_TRUE(isWhite(a.at(264, 64)));
  EXPECT_TRUE(isColour(b.at(264, 64), kViridisBottom, 1));
  // Its "5 s" label: ink up and to the right of the dot, absent without markers.
  auto inkIn = [](const Png& p) {
    int n = 0;
    for (int y = 44; y < 60; ++y) {
      for (int x = 268; x < 300; ++x) n += isDark(p.at(x, y)) ? 1 : 0;
    }
    return n;
  };
  EXPECT_GT(inkIn(a), 5);
  EXPECT_EQ(inkIn(b), 0);
}

TEST_F(EpisodeFigureTest, TheReferenceIsDashedGrey) {
  const fs::path file = dir_ / "fig.png";
  renderEpisodeFigure(testMap(), testEpisode(), kStart, kGoal, fixedScale(), file);
  const Png png(file);
  ASSERT_TRUE(png.ok());
  // Along row 44 (y = 4.4875), between x = 2 and 8: both dashes (grey) and gaps (white).
  int grey = 0, white = 0;
  for (int x = 104; x < 344; ++x) {
    grey += isNeutralGrey(png.at(x, 44)) ? 1 : 0;
    white += isWhite(png.at(x, 44)) ? 1 : 0;
  }
  EXPECT_GT(grey, 60);
  EXPECT_GT(white, 40);
}

TEST_F(EpisodeFigureTest, ReplannedPathsAreDrawnAsTheReferenceIs) {
  // A replanned path along y = 2.4875 (row 124), x = 2..8: dashed grey there only with it.
  const auto greyAndWhite = [&](const EpisodeResult& r) {
    const fs::path file = dir_ / "fig.png";
    renderEpisodeFigure(testMap(), r, kStart, kGoal, fixedScale(), file);
    const Png png(file);
    EXPECT_TRUE(png.ok());
    int grey = 0, white = 0;
    for (int x = 104; x < 344; ++x) {
      grey += isNeutralGrey(png.at(x, 124)) ? 1 : 0;
      white += isWhite(png.at(x, 124)) ? 1 : 0;
    }
    return std::pair{grey, white};
  };
  EpisodeResult r = testEpisode();
  EXPECT_EQ(greyAndWhite(r).first, 0);
  ofnav::ReplannedPath rp;
  rp.t = 2.0;
  for (int k = 0; k <= 60; ++k) rp.path.dense.push_back({2.0 + 0.1 * k, 2.4875});
  r.replanned.push_back(rp);
  const auto [grey, white] = greyAndWhite(r);
  EXPECT_GT(grey, 60);
  EXPECT_GT(white, 40);
  // A non-finite point in it is refused, naming it.
  r.replanned[0].path.dense[5].x() = NAN;
  try {
    renderEpisodeFigure(testMap(), r, kStart, kGoal, fixedScale(), dir_ / "bad.png");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("replanned path 0"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir_ / "bad.png"));
}

TEST_F(EpisodeFigureTest, StartGoalAndMapAreDrawn) {
  const fs::path file = dir_ / "fig.png";
  renderEpisodeFigure(testMap(), testEpisode(), kStart, kGoal, fixedScale(), file);
  const Png png(file);
  ASSERT_TRUE(png.ok());
  const Rgb s = png.at(64, 64);  // start: green (#009E73)
  EXPECT_TRUE(s.g > s.r + 60 && s.g > s.b + 20) << s.r << "," << s.g << "," << s.b;
  const Rgb g = png.at(144, 174);  // goal: red star (#D62728)
  EXPECT_TRUE(g.r > g.g + 100 && g.r > g.b + 100) << g.r << "," << g.g << "," << g.b;
  // Occupied cell (10, 5): centre (5.25, 2.75) -> (234, 114).
  EXPECT_TRUE(isDark(png.at(234, 114)));
  // Scale bar: 10 m / 5 = 2 m = 80 px from x = 24; its bar at row 248.
  EXPECT_TRUE(isDark(png.at(64, 248)));
  EXPECT_TRUE(isWhite(png.at(112, 248)));
}

TEST_F(EpisodeFigureTest, ATitleShiftsTheMapAndTheColourBarDown) {
  EpisodeFigureOptions o = fixedScale();
  o.title = "OFMPC, seed 3: collision_dynamic";
  const fs::path file = dir_ / "titled.png";
  renderEpisodeFigure(testMap(), testEpisode(EpisodeOutcome::CollisionDynamic), kStart, kGoal, o,
                      file);
  const Png png(file);
  ASSERT_TRUE(png.ok());
  // title_h = round(1.8 * 32 * 0.75) = 43.
  EXPECT_TRUE(isColour(png.at(144, 64 + 43), kViridisTop, 1));
  EXPECT_TRUE(isRed(png.at(384, 64 + 43)));
  EXPECT_TRUE(isColour(png.at(454, 24 + 43), kViridisTop, 3));
  EXPECT_TRUE(isColour(png.at(454, 223 + 43), kViridisBottom, 3));
  bool ink = false;
  for (int y = 24; y < 24 + 43; ++y) {
    for (int x = 24; x < 424; ++x) ink = ink || isDark(png.at(x, y));
  }
  EXPECT_TRUE(ink);
}

TEST_F(EpisodeFigureTest, AutomaticScaleAndATallMapGiveATallColourBar) {
  // Auto scale on the test map: 160 px/m, a 1600 x 800 px map, s = 1, margin 32; the colour
  // bar is max(800, 240) = 800 px tall at x = 32 + 1600 + 28 = 1660.
  const fs::path file = dir_ / "auto.png";
  renderEpisodeFigure(testMap(), testEpisode(), kStart, kGoal, EpisodeFigureOptions{}, file);
  const Png png(file);
  ASSERT_TRUE(png.ok());
  EXPECT_TRUE(isColour(png.at(1670, 32), kViridisTop, 3));
  EXPECT_TRUE(isColour(png.at(1670, 32 + 799), kViridisBottom, 3));
  // The path at x = 3 m, y = 4 m -> (32 + 480, 32 + 160) = (512, 192).
  EXPECT_TRUE(isColour(png.at(512, 192), kViridisTop, 1));
}

TEST_F(EpisodeFigureTest, AShortMapGetsAColourBarOfMinimumHeight) {
  // 20 x 4 cells at 0.5 m = 10 m x 2 m; at 40 px/m the map is 400 x 80 px, s = 0.75, and the
  // colour bar is max(80, round(240 * 0.75)) = 180 px tall: rows 24..203.
  OccupancyGrid g(20, 4, 0.5);
  EpisodeResult r = testEpisode();
  for (auto& st : r.trace) st.pose.y = 1.0;
  r.final_pose.y = 1.0;
  r.final_obstacles.clear();
  for (auto& st : r.trace) st.obstacles.clear();
  r.reference = {};
  const fs::path file = dir_ / "short.png";
  renderEpisodeFigure(g, r, {1.0, 1.0}, {9.0, 1.5}, fixedScale(), file);
  const Png png(file);
  ASSERT_TRUE(png.ok());
  EXPECT_GE(png.height(), 204 + 24);
  EXPECT_TRUE(isColour(png.at(454, 24), kViridisTop, 3));
  EXPECT_TRUE(isColour(png.at(454, 203), kViridisBottom, 3));
  EXPECT_TRUE(isDark(png.at(454, 204)));  // the frame below it
}

TEST_F(EpisodeFigureTest, ASingleStepTraceRenders) {
  EpisodeResult r = testEpisode();
  r.trace.resize(1);
  r.final_obstacles.clear();  // the last trace step's obstacles are drawn instead
  r.final_pose = Pose2{4.5, 4.0, 0.0};
  r.final_time_s = 0.5;
  const fs::path file = dir_ / "one.png";
  renderEpisodeFigure(testMap(), r, kStart, kGoal, fixedScale(), file);
  const Png png(file);
  ASSERT_TRUE(png.ok());
  // x = 3.5 -> 164, on the one segment (right of the "start" label, left of the footprint).
  EXPECT_TRUE(isColour(png.at(164, 64), kViridisTop, 1));
  // Obstacle 0's disc at its t = 0 position (9, 1.5) -> (384, 164), r = 12 px.
  EXPECT_FALSE(isWhite(png.at(392, 166)));
}

TEST_F(EpisodeFigureTest, AnEmptyTraceThrowsInvalidArgumentAndWritesNothing) {
  EpisodeResult r = testEpisode();
  r.trace.clear();
  const fs::path file = dir_ / "empty.png";
  try {
    renderEpisodeFigure(testMap(), r, kStart, kGoal, fixedScale(), file);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("trace"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(filesIn(dir_).empty());
}

TEST_F(EpisodeFigureTest, InvalidOptionsOrInputThrowInvalidArgumentAndWriteNothing) {
  const fs::path file = dir_ / "bad.png";
  const EpisodeResult ok = testEpisode();
  auto render = [&](const EpisodeFigureOptions& o, const EpisodeResult& r = testEpisode(),
                    const OccupancyGrid& g = testMap()) {
    renderEpisodeFigure(g, r, kStart, kGoal, o, file);
  };
  EpisodeFigureOptions o = fixedScale(-1.0);
  EXPECT_THROW(render(o), std::invalid_argument);
  o = fixedScale(NAN);
  EXPECT_THROW(render(o), std::invalid_argument);
  o = fixedScale();
  o.speed_max_mps = 0.0;
  EXPECT_THROW(render(o), std::invalid_argument);
  o.speed_max_mps = INFINITY;
  EXPECT_THROW(render(o), std::invalid_argument);
  o = fixedScale();
  o.trail_marker_interval_s = -5.0;
  EXPECT_THROW(render(o), std::invalid_argument);
  o = fixedScale();
  o.robot_radius_m = 0.0;
  EXPECT_THROW(render(o), std::invalid_argument);
  EXPECT_THROW(render(fixedScale(), ok, OccupancyGrid{}), std::invalid_argument);
  EpisodeResult bad = testEpisode();
  bad.trace[3].pose.x = NAN;
  EXPECT_THROW(render(fixedScale(), bad), std::invalid_argument);
  bad = testEpisode();
  bad.final_pose.y = INFINITY;
  EXPECT_THROW(render(fixedScale(), bad), std::invalid_argument);
  bad = testEpisode();
  bad.trace[2].obstacles[0].position.x() = NAN;
  EXPECT_THROW(render(fixedScale(), bad), std::invalid_argument);
  bad = testEpisode();
  bad.reference.dense[5].y() = NAN;
  EXPECT_THROW(render(fixedScale(), bad), std::invalid_argument);
  EXPECT_THROW(renderEpisodeFigure(testMap(), ok, {NAN, 0.0}, kGoal, fixedScale(), file),
               std::invalid_argument);
  // An absent obstacle's position is not used, so it may be anything.
  bad = testEpisode();
  bad.trace[12].obstacles[1].position.x() = NAN;
  EXPECT_NO_THROW(render(fixedScale(), bad));
  fs::remove(file);
  // A scale giving a map beyond cairo's 32767 px limit is a rendering failure.
  EXPECT_THROW(render(fixedScale(1e4)), std::runtime_error);
  EXPECT_TRUE(filesIn(dir_).empty());
}

TEST_F(EpisodeFigureTest, AMissingFolderThrowsNamingTheFileAndWritesNothing) {
  expectMissingFolderFails([&](const fs::path& file) {
    renderEpisodeFigure(testMap(), testEpisode(), kStart, kGoal, fixedScale(), file);
  });
}

TEST_F(EpisodeFigureTest, AnUnwritableDestinationThrowsAndLeavesNoFile) {
  expectFailedRenameFails([&](const fs::path& file) {
    renderEpisodeFigure(testMap(), testEpisode(), kStart, kGoal, fixedScale(), file);
  });
}

TEST_F(EpisodeFigureTest, ReplacesAnExistingFileAndIsDeterministic) {
  const fs::path file = dir_ / "fig.png";
  const fs::path again = dir_ / "again.png";
  { std::ofstream(file) << "old"; }
  renderEpisodeFigure(testMap(), testEpisode(EpisodeOutcome::CollisionDynamic), kStart, kGoal,
                      fixedScale(), file);
  renderEpisodeFigure(testMap(), testEpisode(EpisodeOutcome::CollisionDynamic), kStart, kGoal,
                      fixedScale(), again);
  EXPECT_TRUE(Png(file).ok());
  EXPECT_EQ(ofnav::plot::test::readBytes(file), ofnav::plot::test::readBytes(again));
  EXPECT_EQ(filesIn(dir_).size(), 2u);
}
