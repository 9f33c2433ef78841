// Tests of the cairo line chart (Fig. 3, learning curves): the PNG has the documented size, and
// pixels at known data points have the expected colours.
//
// Pixel arithmetic follows the layout documented at the top of src/plot/line_chart.cpp. With
// the default 640 x 420 px panels, s = 1, and with short y tick labels:
//   title_h = 44 with a title, else 0;  image = (n * 640) x (420 + title_h)
//   plot area of panel i: columns [640 i + 80, 640 i + 616), rows [title_h + 44, title_h + 360),
//   i.e. 536 x 316 px
//   X(x) = ax0 + (x - xlo) / (xhi - xlo) * 536,  Y(y) = ay0 + (yhi - t(y)) / (yhi - ylo) * 316
//   with the data ranges padded by 5 % (fixed y ranges are not), t = log10 on log axes.
// A series line is 2.2 px wide and opaque, so the pixel floor(X), floor(Y) on it has exactly the
// series colour; series 0 is #0072B2, series 1 #D55E00.
#include <unistd.h>

// cairo is a private dependency of ofnav::plot, so its include folder is not on our path;
// cairo.h only includes its siblings, which resolve relative to it.
#include <cairo/cairo.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "ofnav/plot/line_chart.hpp"
#include "plot_test_support.hpp"

namespace fs = std::filesystem;
using ofnav::plot::ChartPanel;
using ofnav::plot::LineChartOptions;
using ofnav::plot::LineSeries;
using ofnav::plot::renderLineChart;

