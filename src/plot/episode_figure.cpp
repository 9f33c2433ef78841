// Paper-style episode figure (Fig. 2): map, reference path, executed path coloured by commanded
// speed with a colour bar, obstacle trails with time markers and final discs, start/goal, the
// robot's final footprint, a collision marker, legend and scale bar, rendered with cairo and
// written atomically as a PNG.
//
// Layout (all in device pixels; s is the size factor of path_figure.cpp):
//
//   +-------------------------------------------------------------------------+
//   |  margin                                                                 |
//   |  [title, centred over the map]                        (only if set)     |
//   |  +-------------------------+    +--+ 1     s    +-----------+           |
//   |  |                         |    |  | 0.75  p    |  legend   |           |
//   |  |   map (world bbox,      |    |  | 0.5   e    +-----------+           |
//   |  |   x right, y up)        |    |  | 0.25  e                            |
//   |  +-------------------------+    +--+ 0     d  (colour bar, ticks, label) |
//   |  |====| 2 m   (scale bar)                                                |
//   +-------------------------------------------------------------------------+
//
// The map is placed exactly as in the path figure: with s = clamp(max(map_w_px, map_h_px) /
// 1600, 0.75, 2.5), margin = round(32 s) and title_h = round(1.8 * 32 s) with a title (else 0),
// the map's world bounding box has its top-left corner (xmin, ymax) at pixel
// (map_x0, map_y0) = (margin, margin + title_h) and a world point p is at pixel
// (map_x0 + (p.x - xmin) * ppm, map_y0 + (ymax - p.y) * ppm).
//
// The colour bar occupies the pixel columns [cb_x, cb_x + cb_w) and rows [cb_y, cb_y + cb_h)
// with cb_x = map_x0 + map_w + round(28 s), cb_w = round(24 s), cb_y = map_y0 and
// cb_h = max(map_h, round(240 s)). Row cb_y + i has exactly the colour viridis(1 - (i + 0.5) /
// cb_h) (speed_max_mps at the top, 0 at the bottom); a 1 px dark frame lies just outside it.
// Ticks and their labels [m/s] are right of it, then "speed [m/s]" (rotated), then the legend.
//
// The executed path is drawn opaque, 3.5 s px wide: the segment from trace[i].pose to the next
// pose (final_pose after the last step) has exactly the colour viridis(|v_i| / speed_max_mps)
// (clamped to [0, 1]) of its command. viridis is matplotlib's, interpolated linearly between
// its values at 0, 1/8, ..., 1: viridis(0) = #440154, viridis(1) = #FDE725. The collision X is
// #E31A1C, 4.5 s px wide, centred on final_pose. The tests rely on this.
#include "ofnav/plot/episode_figure.hpp"

#include <cairo.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "figure_common.hpp"

namespace ofnav::plot {

namespace {

using namespace detail;

constexpr std::string_view kKind = "episode figure";

// matplotlib's viridis at 0, 1/8, ..., 1.
constexpr std::array<Rgb, 9> kViridis = {hex(0x440154), hex(0x472C7A), hex(0x3B518B),
                                         hex(0x2C718E), hex(0x21908D), hex(0x27AD81),
                                         hex(0x5CC863), hex(0xAADC32), hex(0xFDE725)};

/// viridis(t) for t in [0, 1] (clamped), rounded to 8 bits per channel so that strokes of the
/// same colour can be merged and a pixel's colour is exactly this.
Rgb viridis(double t) {
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0);
  const double x = t * (kViridis.size() - 1);
  const std::size_t i = std::min(static_cast<std::size_t>(x), kViridis.size() - 2);
  const double f = x - static_cast<double>(i);
  auto mix = [f](double a, double b) { return std::round((a + f * (b - a)) * 255.0) / 255.0; };
  const Rgb& a = kViridis[i];
  const Rgb& b = kViridis[i + 1];
  return {mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b)};
}

std::uint32_t pack(const Rgb& c) {
  return (static_cast<std::uint32_t>(std::lround(c.r * 255)) << 16) |
         (static_cast<std::uint32_t>(std::lround(c.g * 255)) << 8) |
         static_cast<std::uint32_t>(std::lround(c.b * 255));
}

