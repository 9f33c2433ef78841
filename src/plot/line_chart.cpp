// Multi-panel line chart (the paper's Fig. 3, learning curves), rendered with cairo and written
// atomically as a PNG.
//
// Layout (all in device pixels; W x H = panel_width_px x panel_height_px, n panels):
//
//   +----------------------------+----------------------------+
//   |          [chart title, centred over the image]          |  title_h (only if set)
//   +----------------------------+----------------------------+
//   |     (a) panel title        |     (b) panel title        |
//   |   +--------------------+   |   +--------------------+   |
//   | y |  plot area  [legend]|  | y |  plot area         |   |
//   | l |  grid, lines,      |   | l |                    |   |  H
//   | a |  markers           |   | a |                    |   |
//   | b +--------------------+   | b +--------------------+   |
//   |    ticks, tick labels      |    ticks, tick labels      |
//   |        x label             |        x label             |
//   +----------------------------+----------------------------+
//                 W                            W
//
// With the size factor s = clamp(min(W / 640, H / 420), 0.5, 3):
//   image            = (n * W) x (H + title_h), title_h = round(44 s) with a title, else 0;
//   panel i          = columns [i W, (i + 1) W), rows [title_h, title_h + H);
//   plot area i      = columns [ax0, ax1), rows [ay0, ay1), all integers:
//     ax0 = i W + max(round(80 s), ceil(38 s + widest y tick label))   (= i W + round(80 s)
//           for short labels such as those of a [0, 1] axis or decades; at most i W + W / 2)
//     ax1 = (i + 1) W - round(24 s)
//     ay0 = title_h + round(44 s)
//     ay1 = title_h + H - round(60 s)
//   a data point (x, y) is at pixel
//     X = ax0 + (x - xlo) / (xhi - xlo) * (ax1 - ax0)
//     Y = ay0 + (yhi - t(y)) / (yhi - ylo) * (ay1 - ay0)
//   with t(y) = y, or log10(y) on a log axis, and the axis ranges [xlo, xhi] and [ylo, yhi]
//   (in t units):
//     - x: the finite x of the drawable points of all series, padded by 5 % of the span on
//       each side;
//     - y: y_min / y_max when set (t(y_min), t(y_max)); a bound not set is the data's min / max
//       of t(y) over the drawable points, padded by 5 % of the span on that side.
//     A degenerate span (a single value v) becomes v -+ 0.1 |v| (v -+ 1 when v = 0; -+ 0.5
//     decades on a log axis); with one fixed bound and no data beyond it, the other bound is 1
//     (1 decade on a log axis) away.
// The plot area has a 1 px dark frame just outside it (so every pixel inside it is the plot's);
// lines and markers are clipped to it. A series is drawn opaque, round-capped and 2.2 s px wide
// in palette colour k (its index in the panel): Okabe-Ito #0072B2, #D55E00, #CC79A7, #56B4E9,
// #E69F00, #009E73, then again. A point is drawable when y is finite (and > 0 on a log axis);
// the line joins consecutive drawable points only, so gaps are not bridged. Markers (filled
// circle, square, triangle, diamond by series, radius 3.2 s) are drawn at every drawable point
// (every ceil(m / 60)-th of m > 60) and always at isolated points. The legend (more than one
// series) is a box inside the plot area, 8 s from its edges, in the corner crossed by the
// fewest line segments (top right, top left, bottom right, bottom left on ties). Grid lines are
// light grey (#E6E6E6), 1 px, at the ticks. The tests rely on this.
#include "ofnav/plot/line_chart.hpp"

#include <cairo.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "figure_common.hpp"