namespace {

using ofnav::plot::test::isDark;
using ofnav::plot::test::isWhite;
using ofnav::plot::test::Png;
using ofnav::plot::test::Rgb;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

constexpr Rgb kBlue{0x00, 0x72, 0xB2};       // series 0
constexpr Rgb kVermilion{0xD5, 0x5E, 0x00};  // series 1

bool sameColour(const Rgb& c, const Rgb& want, int tol = 3) {
  return std::abs(c.r - want.r) <= tol && std::abs(c.g - want.g) <= tol &&
         std::abs(c.b - want.b) <= tol;
}
::testing::AssertionResult isColour(const Rgb& c, const Rgb& want) {
  if (sameColour(c, want)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "rgb(" << c.r << "," << c.g << "," << c.b << ") is not rgb(" << want.r << "," << want.g
         << "," << want.b << ")";
}

// The plot area of panel i with 640 x 420 panels and short tick labels.
struct PlotArea {
  int ax0, ax1, ay0, ay1;
};
PlotArea plotArea(int i, int title_h = 0) {
  return {640 * i + 80, 640 * i + 616, title_h + 44, title_h + 360};
}
/// Pixel column of x on an axis with range [lo, hi].
int column(const PlotArea& a, double x, double lo, double hi) {
  return static_cast<int>(std::floor(a.ax0 + (x - lo) / (hi - lo) * (a.ax1 - a.ax0)));
}
/// Pixel row of t (axis units) on an axis with range [lo, hi].
double rowExact(const PlotArea& a, double t, double lo, double hi) {
  return a.ay0 + (hi - t) / (hi - lo) * (a.ay1 - a.ay0);
}
int row(const PlotArea& a, double t, double lo, double hi) {
  return static_cast<int>(std::floor(rowExact(a, t, lo, hi)));
}

LineSeries series(std::string label, std::vector<double> x, std::vector<double> y) {
  return {std::move(label), std::move(x), std::move(y)};
}

/// x = 0, 1, ..., n - 1 with y = v everywhere.
LineSeries constant(std::string label, int n, double v) {
  LineSeries s{std::move(label), {}, {}};
  for (int i = 0; i < n; ++i) {
    s.x.push_back(i);
    s.y.push_back(v);
  }
  return s;
}

ChartPanel unitPanel(std::string title, std::vector<LineSeries> ss) {
  ChartPanel p;
  p.title = std::move(title);
  p.x_label = "learning episode";
  p.y_label = "rate";
  p.series = std::move(ss);
  p.y_min = 0.0;
  p.y_max = 1.0;
  return p;
}

class LineChartTest : public ofnav::plot::test::ScratchDirTest {};

TEST_F(LineChartTest, TwoPanelsHaveTheDocumentedSize) {
  const std::vector<ChartPanel> panels = {unitPanel("(a) success", {constant("a", 5, 0.5)}),
                                          unitPanel("(b) collision", {constant("b", 5, 0.2)})};
  const fs::path titled = dir_ / "titled.png";
  LineChartOptions o;
  o.title = "Fig. 3 learning curves";
  renderLineChart(panels, o, titled);
  {
    Png png(titled);
    ASSERT_TRUE(png.ok());
    EXPECT_EQ(png.width(), 2 * 640);
    EXPECT_EQ(png.height(), 420 + 44);
    // The dark frame lies just outside each plot area; inside, away from data, it is white.
    for (int i = 0; i < 2; ++i) {
      const PlotArea a = plotArea(i, 44);
      EXPECT_TRUE(isDark(png.at(a.ax0 - 1, (a.ay0 + a.ay1) / 2))) << "panel " << i;
      EXPECT_TRUE(isDark(png.at(a.ax1, (a.ay0 + a.ay1) / 2))) << "panel " << i;
      EXPECT_TRUE(isDark(png.at((a.ax0 + a.ax1) / 2 + 3, a.ay0 - 1))) << "panel " << i;
      EXPECT_TRUE(isDark(png.at((a.ax0 + a.ax1) / 2 + 3, a.ay1))) << "panel " << i;
      EXPECT_TRUE(isWhite(png.at(a.ax0 + 3, a.ay0 + 3))) << "panel " << i;
    }
  }
  const fs::path plain = dir_ / "plain.png";
  renderLineChart(panels, LineChartOptions{}, plain);
  {
    Png png(plain);
    ASSERT_TRUE(png.ok());
    EXPECT_EQ(png.width(), 1280);
    EXPECT_EQ(png.height(), 420);
  }
  // Other panel sizes: s = min(400 / 640, 300 / 420) = 0.625, title_h = round(27.5) = 28.
  const fs::path small = dir_ / "small.png";
  o.panel_width_px = 400;
  o.panel_height_px = 300;
  renderLineChart({panels[0], panels[1], panels[0]}, o, small);
  {
    Png png(small);
    ASSERT_TRUE(png.ok());
    EXPECT_EQ(png.width(), 3 * 400);
    EXPECT_EQ(png.height(), 300 + 28);
  }
}

TEST_F(LineChartTest, AHorizontalSeriesOnAFixedUnitAxisIsDrawnAtItsValue) {
  // Panel 1 (the second) holds y = 0.5 for x = 0..10 on [0, 1]: x range [-0.5, 10.5],
  // Y(0.5) = 44 + 0.5 * 316 = 202, Y(0.9) = 44 + 0.1 * 316 = 75.6.
  const std::vector<ChartPanel> panels = {unitPanel("(a)", {constant("other", 11, 0.1)}),
                                          unitPanel("(b)", {constant("half", 11, 0.5)})};
  const fs::path file = dir_ / "half.png";
  renderLineChart(panels, LineChartOptions{}, file);
  Png png(file);
  ASSERT_TRUE(png.ok());
  const PlotArea a = plotArea(1);
  for (double x : {0.5, 3.25, 5.5, 9.75}) {
    const int c = column(a, x, -0.5, 10.5);
    EXPECT_TRUE(isColour(png.at(c, row(a, 0.5, 0.0, 1.0)), kBlue)) << "x = " << x;
    EXPECT_FALSE(sameColour(png.at(c, row(a, 0.9, 0.0, 1.0)), kBlue, 40)) << "x = " << x;
    EXPECT_FALSE(sameColour(png.at(c, row(a, 0.5, 0.0, 1.0) - 5), kBlue, 40)) << "x = " << x;
    EXPECT_FALSE(sameColour(png.at(c, row(a, 0.5, 0.0, 1.0) + 5), kBlue, 40)) << "x = " << x;
  }
  // Panel 0's series (0.1) is in panel 0 only.
  const PlotArea a0 = plotArea(0);
  const int c0 = column(a0, 5.5, -0.5, 10.5);
  EXPECT_TRUE(isColour(png.at(c0, row(a0, 0.1, 0.0, 1.0)), kBlue));
  EXPECT_FALSE(sameColour(png.at(c0, row(a0, 0.5, 0.0, 1.0)), kBlue, 40));
  EXPECT_FALSE(sameColour(png.at(c0 + 640, row(a0, 0.1, 0.0, 1.0)), kBlue, 40));
}

TEST_F(LineChartTest, ALogAxisPlacesOneTenthAndOneHundredthADecadeApart) {
  // y = 0.1 for x in [0, 1], 0 (not drawable: a gap) at 1.5, 0.01 for x in [2, 3]. Ranges:
  // x [-0.15, 3.15]; log10 y [-2.05, -0.95] (the decade -2..-1 padded by 5 %), so the two
  // levels are 316 / 1.1 = 287.3 px apart: Y(0.1) = 58.4, Y(0.01) = 345.6.
  ChartPanel p;
  p.title = "(c) loss";
  p.x_label = "learning episode";
  p.y_label = "loss";
  p.log_y = true;
  p.series = {series("train", {0, 1, 1.5, 2, 3}, {0.1, 0.1, 0.0, 0.01, 0.01})};
  const fs::path file = dir_ / "log.png";
  renderLineChart({p}, LineChartOptions{}, file);
  Png png(file);
  ASSERT_TRUE(png.ok());
  const PlotArea a = plotArea(0);
  const double lo = -2.05, hi = -0.95;
  const int c_high = column(a, 0.5, -0.15, 3.15);
  const int c_low = column(a, 2.5, -0.15, 3.15);
  const int r_high = row(a, -1.0, lo, hi);
  const int r_low = row(a, -2.0, lo, hi);
  EXPECT_EQ(r_high, 58);
  EXPECT_EQ(r_low, 345);
  EXPECT_TRUE(isColour(png.at(c_high, r_high), kBlue));
  EXPECT_TRUE(isColour(png.at(c_low, r_low), kBlue));
  EXPECT_FALSE(sameColour(png.at(c_high, r_low), kBlue, 40));
  EXPECT_FALSE(sameColour(png.at(c_low, r_high), kBlue, 40));

  // Measured: the centres of the blue runs in the two columns are a decade (287.3 px) apart.
  auto centre = [&](int c) {
    double sum = 0.0;
    int n = 0;
    for (int r = a.ay0; r < a.ay1; ++r) {
      if (sameColour(png.at(c, r), kBlue, 3)) {
        sum += r + 0.5;
        ++n;
      }
    }
    EXPECT_GT(n, 0) << "column " << c;
    return n > 0 ? sum / n : 0.0;
  };
  const double decade = 316.0 / 1.1;
  EXPECT_NEAR(centre(c_low) - centre(c_high), decade, 1.5);
  EXPECT_NEAR(centre(c_high), rowExact(a, -1.0, lo, hi), 1.0);

  // The non-positive point is a gap: no line drops from 0.1 to 0.01 at x = 1..2.
  const int c_mid = column(a, 1.5, -0.15, 3.15);
  EXPECT_FALSE(sameColour(png.at(c_mid, row(a, -1.5, lo, hi)), kBlue, 40));

  // The decade ticks 10^-1 and 10^-2 are drawn left of the plot area at those rows.
  EXPECT_TRUE(isDark(png.at(a.ax0 - 3, r_high)));
  EXPECT_TRUE(isDark(png.at(a.ax0 - 3, r_low)));
}

TEST_F(LineChartTest, NaNGapsAreNotBridged) {
  // y = 0.2 at x = 0, 1, 3, 4 and NaN at 2 (also +inf at 6 in a second chart) on [0, 1]:
  // x range [-0.2, 4.2], Y(0.2) = 44 + 0.8 * 316 = 296.8.
  const std::vector<ChartPanel> panels = {
      unitPanel("gap", {series("s", {0, 1, 2, 3, 4}, {0.2, 0.2, kNaN, 0.2, 0.2})})};
  const fs::path file = dir_ / "gap.png";
  renderLineChart(panels, LineChartOptions{}, file);
  Png png(file);
  ASSERT_TRUE(png.ok());
  const PlotArea a = plotArea(0);
  const int r = row(a, 0.2, 0.0, 1.0);
  EXPECT_EQ(r, 296);
  for (double x : {0.5, 3.5}) {
    EXPECT_TRUE(isColour(png.at(column(a, x, -0.2, 4.2), r), kBlue)) << "x = " << x;
  }
  for (double x : {1.5, 2.0, 2.5}) {
    EXPECT_FALSE(sameColour(png.at(column(a, x, -0.2, 4.2), r), kBlue, 40)) << "x = " << x;
  }

  // An infinite y is a gap as well.
  const fs::path inf_file = dir_ / "inf.png";
  renderLineChart({unitPanel("inf", {series("s", {0, 1, 2, 3, 4}, {0.2, 0.2, kInf, 0.2, 0.2})})},
                  LineChartOptions{}, inf_file);
  Png inf_png(inf_file);
  ASSERT_TRUE(inf_png.ok());
  EXPECT_TRUE(isColour(inf_png.at(column(a, 0.5, -0.2, 4.2), r), kBlue));
  EXPECT_FALSE(sameColour(inf_png.at(column(a, 2.0, -0.2, 4.2), r), kBlue, 40));
}

TEST_F(LineChartTest, ALegendIsShownOnlyWithMoreThanOneSeries) {
  // The data lies low, so the legend goes to the top-right corner of the plot area, 8 px in.
  auto countIn = [](const Png& png, const PlotArea& a, const Rgb& c) {
    int n = 0;
    for (int y = a.ay0 + 8; y < a.ay0 + 8 + 70; ++y) {
      for (int x = a.ax1 - 8 - 260; x < a.ax1 - 8; ++x) n += sameColour(png.at(x, y), c, 3);
    }
    return n;
  };
  const fs::path two = dir_ / "two.png";
  renderLineChart({unitPanel("two", {constant("train", 6, 0.1), constant("validation", 6, 0.2)}),
                   unitPanel("one", {constant("train", 6, 0.1)})},
                  LineChartOptions{}, two);
  Png png(two);
  ASSERT_TRUE(png.ok());
  EXPECT_GT(countIn(png, plotArea(0), kBlue), 20);
  EXPECT_GT(countIn(png, plotArea(0), kVermilion), 20);
  EXPECT_EQ(countIn(png, plotArea(1), kBlue), 0);
  // The second series is drawn in the second palette colour at its value.
  const PlotArea a = plotArea(0);
  EXPECT_TRUE(isColour(png.at(column(a, 2.5, -0.25, 5.25), row(a, 0.2, 0.0, 1.0)), kVermilion));
}

TEST_F(LineChartTest, InvalidInputThrowsInvalidArgumentAndWritesNothing) {
  const fs::path file = dir_ / "bad.png";
  auto expectInvalid = [&](const std::vector<ChartPanel>& panels, const LineChartOptions& o,
                           const std::vector<std::string>& mentions, const std::string& what) {
    try {
      renderLineChart(panels, o, file);
      ADD_FAILURE() << what << ": expected std::invalid_argument";
    } catch (const std::invalid_argument& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(file.string()), std::string::npos) << what << ": " << msg;
      for (const auto& m : mentions) {
        EXPECT_NE(msg.find(m), std::string::npos) << what << ": \"" << m << "\" not in " << msg;
      }
    } catch (const std::exception& e) {
      ADD_FAILURE() << what << ": unexpected exception " << e.what();
    }
    EXPECT_TRUE(filesIn(dir_).empty()) << what;
  };
  const LineChartOptions o;
  const ChartPanel good = unitPanel("(a) ok", {constant("fine", 4, 0.5)});

  expectInvalid({}, o, {"no panels"}, "no panels");

  ChartPanel p = unitPanel("(b) Collision rate", {constant("fine", 4, 0.5)});
  p.series.push_back(series("short", {0, 1, 2}, {0.1, 0.2}));
  expectInvalid({good, p}, o, {"panel 2", "(b) Collision rate", "short", "lengths"},
                "mismatched lengths");

  p = unitPanel("(b) nan", {series("all nan", {0, 1}, {kNaN, kNaN})});
  expectInvalid({p}, o, {"(b) nan", "all nan", "no finite point"}, "no finite point");

  p = unitPanel("(b) empty", {series("empty", {}, {})});
  expectInvalid({p}, o, {"empty", "no finite point"}, "empty series");

  p = unitPanel("(b) x", {series("nan x", {0, kNaN, 2}, {0.1, 0.2, 0.3})});
  expectInvalid({p}, o, {"nan x", "x[1]"}, "NaN x");
  p = unitPanel("(b) x", {series("inf x", {0, 1, kInf}, {0.1, 0.2, 0.3})});
  expectInvalid({p}, o, {"inf x", "x[2]"}, "infinite x");
  // A NaN x is rejected even where y is NaN too.
  p = unitPanel("(b) x", {series("nan xy", {0, kNaN, 2}, {0.1, kNaN, 0.3})});
  expectInvalid({p}, o, {"nan xy"}, "NaN x with NaN y");

  p = unitPanel("(c) none", {});
  expectInvalid({p}, o, {"(c) none", "no series"}, "no series");

  p = unitPanel("(c) loss", {series("train", {0, 1, 2}, {0.0, -1.0, kNaN})});
  p.log_y = true;
  p.y_min.reset();
  p.y_max.reset();
  expectInvalid({p}, o, {"train", "positive"}, "log axis without positive values");

  p = unitPanel("(c) loss", {series("train", {0, 1}, {0.1, 0.01})});
  p.log_y = true;
  p.y_min = 0.0;
  expectInvalid({p}, o, {"y_min", "positive"}, "log axis with y_min = 0");

  p = unitPanel("(a) range", {constant("fine", 4, 0.5)});
  p.y_min = 1.0;
  p.y_max = 1.0;
  expectInvalid({p}, o, {"(a) range", "empty"}, "y_min == y_max");
  p.y_min = 2.0;
  expectInvalid({p}, o, {"(a) range", "empty"}, "y_min > y_max");
  p.y_min = kNaN;
  expectInvalid({p}, o, {"y_min", "finite"}, "NaN y_min");
  p.y_min = 0.0;
  p.y_max = kInf;
  expectInvalid({p}, o, {"y_max", "finite"}, "infinite y_max");

  LineChartOptions tiny;
  tiny.panel_width_px = 100;
  expectInvalid({good}, tiny, {"panel size"}, "too narrow");
  tiny = LineChartOptions{};
  tiny.panel_height_px = 0;
  expectInvalid({good}, tiny, {"panel size"}, "too low");
  LineChartOptions huge;
  huge.panel_width_px = 20000;
  expectInvalid({good, good}, huge, {"limit"}, "beyond cairo's limit");
}

TEST_F(LineChartTest, AMissingFolderThrowsNamingTheFileAndWritesNothing) {
  expectMissingFolderFails(
      [&](const fs::path& file) {
        renderLineChart({unitPanel("(a)", {constant("s", 3, 0.5)})}, LineChartOptions{}, file);
      },
      "fig3.png");
}

TEST_F(LineChartTest, AnUnwritableDestinationThrowsAndLeavesNoFile) {
  expectFailedRenameFails([&](const fs::path& file) {
    renderLineChart({unitPanel("(a)", {constant("s", 3, 0.5)})}, LineChartOptions{}, file);
  });
}

TEST_F(LineChartTest, RendersTheLearningCurveFigureDeterministically) {
  // A Fig. 3-like chart: (a) cumulative success rate, (b) collision rate, both on [0, 1], and
  // (c) train / validation loss on a log axis with a missing validation value.
  std::vector<double> ep, success, collision, train, val;
  int successes = 0;
  for (int i = 1; i <= 200; ++i) {
    ep.push_back(i);
    successes += (i % 7 != 0 && (i > 20 || i % 2 == 0)) ? 1 : 0;
    success.push_back(static_cast<double>(successes) / i);
    collision.push_back(0.4 * std::exp(-i / 50.0));
    train.push_back(2.0 * std::exp(-i / 40.0) + 0.01);
    val.push_back(i == 100 ? kNaN : 2.5 * std::exp(-i / 45.0) + 0.02);
  }
  ChartPanel a = unitPanel("(a) Cumulative success rate", {series("success", ep, success)});
  a.y_label = "success rate";
  ChartPanel b = unitPanel("(b) Collision rate", {series("collision", ep, collision)});
  b.y_label = "collision rate";
  ChartPanel c;
  c.title = "(c) Loss";
  c.x_label = "learning episode";
  c.y_label = "loss";
  c.log_y = true;
  c.series = {series("train", ep, train), series("validation", ep, val)};
  LineChartOptions o;
  o.title = "Learning curves";
  const fs::path file = dir_ / "fig3.png";
  const fs::path again = dir_ / "again.png";
  { std::ofstream(file) << "old"; }
  renderLineChart({a, b, c}, o, file);
  renderLineChart({a, b, c}, o, again);
  Png png(file);
  ASSERT_TRUE(png.ok());
  EXPECT_EQ(png.width(), 3 * 640);
  EXPECT_EQ(png.height(), 420 + 44);
  EXPECT_EQ(ofnav::plot::test::readBytes(file), ofnav::plot::test::readBytes(again));
  EXPECT_EQ(filesIn(dir_).size(), 2u);
}

}  // namespace