Vec2 position(const Pose2& p) {
  return {p.x, p.y};
}

std::string timeLabel(double t) {
  return fmt::format("{:g} s", std::round(t * 1000.0) / 1000.0);
}

/// The tick step (1, 2, 2.5 or 5 x 10^k) closest in log scale to `target`.
double niceStep(double target) {
  const double base = std::pow(10.0, std::floor(std::log10(target)));
  double best = base;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (std::abs(std::log(m * base / target)) < std::abs(std::log(best / target))) best = m * base;
  }
  return best;
}

std::vector<double> speedTicks(double vmax) {
  const double step = niceStep(vmax / 4.0);
  std::vector<double> ticks;
  for (int k = 0; k * step <= vmax * (1.0 + 1e-9) && k <= 100; ++k) ticks.push_back(k * step);
  return ticks;
}

std::string speedLabel(double v) {
  return fmt::format("{:g}", std::round(v * 1e6) / 1e6);
}

// --- Drawing pieces --------------------------------------------------------------------------
void drawRobotDot(cairo_t* cr, double x, double y, const Layout& L) {
  cairo_new_path(cr);
  cairo_arc(cr, x, y, trailDotRadius(L), 0, 2 * kPi);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_fill_preserve(cr);
  setColour(cr, kInk);
  cairo_set_line_width(cr, 1.5 * L.s);
  cairo_stroke(cr);
}

/// An obstacle's disc: translucent fill and outline in the trail colour, or red for the one hit.
void drawObstacleDisc(cairo_t* cr, double x, double y, double r, bool hit, const Layout& L) {
  cairo_set_dash(cr, nullptr, 0, 0.0);
  cairo_new_path(cr);
  cairo_arc(cr, x, y, std::max(r, 1.0), 0, 2 * kPi);
  const Rgb& c = hit ? kCollisionColour : kTrailColour;
  setColour(cr, c, hit ? 0.28 : 0.18);
  cairo_fill_preserve(cr);
  setColour(cr, c, hit ? 0.95 : 0.7);
  cairo_set_line_width(cr, (hit ? 2.5 : 1.5) * L.s);
  cairo_stroke(cr);
}

double collisionArm(double robot_px, const Layout& L) {
  return std::max(1.4 * robot_px, 12.0 * L.s);
}

void drawRobotFootprint(cairo_t* cr, const Pose2& pose, double r_px, const Frame& F,
                        const Layout& L) {
  const double x = F.px(pose.x);
  const double y = F.py(pose.y);
  cairo_set_dash(cr, nullptr, 0, 0.0);
  cairo_new_path(cr);
  cairo_arc(cr, x, y, r_px, 0, 2 * kPi);
  setColour(cr, kInk, 0.18);
  cairo_fill_preserve(cr);
  setColour(cr, kInk);
  cairo_set_line_width(cr, 1.8 * L.s);
  cairo_stroke(cr);
  // Heading: centre to rim.
  cairo_new_path(cr);
  cairo_move_to(cr, x, y);
  cairo_line_to(cr, x + r_px * std::cos(pose.yaw), y - r_px * std::sin(pose.yaw));
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_stroke(cr);
}

/// A path sample from colour 0 to colour 1 of the map (the legend's "executed path").
void gradientLine(cairo_t* cr, double x0, double x1, double y, double width) {
  cairo_pattern_t* g = cairo_pattern_create_linear(x0, y, x1, y);
  for (std::size_t i = 0; i < kViridis.size(); ++i) {
    const double t = static_cast<double>(i) / (kViridis.size() - 1);
    cairo_pattern_add_color_stop_rgb(g, t, kViridis[i].r, kViridis[i].g, kViridis[i].b);
  }
  cairo_new_path(cr);
  cairo_move_to(cr, x0, y);
  cairo_line_to(cr, x1, y);
  cairo_set_source(cr, g);
  cairo_set_line_width(cr, width);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_stroke(cr);
  cairo_pattern_destroy(g);
}