namespace ofnav::plot {

namespace {

using namespace detail;

constexpr std::string_view kKind = "line chart";

constexpr Rgb kGridColour = hex(0xE6E6E6);
constexpr Rgb kLegendFrame = hex(0x595959);
constexpr int kMinPanelWidth = 240;
constexpr int kMinPanelHeight = 180;
constexpr std::size_t kMaxMarkersPerSeries = 60;
constexpr double kPadding = 0.05;

// The first four shapes of the map figures' (figure_common.hpp), which stay legible this small.
constexpr std::array<Marker, 4> kChartMarkers = {Marker::Circle, Marker::Square, Marker::TriangleUp,
                                                 Marker::Diamond};

std::string panelName(std::size_t i, const ChartPanel& p) {
  return p.title.empty() ? fmt::format("panel {}", i + 1)
                         : fmt::format("panel {} \"{}\"", i + 1, p.title);
}

std::string seriesName(std::size_t i, const ChartPanel& p, std::size_t k, const LineSeries& s) {
  return panelName(i, p) + (s.label.empty() ? fmt::format(", series {}", k + 1)
                                            : fmt::format(", series {} \"{}\"", k + 1, s.label));
}

/// Is y drawable on this axis?
bool drawable(double y, bool log_y) {
  return std::isfinite(y) && (!log_y || y > 0.0);
}

double axisValue(double y, bool log_y) {
  return log_y ? std::log10(y) : y;
}

struct Range {
  double lo = 0.0, hi = 1.0;
};

/// [lo, hi] of the data padded by 5 % of the span (a single value v: v -+ 0.1 |v|, or -+ 1 for
/// 0, or -+ 0.5 decades on a log axis).
Range paddedRange(double lo, double hi, bool log_axis) {
  const double span = hi - lo;
  if (span > 1e-12 * std::max(1.0, std::max(std::abs(lo), std::abs(hi)))) {
    return {lo - kPadding * span, hi + kPadding * span};
  }
  const double d = log_axis ? 0.5 : (lo != 0.0 ? 0.1 * std::abs(lo) : 1.0);
  return {lo - d, hi + d};
}

// --- Ticks -----------------------------------------------------------------------------------
struct Tick {
  double t = 0.0;  ///< position in axis units (log10 on a log axis)
  std::string label;
};

std::string linearLabel(double v, double step) {
  if (std::abs(v) < step * 1e-9) v = 0.0;  // no "-0"
  if (step >= 1e6 || step < 1e-5) return fmt::format("{:g}", v);
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  return fmt::format("{:.{}f}", v, decimals);
}

/// Ticks k * step in [lo, hi] with a nice step (1, 2 or 5 x 10^k) giving about 5 of them.
std::vector<Tick> linearTicks(double lo, double hi) {
  const double step = niceLength((hi - lo) / 5.0);
  std::vector<Tick> ticks;
  const double eps = step * 1e-9;
  for (double k = std::ceil((lo - eps) / step); k * step <= hi + eps && ticks.size() < 100; ++k) {
    const double v = k * step;
    ticks.push_back({v, linearLabel(v, step)});
  }
  return ticks;
}

/// "10" followed by the exponent in Unicode superscripts (DejaVu Sans has them).
std::string decadeLabel(int e) {
  static constexpr std::array<const char*, 10> kSup = {"\u2070", "\u00B9", "\u00B2", "\u00B3",
                                                       "\u2074", "\u2075", "\u2076", "\u2077",
                                                       "\u2078", "\u2079"};
  std::string out = "10";
  if (e < 0) out += "\u207B";
  for (char c : std::to_string(std::abs(e))) out += kSup[static_cast<std::size_t>(c - '0')];
  return out;
}

/// Log axis ticks in log10 units: decades (every few when there are more than 8); with fewer
/// than 2 decades in range, 1, 2 and 5 x 10^k; with fewer than 2 of those, linear nice ticks.
std::vector<Tick> logTicks(double lo, double hi) {
  const double eps = 1e-9;
  std::vector<Tick> ticks;
  const int e0 = static_cast<int>(std::ceil(lo - eps));
  const int e1 = static_cast<int>(std::floor(hi + eps));
  if (e1 - e0 + 1 >= 2) {
    const int n = e1 - e0 + 1;
    const int stride = n > 8 ? (n + 5) / 6 : 1;
    for (int e = e0; e <= e1; ++e) {
      if ((e - e0) % stride == 0) ticks.push_back({static_cast<double>(e), decadeLabel(e)});
    }
    return ticks;
  }
  for (int e = static_cast<int>(std::floor(lo)) - 1; e <= static_cast<int>(std::ceil(hi)); ++e) {
    for (double m : {1.0, 2.0, 5.0}) {
      const double t = e + std::log10(m);
      if (t >= lo - eps && t <= hi + eps)
        ticks.push_back({t, fmt::format("{:g}", m * std::pow(10.0, e))});
    }
  }
  if (ticks.size() >= 2) return ticks;
  ticks.clear();
  for (const Tick& k : linearTicks(std::pow(10.0, lo), std::pow(10.0, hi))) {
    if (k.t > 0.0) ticks.push_back({std::log10(k.t), k.label});
  }
  return ticks;
}

// --- Panel geometry ----------------------------------------------------------------------------
/// A panel's axes: ranges (in axis units), the plot area and its ticks.
struct Axes {
  Range x, y;
  bool log_y = false;
  int ax0 = 0, ax1 = 0, ay0 = 0, ay1 = 0;  // plot area columns [ax0, ax1), rows [ay0, ay1)
  std::vector<Tick> x_ticks, y_ticks;

