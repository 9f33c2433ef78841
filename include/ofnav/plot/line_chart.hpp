// Small multi-panel line charts drawn with cairo (the paper's Fig. 3: learning curves such as
// the cumulative success rate, the collision rate and the train/validation loss per learning
// episode). The pixel layout is documented at the top of src/plot/line_chart.cpp.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace ofnav::plot {

/// One line of a panel. x and y have the same length; a point whose y is not finite (NaN, inf)
/// is a gap: the line is broken there, not drawn across it.
struct LineSeries {
  std::string label;  ///< legend text (the legend is shown when a panel has > 1 series)
  std::vector<double> x;
  std::vector<double> y;
};

struct ChartPanel {
  std::string title;    ///< e.g. "(a) Cumulative success rate"
  std::string x_label;  ///< e.g. "learning episode"
  std::string y_label;  ///< e.g. "success rate"
  std::vector<LineSeries> series;
  /// Fixed y axis range (e.g. [0, 1]); a bound left unset comes from the data, with 5 % padding.
  std::optional<double> y_min, y_max;
  /// Logarithmic y axis (for losses). Only positive values are drawn; a point with y <= 0 is a
  /// gap, like NaN. Fixed bounds must then be positive.
  bool log_y = false;
};

struct LineChartOptions {
  std::string title;  ///< optional, drawn centred above the panels
  int panel_width_px = 640;
  int panel_height_px = 420;
};

/// Renders the panels side by side in one row and writes a PNG atomically (a temporary next to
/// the file renamed into place). The image is panels.size() * panel_width_px wide and
/// panel_height_px + title height tall (see src/plot/line_chart.cpp). Each panel has a framed
/// plot area with light grid lines, ticks with "nice" steps (1, 2 or 5 x 10^k; decades on log
/// axes) and labels, axis labels, its title, each series as a line in its Okabe-Ito palette
/// colour with small point markers, and a legend when it has more than one series.
/// The output depends only on the input (deterministic).
/// Throws std::invalid_argument (naming the file and the panel/series) when there are no
/// panels, a panel has no series, a series' x and y differ in length, a series has no finite
/// point (no finite positive one on a log axis), an x value is not finite, a fixed bound is not
/// finite (or not positive on a log axis), the y range is empty (y_min >= y_max), or the panel
/// size is out of range (width < 240, height < 180 px, or the image beyond cairo's limit).
/// Throws std::runtime_error naming the file when it cannot be written (e.g. its folder does
/// not exist); no file or temporary is left behind.
void renderLineChart(const std::vector<ChartPanel>& panels, const LineChartOptions& options,
                     const std::filesystem::path& png_file);

}  // namespace ofnav::plot