/// The colour bar image: cb_w x cb_h, row i = viridis(1 - (i + 0.5) / cb_h).
SurfacePtr colourBarImage(int w, int h, const Target& target) {
  SurfacePtr img(cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h));
  if (cairo_surface_status(img.get()) != CAIRO_STATUS_SUCCESS) {
    fail(target, "cannot create the colour bar image");
  }
  cairo_surface_flush(img.get());
  unsigned char* data = cairo_image_surface_get_data(img.get());
  const int stride = cairo_image_surface_get_stride(img.get());
  for (int r = 0; r < h; ++r) {
    const std::uint32_t px = pack(viridis(1.0 - (r + 0.5) / h));
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(r) * stride);
    std::fill(row, row + w, px);
  }
  cairo_surface_mark_dirty(img.get());
  return img;
}

// --- The figure's steps: validate, collect, lay out, draw ---------------------------------------

void validateEpisode(const OccupancyGrid& grid, const EpisodeResult& result, const Vec2& start,
                     const Vec2& goal, const EpisodeFigureOptions& options, const Target& target) {
  const auto& trace = result.trace;
  if (trace.empty()) invalid(target, "the episode has no trace (run it with keep_trace = true)");
  if (grid.width() <= 0 || grid.height() <= 0 || grid.cellCount() == 0)
    invalid(target, "the map is empty");
  if (!finite(start) || !finite(goal)) invalid(target, "start or goal is not finite");
  if (!(std::isfinite(options.pixels_per_metre) && options.pixels_per_metre >= 0.0))
    invalid(target, "pixels_per_metre must be 0 (auto) or a positive finite number");
  if (!(std::isfinite(options.speed_max_mps) && options.speed_max_mps > 0.0))
    invalid(target, "speed_max_mps must be a positive finite number");
  if (!(std::isfinite(options.trail_marker_interval_s) && options.trail_marker_interval_s >= 0.0))
    invalid(target, "trail_marker_interval_s must be 0 (none) or a positive finite number");
  if (!(std::isfinite(options.robot_radius_m) && options.robot_radius_m > 0.0))
    invalid(target, "robot_radius_m must be a positive finite number");
  auto finitePose = [](const Pose2& p) {
    return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.yaw);
  };
  auto checkObstacles = [&](const std::vector<ObstacleState>& obs, const std::string& where) {
    for (const auto& o : obs) {
      if (o.present && !(finite(o.position) && std::isfinite(o.radius) && o.radius >= 0.0))
        invalid(target, "an obstacle " + where + " has a non-finite position or radius");
    }
  };
  for (std::size_t i = 0; i < trace.size(); ++i) {
    const auto& st = trace[i];
    if (!std::isfinite(st.t) || !finitePose(st.pose) || !std::isfinite(st.command.v))
      invalid(target, fmt::format("trace step {} has a non-finite time, pose or speed", i));
    checkObstacles(st.obstacles, fmt::format("at trace step {}", i));
  }
  if (!finitePose(result.final_pose)) invalid(target, "the final pose is not finite");
  checkObstacles(result.final_obstacles, "at the end");
  for (const auto* pts : {&result.reference.dense, &result.reference.waypoints}) {
    for (const auto& p : *pts) {
      if (!finite(p)) invalid(target, "the reference path has a non-finite point");
    }
  }
  for (std::size_t i = 0; i < result.replanned.size(); ++i) {
    for (const auto* pts : {&result.replanned[i].path.dense, &result.replanned[i].path.waypoints}) {
      for (const auto& p : *pts) {
        if (!finite(p)) invalid(target, fmt::format("replanned path {} has a non-finite point", i));
      }
    }
  }
}

/// What the figure draws, taken from the episode: the robot's and each obstacle's timed points
/// (the final state appended at t_end), the obstacles' final states and the one hit.
struct EpisodeData {
  std::vector<TimedPoint> robot;
  std::vector<std::vector<TimedPoint>> trails;
  const std::vector<ObstacleState>* final_obstacles = nullptr;
  bool collision = false;
  int hit = -1;  // index into final_obstacles, or -1
  const std::vector<Vec2>* reference = nullptr;
};