  double px(double x) const {
    return ax0 + (x - this->x.lo) / (this->x.hi - this->x.lo) * (ax1 - ax0);
  }
  /// `t` in axis units.
  double pyAxis(double t) const { return ay0 + (y.hi - t) / (y.hi - y.lo) * (ay1 - ay0); }
  double py(double v) const { return pyAxis(axisValue(v, log_y)); }
};

struct Style {
  double s = 1.0;
  double tick_font = 13.0, label_font = 15.0, panel_title_font = 16.0, title_font = 20.0;
  double legend_font = 13.0;
  double line_w = 2.2, marker_r = 3.2, tick_len = 5.0;
};

Style makeStyle(int W, int H) {
  Style st;
  st.s = std::clamp(std::min(W / 640.0, H / 420.0), 0.5, 3.0);
  const double s = st.s;
  st.tick_font = 13.0 * s;
  st.label_font = 15.0 * s;
  st.panel_title_font = 16.0 * s;
  st.title_font = 20.0 * s;
  st.legend_font = 13.0 * s;
  st.line_w = 2.2 * s;
  st.marker_r = 3.2 * s;
  st.tick_len = 5.0 * s;
  return st;
}

/// Validates a panel and computes its ranges (not yet the plot area).
Axes panelRanges(std::size_t i, const ChartPanel& p, const Target& target) {
  if (p.series.empty()) invalid(target, panelName(i, p) + " has no series");
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin;
  double ymin = xmin, ymax = -xmin;
  for (std::size_t k = 0; k < p.series.size(); ++k) {
    const LineSeries& s = p.series[k];
    if (s.x.size() != s.y.size()) {
      invalid(target, fmt::format("{}: x and y have different lengths ({} vs {})",
                                  seriesName(i, p, k, s), s.x.size(), s.y.size()));
    }
    bool any = false;
    for (std::size_t j = 0; j < s.x.size(); ++j) {
      if (!std::isfinite(s.x[j])) {
        invalid(target, fmt::format("{}: x[{}] is not finite", seriesName(i, p, k, s), j));
      }
      if (!drawable(s.y[j], p.log_y)) continue;
      any = true;
      xmin = std::min(xmin, s.x[j]);
      xmax = std::max(xmax, s.x[j]);
      const double t = axisValue(s.y[j], p.log_y);
      ymin = std::min(ymin, t);
      ymax = std::max(ymax, t);
    }
    if (!any) {
      invalid(target, seriesName(i, p, k, s) +
                          (p.log_y ? " has no finite positive point (the y axis is logarithmic)"
                                   : " has no finite point"));
    }
  }
  auto checkBound = [&](const std::optional<double>& b, const char* name) {
    if (!b) return;
    if (!std::isfinite(*b))
      invalid(target, fmt::format("{}: {} is not finite", panelName(i, p), name));
    if (p.log_y && *b <= 0.0) {
      invalid(target,
              fmt::format("{}: {} must be positive on a logarithmic axis", panelName(i, p), name));
    }
  };
  checkBound(p.y_min, "y_min");
  checkBound(p.y_max, "y_max");

  Axes a;
  a.log_y = p.log_y;
  a.x = paddedRange(xmin, xmax, false);
  const double unit = 1.0;  // one unit, or one decade on a log axis
  if (p.y_min && p.y_max) {
    a.y = {axisValue(*p.y_min, p.log_y), axisValue(*p.y_max, p.log_y)};
  } else if (p.y_min) {
    const double lo = axisValue(*p.y_min, p.log_y);
    a.y = {lo, ymax > lo ? ymax + kPadding * (ymax - lo) : lo + unit};
  } else if (p.y_max) {
    const double hi = axisValue(*p.y_max, p.log_y);
    a.y = {ymin < hi ? ymin - kPadding * (hi - ymin) : hi - unit, hi};
  } else {
    a.y = paddedRange(ymin, ymax, p.log_y);
  }
  if (!(a.y.lo < a.y.hi)) {
    auto value = [&](double t) { return p.log_y ? std::pow(10.0, t) : t; };
    invalid(target, fmt::format("{}: the y range is empty (y_min {:g} >= y_max {:g})",
                                panelName(i, p), value(a.y.lo), value(a.y.hi)));
  }
  a.x_ticks = linearTicks(a.x.lo, a.x.hi);
  a.y_ticks = p.log_y ? logTicks(a.y.lo, a.y.hi) : linearTicks(a.y.lo, a.y.hi);
  return a;
}

// --- Drawing pieces ----------------------------------------------------------------------------
/// Runs of consecutive drawable points of a series, in pixels.
struct Pixel {
  double x, y;
};
std::vector<std::vector<Pixel>> seriesRuns(const LineSeries& s, const Axes& a) {
  std::vector<std::vector<Pixel>> runs;
  bool open = false;
  for (std::size_t j = 0; j < s.x.size(); ++j) {
    if (!drawable(s.y[j], a.log_y)) {
      open = false;
      continue;
    }
    if (!open) runs.emplace_back();
    runs.back().push_back({a.px(s.x[j]), a.py(s.y[j])});
    open = true;
  }
  return runs;
}

/// Does the segment p-q meet the rectangle [x0, x1] x [y0, y1]? (Liang–Barsky.)
bool segmentHitsRect(Pixel p, Pixel q, double x0, double y0, double x1, double y1) {
  double t0 = 0.0, t1 = 1.0;
  const double dx = q.x - p.x, dy = q.y - p.y;
  const std::array<double, 4> P = {-dx, dx, -dy, dy};
  const std::array<double, 4> Q = {p.x - x0, x1 - p.x, p.y - y0, y1 - p.y};
  for (int k = 0; k < 4; ++k) {
    if (P[k] == 0.0) {
      if (Q[k] < 0.0) return false;
    } else {
      const double r = Q[k] / P[k];
      if (P[k] < 0.0)
        t0 = std::max(t0, r);
      else
        t1 = std::min(t1, r);
      if (t0 > t1) return false;
    }
  }
  return true;
}

void drawTextRight(cairo_t* cr, const std::string& text, double right, double cy, double s) {
  drawText(cr, text, right - textWidth(cr, text), cy, false, s);
}
void drawTextCentred(cairo_t* cr, const std::string& text, double cx, double cy, double s) {
  drawText(cr, text, cx - 0.5 * textWidth(cr, text), cy, false, s);
}

using SeriesRuns = std::vector<std::vector<std::vector<Pixel>>>;

/// Grid lines (on pixel centres) inside the plot area.
void drawGridLines(cairo_t* cr, const Axes& a) {
  cairo_set_dash(cr, nullptr, 0, 0.0);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  cairo_set_line_width(cr, 1.0);
  setColour(cr, kGridColour);
  cairo_new_path(cr);
  for (const Tick& t : a.x_ticks) {
    const double x = std::floor(a.px(t.t)) + 0.5;
    if (x < a.ax0 || x > a.ax1) continue;
    cairo_move_to(cr, x, a.ay0);
    cairo_line_to(cr, x, a.ay1);
  }
  for (const Tick& t : a.y_ticks) {
    const double y = std::floor(a.pyAxis(t.t)) + 0.5;
    if (y < a.ay0 || y > a.ay1) continue;
    cairo_move_to(cr, a.ax0, y);
    cairo_line_to(cr, a.ax1, y);
  }
  cairo_stroke(cr);
}

/// The series, clipped to the plot area: lines through each run of drawable points, and markers
/// (at most kMaxMarkersPerSeries a series, evenly strided).
void drawSeries(cairo_t* cr, const ChartPanel& p, const Axes& a, const SeriesRuns& all_runs,
                const Style& st) {
  const double pw = a.ax1 - a.ax0;
  const double ph = a.ay1 - a.ay0;
  cairo_save(cr);
  cairo_rectangle(cr, a.ax0, a.ay0, pw, ph);
  cairo_clip(cr);
  cairo_set_line_width(cr, st.line_w);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (std::size_t k = 0; k < p.series.size(); ++k) {
    const auto& runs = all_runs[k];
    const Rgb& colour = kPalette[k % kPalette.size()];
    setColour(cr, colour);
    cairo_new_path(cr);
    for (const auto& run : runs) {
      if (run.size() < 2) continue;
      cairo_move_to(cr, run[0].x, run[0].y);
      for (std::size_t j = 1; j < run.size(); ++j) cairo_line_to(cr, run[j].x, run[j].y);
    }
    cairo_stroke(cr);
    std::size_t m = 0;
    for (const auto& run : runs) m += run.size();
    const std::size_t stride =
        m > kMaxMarkersPerSeries ? (m + kMaxMarkersPerSeries - 1) / kMaxMarkersPerSeries : 1;
    const Marker shape = kChartMarkers[k % kChartMarkers.size()];
    cairo_new_path(cr);
    std::size_t idx = 0;
    for (const auto& run : runs) {
      for (const Pixel& q : run) {
        if (idx % stride == 0 || run.size() == 1) markerPath(cr, shape, q.x, q.y, st.marker_r);
        ++idx;
      }
    }
    cairo_fill(cr);
  }
  cairo_restore(cr);
}

/// The frame just outside the plot area, the ticks and their labels.
void drawFrameAndTicks(cairo_t* cr, const Axes& a, const Style& st) {
  const double s = st.s;
  const double pw = a.ax1 - a.ax0;
  const double ph = a.ay1 - a.ay0;
  setColour(cr, kInk);
  cairo_set_line_width(cr, 1.0);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_MITER);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  cairo_new_path(cr);
  cairo_rectangle(cr, a.ax0 - 0.5, a.ay0 - 0.5, pw + 1.0, ph + 1.0);
  cairo_stroke(cr);
  setFont(cr, st.tick_font);
  cairo_set_line_width(cr, std::max(1.0, 1.2 * s));
  for (const Tick& t : a.x_ticks) {
    const double x = a.px(t.t);
    if (x < a.ax0 - 0.5 || x > a.ax1 + 0.5) continue;
    cairo_new_path(cr);
    cairo_move_to(cr, x, a.ay1 + 0.5);
    cairo_line_to(cr, x, a.ay1 + 0.5 + st.tick_len);
    setColour(cr, kInk);
    cairo_stroke(cr);
    drawTextCentred(cr, t.label, x, a.ay1 + st.tick_len + 4.0 * s + 0.5 * st.tick_font, s);
  }
  for (const Tick& t : a.y_ticks) {
    const double y = a.pyAxis(t.t);
    if (y < a.ay0 - 0.5 || y > a.ay1 + 0.5) continue;
    cairo_new_path(cr);
    cairo_move_to(cr, a.ax0 - 0.5, y);
    cairo_line_to(cr, a.ax0 - 0.5 - st.tick_len, y);
    setColour(cr, kInk);
    cairo_stroke(cr);
    drawTextRight(cr, t.label, a.ax0 - st.tick_len - 3.0 * s, y, s);
  }
}

/// The axis labels and the panel's title.
void drawAxisLabels(cairo_t* cr, const ChartPanel& p, const Axes& a, int panel_x, int panel_y,
                    const Style& st) {
  const double s = st.s;
  const double pw = a.ax1 - a.ax0;
  const double ph = a.ay1 - a.ay0;
  setFont(cr, st.label_font);
  if (!p.x_label.empty()) {
    drawTextCentred(cr, p.x_label, a.ax0 + 0.5 * pw,
                    a.ay1 + st.tick_len + 8.0 * s + 1.2 * st.tick_font + 0.5 * st.label_font, s);
  }
  if (!p.y_label.empty()) {
    cairo_save(cr);
    cairo_translate(cr, panel_x + 8.0 * s + 0.5 * st.label_font, a.ay0 + 0.5 * ph);
    cairo_rotate(cr, -kPi / 2);
    drawTextCentred(cr, p.y_label, 0.0, 0.0, s);
    cairo_restore(cr);
  }
  if (!p.title.empty()) {
    setFont(cr, st.panel_title_font, true);
    const double w = textWidth(cr, p.title);
    const double x = std::max(panel_x + 8.0 * s, a.ax0 + 0.5 * (pw - w));
    drawText(cr, p.title, x, panel_y + 22.0 * s, false, s);
  }
}

/// The legend (with more than one series), in the corner crossed by the fewest segments.
void drawPanelLegend(cairo_t* cr, const ChartPanel& p, const Axes& a, const SeriesRuns& all_runs,
                     const Style& st) {
  const double s = st.s;
  if (p.series.size() > 1) {
    setFont(cr, st.legend_font);
    double label_w = 0.0;
    for (const auto& ser : p.series) label_w = std::max(label_w, textWidth(cr, ser.label));
    const double pad = 8.0 * s;
    const double row = 1.5 * st.legend_font;
    const double sample_w = 28.0 * s;
    const double gap = 8.0 * s;
    const double lw = std::ceil(2 * pad + sample_w + gap + label_w);
    const double lh = std::ceil(2 * pad + p.series.size() * row - 0.3 * st.legend_font);
    const double inset = std::round(8.0 * s);
    const std::array<Pixel, 4> corners = {
        Pixel{a.ax1 - inset - lw, a.ay0 + inset}, Pixel{a.ax0 + inset, a.ay0 + inset},
        Pixel{a.ax1 - inset - lw, a.ay1 - inset - lh}, Pixel{a.ax0 + inset, a.ay1 - inset - lh}};
    std::size_t best = 0;
    std::size_t best_hits = std::numeric_limits<std::size_t>::max();
    for (std::size_t c = 0; c < corners.size(); ++c) {
      const double x0 = corners[c].x, y0 = corners[c].y;
      std::size_t hits = 0;
      for (const auto& runs : all_runs) {
        for (const auto& run : runs) {
          for (std::size_t j = 0; j < run.size(); ++j) {
            const Pixel q = j + 1 < run.size() ? run[j + 1] : run[j];
            if (segmentHitsRect(run[j], q, x0, y0, x0 + lw, y0 + lh)) ++hits;
          }
        }
      }
      if (hits < best_hits) {
        best_hits = hits;
        best = c;
      }
    }
    const double lx = std::round(corners[best].x);
    const double ly = std::round(corners[best].y);
    cairo_new_path(cr);
    cairo_rectangle(cr, lx + 0.5, ly + 0.5, lw, lh);
    cairo_set_source_rgba(cr, 1, 1, 1, 0.9);
    cairo_fill_preserve(cr);
    setColour(cr, kLegendFrame);
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
    const double sx = lx + pad;
    const double tx = sx + sample_w + gap;
    for (std::size_t k = 0; k < p.series.size(); ++k) {
      const double cy = ly + pad + (k + 0.5) * row - 0.15 * st.legend_font;
      setColour(cr, kPalette[k % kPalette.size()]);
      cairo_new_path(cr);
      cairo_move_to(cr, sx, cy);
      cairo_line_to(cr, sx + sample_w, cy);
      cairo_set_line_width(cr, st.line_w);
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
      cairo_stroke(cr);
      cairo_new_path(cr);
      markerPath(cr, kChartMarkers[k % kChartMarkers.size()], sx + 0.5 * sample_w, cy, st.marker_r);
      cairo_fill(cr);
      drawText(cr, p.series[k].label, tx, cy, false, s);
    }
  }
}

void drawPanel(cairo_t* cr, const ChartPanel& p, const Axes& a, int panel_x, int panel_y, int W,
               int H, const Style& st) {
  cairo_save(cr);
  cairo_rectangle(cr, panel_x, panel_y, W, H);
  cairo_clip(cr);
  drawGridLines(cr, a);
  SeriesRuns all_runs;
  all_runs.reserve(p.series.size());
  for (const auto& ser : p.series) all_runs.push_back(seriesRuns(ser, a));
  drawSeries(cr, p, a, all_runs, st);
  drawFrameAndTicks(cr, a, st);
  drawAxisLabels(cr, p, a, panel_x, panel_y, st);
  drawPanelLegend(cr, p, a, all_runs, st);
  cairo_restore(cr);
}

}  // namespace

