// Paper-style path figure (Fig. 1): map, coloured paths with waypoint markers, start/goal,
// legend and scale bar, rendered with cairo and written atomically as a PNG.
//
// Layout (all in device pixels; s is a size factor, see `Layout`):
//
//   +--------------------------------------------------------------+
//   |  margin                                                      |
//   |  [title, centred over the map]                (only if set)  |
//   |  +-------------------------+   +-----------+                 |
//   |  |                         |   |  legend   |                 |
//   |  |   map (world bbox,      |   +-----------+                 |
//   |  |   x right, y up)        |                                 |
//   |  +-------------------------+                                 |
//   |  |====| 2 m   (scale bar)                                    |
//   +--------------------------------------------------------------+
//
// The map's world bounding box (of its 4 rotated corners) has its top-left corner (xmin, ymax)
// at pixel (map_x0, map_y0) = (margin, margin + title_h), both integers, and a world point p is
// at pixel (map_x0 + (p.x - xmin) * ppm, map_y0 + (ymax - p.y) * ppm). With
// s = clamp(max(map_w_px, map_h_px) / 1600, 0.75, 2.5), margin = round(32 s) and title_h = 0
// without a title. The tests rely on this.
#include "ofnav/plot/path_figure.hpp"

#include <cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "figure_common.hpp"

namespace ofnav::plot {

namespace {

using namespace detail;

constexpr double kLineAlpha = 0.85;

void drawWaypointMarker(cairo_t* cr, Marker m, const Rgb& c, double x, double y, const Layout& L) {
  cairo_new_path(cr);
  markerPath(cr, m, x, y, L.marker_r);
  setColour(cr, c);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_set_line_width(cr, 1.5 * L.s);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_MITER);
  cairo_stroke(cr);
}

}  // namespace

void renderPathFigure(const OccupancyGrid& grid, const std::vector<PathSeries>& series,
                      const Vec2& start, const Vec2& goal, const PathFigureOptions& options,
                      const std::filesystem::path& png_file) {
  const Target target{png_file, "path figure"};

  // --- Validate the input --------------------------------------------------------------------
  if (grid.width() <= 0 || grid.height() <= 0 || grid.cellCount() == 0)
    fail(target, "the map is empty");
  if (!finite(start) || !finite(goal)) fail(target, "start or goal is not finite");
  for (const auto& s : series) {
    for (const auto* pts : {&s.waypoints, &s.line}) {
      for (const auto& p : *pts) {
        if (!finite(p)) fail(target, "series '" + s.label + "' has a non-finite point");
      }
    }
  }
  if (!(std::isfinite(options.pixels_per_metre) && options.pixels_per_metre >= 0.0)) {
    fail(target, "pixels_per_metre must be 0 (auto) or a positive finite number");
  }

  // --- World bounding box of the map and the scale ---------------------------------------------
  auto [F, map_w, map_h, L, mcr, title_h, title_w] =
      mapFigureSetup(grid, options.pixels_per_metre, options.title, target);
  const double world_w = F.xmax - F.xmin;

  // Legend entries: each series, then start and goal.
  const LegendMetrics M = legendMetrics(L);
  setFont(mcr.get(), L.font);
  double label_w = std::max(textWidth(mcr.get(), "start"), textWidth(mcr.get(), "goal"));
  for (const auto& s : series) label_w = std::max(label_w, textWidth(mcr.get(), s.label));
  const std::size_t legend_rows = series.size() + 2;
  const double legend_w = legendWidth(M, label_w);
  const double legend_h = legendHeight(M, legend_rows, L);
  const double legend_gap = std::round(28.0 * L.s);

  // Scale bar below the map.
  const double bar_len_m = niceLength(world_w / 5.0);

  const double legend_x = F.x0 + map_w + legend_gap;
  const double legend_y = F.y0;
  const ImageSize size =
      sideBoxFigureSize(F, map_h, L, legend_x + legend_w, legend_y + legend_h, title_w, target);

  // --- Draw --------------------------------------------------------------------------------------
  const Canvas canvas = makeCanvas(size.width, size.height, target);
  cairo_t* cr = canvas.context.get();

  SurfacePtr img = mapImage(grid, target);
  drawMap(cr, grid, img.get(), F);
  drawMapOutline(cr, grid, F, L);

  // Path lines, in series order, translucent so that overlaps stay visible.
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  for (std::size_t i = 0; i < series.size(); ++i) {
    const auto& pts = series[i].line.empty() ? series[i].waypoints : series[i].line;
    if (pts.size() < 2) continue;
    polyline(cr, pts, F);
    setColour(cr, kPalette[i % kPalette.size()], kLineAlpha);
    cairo_set_line_width(cr, L.line_w);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_stroke(cr);
  }
  // Waypoint markers above all lines.
  if (options.show_waypoints) {
    for (std::size_t i = 0; i < series.size(); ++i) {
      for (const auto& p : series[i].waypoints) {
        drawWaypointMarker(cr, kMarkers[i % kMarkers.size()], kPalette[i % kPalette.size()],
                           F.px(p.x()), F.py(p.y()), L);
      }
    }
  }

  // Start and goal with labels (right of the marker, or left when that would leave the map).
  drawStartAndGoal(cr, start, goal, F, map_w, L);

  drawTitle(cr, options.title, title_w, F, map_w, L);

  // Legend.
  {
    drawLegendBox(cr, legend_x, legend_y, legend_w, legend_h);
    setFont(cr, L.font);
    const double sx = legend_x + M.pad;
    const double tx = sx + M.sample_w + M.sample_gap;
    auto row_y = [&](std::size_t r) { return legendRowY(M, legend_y, r, L); };
    for (std::size_t i = 0; i < series.size(); ++i) {
      const double y = row_y(i);
      const Rgb& c = kPalette[i % kPalette.size()];
      cairo_new_path(cr);
      cairo_move_to(cr, sx, y);
      cairo_line_to(cr, sx + M.sample_w, y);
      setColour(cr, c, kLineAlpha);
      cairo_set_line_width(cr, L.line_w);
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
      cairo_stroke(cr);
      if (options.show_waypoints) {
        drawWaypointMarker(cr, kMarkers[i % kMarkers.size()], c, sx + 0.5 * M.sample_w, y, L);
      }
      drawText(cr, series[i].label, tx, y, false, L.s);
    }
    const double cx = sx + 0.5 * M.sample_w;
    drawStartMarker(cr, cx, row_y(series.size()), L);
    setFont(cr, L.font);
    drawText(cr, "start", tx, row_y(series.size()), false, L.s);
    drawGoalMarker(cr, cx, row_y(series.size() + 1), L);
    drawText(cr, "goal", tx, row_y(series.size() + 1), false, L.s);
  }

  // Scale bar: a solid bar with end ticks, its label centred below.
  drawScaleBar(cr, bar_len_m, F, map_h, L);

  // --- Write atomically ----------------------------------------------------------------------
  writePng(cr, canvas.surface.get(), target);
}

}  // namespace ofnav::plot