EpisodeData collectEpisode(const EpisodeResult& result) {
  const auto& trace = result.trace;
  EpisodeData d;
  const double t_end =
      std::max(std::isfinite(result.final_time_s) ? result.final_time_s : 0.0, trace.back().t);
  d.robot.reserve(trace.size() + 1);
  for (const auto& st : trace) d.robot.push_back({st.t, position(st.pose), true});
  d.robot.push_back({t_end, position(result.final_pose), true});

  d.final_obstacles =
      result.final_obstacles.empty() ? &trace.back().obstacles : &result.final_obstacles;
  std::size_t n_obstacles = d.final_obstacles->size();
  for (const auto& st : trace) n_obstacles = std::max(n_obstacles, st.obstacles.size());
  d.trails.resize(n_obstacles);
  for (std::size_t j = 0; j < n_obstacles; ++j) {
    auto& tr = d.trails[j];
    for (const auto& st : trace) {
      if (j < st.obstacles.size())
        tr.push_back({st.t, st.obstacles[j].position, st.obstacles[j].present});
    }
    if (j < result.final_obstacles.size()) {
      const auto& o = result.final_obstacles[j];
      tr.push_back({t_end, o.position, o.present});
    }
  }
  d.collision = isCollision(result.metrics.outcome);
  d.hit = (d.collision && result.collided_obstacle >= 0 &&
           static_cast<std::size_t>(result.collided_obstacle) < d.final_obstacles->size())
              ? result.collided_obstacle
              : -1;
  d.reference =
      result.reference.dense.empty() ? &result.reference.waypoints : &result.reference.dense;
  return d;
}

/// Where everything goes (see the layout at the top of this file).
struct EpisodeLayout {
  MapFigureSetup map;  // the map's frame, size and layout, and the measuring context
  // colour bar
  double cb_x = 0, cb_y = 0;
  int cb_w = 0, cb_h = 0;
  double tick_len = 0, tick_font = 0, tick_label_x = 0;
  std::vector<double> ticks;
  std::string axis_label = "speed [m/s]";
  double axis_label_w = 0, axis_label_cx = 0;
  // legend
  std::vector<std::string> legend_labels;
  LegendMetrics M;
  double legend_x = 0, legend_y = 0, legend_w = 0, legend_h = 0;
  double bar_len_m = 0;
  int img_w = 0, img_h = 0;
};

EpisodeLayout layoutEpisode(const OccupancyGrid& grid, const EpisodeResult& result,
                            const EpisodeData& d, const EpisodeFigureOptions& options,
                            const Target& target) {
  EpisodeLayout y;
  y.map = mapFigureSetup(grid, options.pixels_per_metre, options.title, target);
  const Frame& F = y.map.frame;
  const Layout& L = y.map.layout;
  const int map_w = y.map.map_w, map_h = y.map.map_h;
  cairo_t* mcr = y.map.measure.get();

  // Colour bar.
  y.cb_x = F.x0 + map_w + std::round(28.0 * L.s);
  y.cb_w = static_cast<int>(std::round(24.0 * L.s));
  y.cb_y = F.y0;
  y.cb_h = std::max(map_h, static_cast<int>(std::round(240.0 * L.s)));
  y.tick_len = 6.0 * L.s;
  y.tick_font = 0.85 * L.font;
  y.tick_label_x = y.cb_x + y.cb_w + y.tick_len + 4.0 * L.s;
  y.ticks = speedTicks(options.speed_max_mps);
  setFont(mcr, y.tick_font);
  double tick_label_w = 0.0;
  for (double v : y.ticks) tick_label_w = std::max(tick_label_w, textWidth(mcr, speedLabel(v)));
  setFont(mcr, L.font);
  y.axis_label_w = textWidth(mcr, y.axis_label);
  y.axis_label_cx = y.tick_label_x + tick_label_w + 10.0 * L.s + 0.5 * L.font;
  const double cb_right = y.axis_label_cx + 0.5 * L.font;

  // Legend. The recovery's paths (sim/recovery.hpp) are drawn as the reference is; the legend
  // counts them.
  const std::size_t n_replans = result.replanned.size();
  y.legend_labels = {
      n_replans == 0 ? std::string("reference")
                     : fmt::format("reference + {} replan{}", n_replans, n_replans == 1 ? "" : "s"),
      "executed path", "obstacle trail"};
  if (d.collision) y.legend_labels.push_back("collision");
  y.M = legendMetrics(L);
  setFont(mcr, L.font);
  double label_w = 0.0;
  for (const auto& s : y.legend_labels) label_w = std::max(label_w, textWidth(mcr, s));
  y.legend_w = legendWidth(y.M, label_w);
  y.legend_h = legendHeight(y.M, y.legend_labels.size(), L);
  y.legend_x = std::round(cb_right + 28.0 * L.s);
  y.legend_y = F.y0;

  y.bar_len_m = niceLength((F.xmax - F.xmin) / 5.0);
  const double img_w_d =
      std::ceil(std::max(y.legend_x + y.legend_w + L.margin, F.x0 + y.map.title_w + L.margin));
  const double img_h_d = std::ceil(
      std::max({F.y0 + map_h + scaleBarTopGap(L) + scaleBarBlockHeight(L) + L.margin,
                y.cb_y + y.cb_h + 0.6 * y.tick_font + L.margin, y.legend_y + y.legend_h + L.margin,
                y.cb_y + 0.5 * (y.cb_h + y.axis_label_w) + L.margin}));
  checkImageSize(img_w_d, img_h_d, target);
  y.img_w = static_cast<int>(img_w_d);
  y.img_h = static_cast<int>(img_h_d);
  return y;
}