void renderLineChart(const std::vector<ChartPanel>& panels, const LineChartOptions& options,
                     const std::filesystem::path& png_file) {
  const Target target{png_file, kKind};
  const int W = options.panel_width_px;
  const int H = options.panel_height_px;

  // --- Validate the input and compute the ranges ----------------------------------------------
  if (panels.empty()) invalid(target, "there are no panels");
  if (W < kMinPanelWidth || H < kMinPanelHeight) {
    invalid(target, fmt::format("the panel size {} x {} px is below the minimum {} x {} px", W, H,
                                kMinPanelWidth, kMinPanelHeight));
  }
  const Style st = makeStyle(W, H);
  const double s = st.s;
  const int title_h = options.title.empty() ? 0 : static_cast<int>(std::round(44.0 * s));
  const double img_w_d = static_cast<double>(panels.size()) * W;
  const double img_h_d = static_cast<double>(H) + title_h;
  if (img_w_d > kMaxImageSidePx || img_h_d > kMaxImageSidePx) {
    invalid(target, fmt::format("the chart would be {:.0f} x {:.0f} px (cairo's limit is {} px)",
                                img_w_d, img_h_d, kMaxImageSidePx));
  }
  std::vector<Axes> axes;
  axes.reserve(panels.size());
  for (std::size_t i = 0; i < panels.size(); ++i) axes.push_back(panelRanges(i, panels[i], target));

  // --- Plot areas --------------------------------------------------------------------------------
  const ContextPtr mcr = measuringContext(target);
  setFont(mcr.get(), st.tick_font);
  for (std::size_t i = 0; i < panels.size(); ++i) {
    Axes& a = axes[i];
    double label_w = 0.0;
    for (const Tick& t : a.y_ticks) label_w = std::max(label_w, textWidth(mcr.get(), t.label));
    const int left = std::min(std::max(static_cast<int>(std::round(80.0 * s)),
                                       static_cast<int>(std::ceil(38.0 * s + label_w))),
                              W / 2);
    const int panel_x = static_cast<int>(i) * W;
    a.ax0 = panel_x + left;
    a.ax1 = panel_x + W - static_cast<int>(std::round(24.0 * s));
    a.ay0 = title_h + static_cast<int>(std::round(44.0 * s));
    a.ay1 = title_h + H - static_cast<int>(std::round(60.0 * s));
  }

  // --- Draw --------------------------------------------------------------------------------------
  const Canvas canvas = makeCanvas(static_cast<int>(img_w_d), static_cast<int>(img_h_d), target);
  cairo_t* cr = canvas.context.get();
  for (std::size_t i = 0; i < panels.size(); ++i) {
    drawPanel(cr, panels[i], axes[i], static_cast<int>(i) * W, title_h, W, H, st);
  }
  if (!options.title.empty()) {
    setFont(cr, st.title_font, true);
    const double w = textWidth(cr, options.title);
    drawText(cr, options.title, std::max(8.0 * s, 0.5 * (img_w_d - w)), 0.5 * title_h + 2.0 * s,
             false, s);
  }
  writePng(cr, canvas.surface.get(), target);
}

}  // namespace ofnav::plot