/// The reference and the recovery's replanned paths, dashed, under everything else.
void drawReferences(cairo_t* cr, const EpisodeResult& result, const EpisodeData& d, const Frame& F,
                    const Layout& L) {
  const std::vector<Vec2>& reference = *d.reference;
  if (reference.size() >= 2) {
    polyline(cr, reference, F);
    setReferenceStyle(cr, L);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0.0);
  }
  for (const ReplannedPath& rp : result.replanned) {
    const std::vector<Vec2>& pts = rp.path.dense.empty() ? rp.path.waypoints : rp.path.dense;
    if (pts.size() < 2) continue;
    polyline(cr, pts, F);
    setReferenceStyle(cr, L);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0.0);
  }
}

/// Obstacle trails (broken where an obstacle is absent), final discs at their true radius with
/// the one hit last so that it is on top, and the trails' time markers, which it returns.
std::vector<std::vector<TimeMarker>> drawObstacles(cairo_t* cr, const EpisodeData& d,
                                                   double marker_interval_s, const Frame& F,
                                                   const Layout& L) {
  for (const auto& tr : d.trails) {
    trailPath(cr, tr, F);
    setTrailStyle(cr, L);
    cairo_stroke(cr);
  }
  const auto& final_obstacles = *d.final_obstacles;
  for (std::size_t j = 0; j < final_obstacles.size(); ++j) {
    const auto& o = final_obstacles[j];
    if (!o.present || static_cast<int>(j) == d.hit) continue;
    drawObstacleDisc(cr, F.px(o.position.x()), F.py(o.position.y()), o.radius * F.ppm, false, L);
  }
  if (d.hit >= 0) {
    const auto& o = final_obstacles[static_cast<std::size_t>(d.hit)];
    drawObstacleDisc(cr, F.px(o.position.x()), F.py(o.position.y()), o.radius * F.ppm, true, L);
  }
  std::vector<std::vector<TimeMarker>> trail_markers(d.trails.size());
  for (std::size_t j = 0; j < d.trails.size(); ++j) {
    trail_markers[j] = timeMarkers(d.trails[j], marker_interval_s);
    for (const auto& m : trail_markers[j]) drawTrailDot(cr, F.px(m.p.x()), F.py(m.p.y()), L);
  }
  return trail_markers;
}

/// The executed path: one segment per step, coloured by its command's speed; consecutive
/// segments of the same colour are stroked together so that their joins are clean.
void drawExecutedPath(cairo_t* cr, const std::vector<TraceStep>& trace,
                      const std::vector<TimedPoint>& robot, double speed_max_mps, const Frame& F,
                      const Layout& L) {
  cairo_set_dash(cr, nullptr, 0, 0.0);
  cairo_set_line_width(cr, L.line_w);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  std::uint32_t run_colour = 0;
  bool in_run = false;
  auto flush = [&] {
    if (!in_run) return;
    const Rgb c{((run_colour >> 16) & 0xFF) / 255.0, ((run_colour >> 8) & 0xFF) / 255.0,
                (run_colour & 0xFF) / 255.0};
    setColour(cr, c);
    cairo_stroke(cr);
    in_run = false;
  };
  for (std::size_t i = 0; i < trace.size(); ++i) {
    const Vec2 a = robot[i].p;
    const Vec2 b = robot[i + 1].p;
    const std::uint32_t c = pack(viridis(std::abs(trace[i].command.v) / speed_max_mps));
    if (!in_run || c != run_colour) {
      flush();
      cairo_new_path(cr);
      cairo_move_to(cr, F.px(a.x()), F.py(a.y()));
      run_colour = c;
      in_run = true;
    }
    cairo_line_to(cr, F.px(b.x()), F.py(b.y()));
  }
  flush();
}

/// Time labels, sparingly: the robot's first, then each obstacle's; a marker is labelled only
/// when it is at least 4 font sizes from every label placed before, and the label fits the map.
void drawTimeLabels(cairo_t* cr, const std::vector<TimeMarker>& robot_markers,
                    const std::vector<std::vector<TimeMarker>>& trail_markers,
                    const EpisodeLayout& y) {
  const Frame& F = y.map.frame;
  const Layout& L = y.map.layout;
  const double label_font = 0.62 * L.font;
  const double min_dist = 4.0 * L.font;
  setFont(cr, label_font);
  std::vector<Vec2> placed;
  auto place = [&](const TimeMarker& m) {
    const Vec2 p{F.px(m.p.x()), F.py(m.p.y())};
    for (const auto& q : placed) {
      if ((p - q).norm() < min_dist) return;
    }
    const std::string text = timeLabel(m.t);
    const double w = textWidth(cr, text);
    const double off = trailDotRadius(L) + 3.0 * L.s;
    double x = p.x() + off;
    if (x + w > F.x0 + y.map.map_w) x = p.x() - off - w;
    double cy = p.y() - off - 0.4 * label_font;
    if (cy - 0.6 * label_font < F.y0) cy = p.y() + off + 0.4 * label_font;
    if (x < F.x0 || cy + 0.6 * label_font > F.y0 + y.map.map_h) return;
    drawText(cr, text, x, cy, true, 0.6 * L.s);
    placed.push_back(p);
  };
  for (const auto& m : robot_markers) place(m);
  for (const auto& markers : trail_markers) {
    for (const auto& m : markers) place(m);
  }
}

/// The colour bar with its frame, ticks, tick labels and axis label.
void drawSpeedBar(cairo_t* cr, const EpisodeLayout& y, double speed_max_mps, const Target& target) {
  const Layout& L = y.map.layout;
  SurfacePtr bar = colourBarImage(y.cb_w, y.cb_h, target);
  cairo_set_source_surface(cr, bar.get(), y.cb_x, y.cb_y);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
  cairo_new_path(cr);
  cairo_rectangle(cr, y.cb_x, y.cb_y, y.cb_w, y.cb_h);
  cairo_fill(cr);
  cairo_new_path(cr);
  cairo_rectangle(cr, y.cb_x - 0.5, y.cb_y - 0.5, y.cb_w + 1.0, y.cb_h + 1.0);
  setColour(cr, kInk);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
  setFont(cr, y.tick_font);
  for (double v : y.ticks) {
    const double py = y.cb_y + y.cb_h * (1.0 - v / speed_max_mps);
    cairo_new_path(cr);
    cairo_move_to(cr, y.cb_x + y.cb_w, py);
    cairo_line_to(cr, y.cb_x + y.cb_w + y.tick_len, py);
    setColour(cr, kInk);
    cairo_set_line_width(cr, 1.5 * L.s);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
    cairo_stroke(cr);
    drawText(cr, speedLabel(v), y.tick_label_x, py, false, L.s);
  }
  cairo_save(cr);
  cairo_translate(cr, y.axis_label_cx, y.cb_y + 0.5 * y.cb_h);
  cairo_rotate(cr, -kPi / 2);
  setFont(cr, L.font);
  drawText(cr, y.axis_label, -0.5 * y.axis_label_w, 0.0, false, L.s);
  cairo_restore(cr);
}

void drawEpisodeLegend(cairo_t* cr, const EpisodeLayout& y, bool collision) {
  const Layout& L = y.map.layout;
  const LegendMetrics& M = y.M;
  drawLegendBox(cr, y.legend_x, y.legend_y, y.legend_w, y.legend_h);
  const double sx = y.legend_x + M.pad;
  const double tx = sx + M.sample_w + M.sample_gap;
  auto row_y = [&](std::size_t r) { return legendRowY(M, y.legend_y, r, L); };
  // reference
  cairo_new_path(cr);
  cairo_move_to(cr, sx, row_y(0));
  cairo_line_to(cr, sx + M.sample_w, row_y(0));
  setReferenceStyle(cr, L);
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0.0);
  // executed path
  gradientLine(cr, sx, sx + M.sample_w, row_y(1), L.line_w);
  // obstacle trail
  cairo_new_path(cr);
  cairo_move_to(cr, sx, row_y(2));
  cairo_line_to(cr, sx + M.sample_w, row_y(2));
  setTrailStyle(cr, L);
  cairo_stroke(cr);
  drawTrailDot(cr, sx + 0.5 * M.sample_w, row_y(2), L);
  if (collision) {
    drawCollisionMarker(cr, sx + 0.5 * M.sample_w, row_y(3), 0.3 * L.font, L);
  }
  setFont(cr, L.font);
  for (std::size_t r = 0; r < y.legend_labels.size(); ++r) {
    drawText(cr, y.legend_labels[r], tx, row_y(r), false, L.s);
  }
}

}  // namespace

void renderEpisodeFigure(const OccupancyGrid& grid, const EpisodeResult& result, const Vec2& start,
                         const Vec2& goal, const EpisodeFigureOptions& options,
                         const std::filesystem::path& png_file) {
  const Target target{png_file, kKind};
  validateEpisode(grid, result, start, goal, options, target);
  const EpisodeData d = collectEpisode(result);
  const EpisodeLayout y = layoutEpisode(grid, result, d, options, target);
  const Frame& F = y.map.frame;
  const Layout& L = y.map.layout;

  const Canvas canvas = makeCanvas(y.img_w, y.img_h, target);
  cairo_t* cr = canvas.context.get();
  SurfacePtr img = mapImage(grid, target);
  drawMap(cr, grid, img.get(), F);

  // Lines, discs and time dots are clipped to the map (markers and labels are not).
  cairo_save(cr);
  cairo_rectangle(cr, F.x0, F.y0, y.map.map_w, y.map.map_h);
  cairo_clip(cr);
  drawReferences(cr, result, d, F, L);
  const auto trail_markers = drawObstacles(cr, d, options.trail_marker_interval_s, F, L);
  drawMapOutline(cr, grid, F, L);
  drawExecutedPath(cr, result.trace, d.robot, options.speed_max_mps, F, L);
  const std::vector<TimeMarker> robot_markers =
      timeMarkers(d.robot, options.trail_marker_interval_s);
  for (const auto& m : robot_markers) drawRobotDot(cr, F.px(m.p.x()), F.py(m.p.y()), L);
  cairo_restore(cr);

  drawStartAndGoal(cr, start, goal, F, y.map.map_w, L);
  const double robot_px = std::max(options.robot_radius_m * F.ppm, 3.0 * L.s);
  drawRobotFootprint(cr, result.final_pose, robot_px, F, L);
  if (d.collision) {
    drawCollisionMarker(cr, F.px(result.final_pose.x), F.py(result.final_pose.y),
                        collisionArm(robot_px, L), L);
  }
  drawTimeLabels(cr, robot_markers, trail_markers, y);
  drawTitle(cr, options.title, y.map.title_w, F, y.map.map_w, L);
  drawSpeedBar(cr, y, options.speed_max_mps, target);
  drawEpisodeLegend(cr, y, d.collision);
  drawScaleBar(cr, y.bar_len_m, F, y.map.map_h, L);

  writePng(cr, canvas.surface.get(), target);
}

}  // namespace ofnav::plot
