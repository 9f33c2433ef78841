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
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

#include "ofnav/io/atomic_file.hpp"

namespace ofnav::plot {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr const char* kFont = "DejaVu Sans";
constexpr double kAutoLongSidePx = 1600.0;  // auto scale: long side of the map in pixels
constexpr double kMinPxPerCell = 2.0;       // auto scale never goes below this ...
constexpr double kMaxMapSidePx = 16384.0;   // ... unless the map would exceed this
constexpr int kMaxImageSidePx = 32767;      // cairo's limit

struct Rgb {
  double r, g, b;
};
constexpr Rgb hex(std::uint32_t v) {
  return {((v >> 16) & 0xFF) / 255.0, ((v >> 8) & 0xFF) / 255.0, (v & 0xFF) / 255.0};
}

// Okabe–Ito (colour-blind safe). Bluish green comes last because the start marker is green;
// yellow is left out (invisible on white).
constexpr std::array<Rgb, 6> kPalette = {hex(0x0072B2), hex(0xD55E00), hex(0xCC79A7),
                                         hex(0x56B4E9), hex(0xE69F00), hex(0x009E73)};
constexpr Rgb kFreeColour = hex(0xFFFFFF);
constexpr Rgb kOccupiedColour = hex(0x222222);
constexpr Rgb kUnknownColour = hex(0xBBBBBB);
constexpr Rgb kStartColour = hex(0x009E73);
constexpr Rgb kGoalColour = hex(0xD62728);
constexpr Rgb kInk = hex(0x1A1A1A);
constexpr double kLineAlpha = 0.85;

enum class Marker { Circle, Square, TriangleUp, Diamond, TriangleDown, Pentagon, Hexagon };
constexpr std::array<Marker, 7> kMarkers = {
    Marker::Circle,       Marker::Square,   Marker::TriangleUp, Marker::Diamond,
    Marker::TriangleDown, Marker::Pentagon, Marker::Hexagon};

// --- RAII for cairo ------------------------------------------------------------------------
struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};
using SurfacePtr = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using ContextPtr = std::unique_ptr<cairo_t, ContextDeleter>;

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& what) {
  throw std::runtime_error(file.string() + ": cannot render path figure: " + what);
}

void setColour(cairo_t* cr, const Rgb& c, double alpha = 1.0) {
  cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha);
}

// --- Geometry of the figure ---------------------------------------------------------------
struct Frame {
  double xmin = 0, xmax = 0, ymin = 0, ymax = 0;  // world bbox of the map [m]
  double ppm = 1;                                 // pixels per metre
  double x0 = 0, y0 = 0;                          // pixel of (xmin, ymax)

  double px(double x) const { return x0 + (x - xmin) * ppm; }
  double py(double y) const { return y0 + (ymax - y) * ppm; }
};

struct Layout {
  double s = 1;  // size factor for text, lines and markers
  double margin = 0;
  double font = 0;        // legend / label font size [px]
  double title_font = 0;  // title font size [px]
  double line_w = 0;      // path line width [px]
  double marker_r = 0;    // waypoint marker radius [px]
};

// --- Markers -------------------------------------------------------------------------------
void polygonPath(cairo_t* cr, double cx, double cy, double r, int n, double phase) {
  for (int i = 0; i < n; ++i) {
    const double a = phase + 2.0 * kPi * i / n;
    const double x = cx + r * std::cos(a);
    const double y = cy - r * std::sin(a);
    if (i == 0)
      cairo_move_to(cr, x, y);
    else
      cairo_line_to(cr, x, y);
  }
  cairo_close_path(cr);
}

void markerPath(cairo_t* cr, Marker m, double cx, double cy, double r) {
  cairo_new_sub_path(cr);
  switch (m) {
    case Marker::Circle:
      cairo_arc(cr, cx, cy, r, 0, 2 * kPi);
      cairo_close_path(cr);
      break;
    case Marker::Square: {
      const double h = r * 0.88;  // equal visual area-ish with the circle
      cairo_rectangle(cr, cx - h, cy - h, 2 * h, 2 * h);
      break;
    }
    case Marker::TriangleUp:
      polygonPath(cr, cx, cy + 0.15 * r, 1.3 * r, 3, kPi / 2);
      break;
    case Marker::TriangleDown:
      polygonPath(cr, cx, cy - 0.15 * r, 1.3 * r, 3, -kPi / 2);
      break;
    case Marker::Diamond:
      polygonPath(cr, cx, cy, 1.25 * r, 4, kPi / 2);
      break;
    case Marker::Pentagon:
      polygonPath(cr, cx, cy, 1.12 * r, 5, kPi / 2);
      break;
    case Marker::Hexagon:
      polygonPath(cr, cx, cy, 1.08 * r, 6, 0);
      break;
  }
}

void starPath(cairo_t* cr, double cx, double cy, double r) {
  const double inner = r * 0.42;
  for (int i = 0; i < 10; ++i) {
    const double a = kPi / 2 + kPi * i / 5;
    const double rr = (i % 2 == 0) ? r : inner;
    const double x = cx + rr * std::cos(a);
    const double y = cy - rr * std::sin(a);
    if (i == 0)
      cairo_move_to(cr, x, y);
    else
      cairo_line_to(cr, x, y);
  }
  cairo_close_path(cr);
}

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

void drawStartMarker(cairo_t* cr, double x, double y, const Layout& L) {
  cairo_new_path(cr);
  cairo_arc(cr, x, y, 11.0 * L.s, 0, 2 * kPi);
  setColour(cr, kStartColour);
  cairo_fill_preserve(cr);
  setColour(cr, kInk);
  cairo_set_line_width(cr, 2.0 * L.s);
  cairo_stroke(cr);
}

void drawGoalMarker(cairo_t* cr, double x, double y, const Layout& L) {
  cairo_new_path(cr);
  starPath(cr, x, y, 17.0 * L.s);
  setColour(cr, kGoalColour);
  cairo_fill_preserve(cr);
  setColour(cr, kInk);
  cairo_set_line_width(cr, 2.0 * L.s);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_stroke(cr);
}

// --- Text ----------------------------------------------------------------------------------
void setFont(cairo_t* cr, double size, bool bold = false) {
  cairo_select_font_face(cr, kFont, CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

double textWidth(cairo_t* cr, const std::string& text) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, text.c_str(), &e);
  return e.x_advance;
}

/// Draws `text` with its left end at x and its vertical centre (of the font's ascent) at cy.
/// With `halo`, a white outline keeps it legible over obstacles and paths.
void drawText(cairo_t* cr, const std::string& text, double x, double cy, bool halo, double s) {
  cairo_font_extents_t fe;
  cairo_font_extents(cr, &fe);
  const double baseline = cy + 0.5 * (fe.ascent - fe.descent) * 0.9;
  cairo_new_path(cr);
  cairo_move_to(cr, x, baseline);
  if (halo) {
    cairo_text_path(cr, text.c_str());
    cairo_set_source_rgba(cr, 1, 1, 1, 0.9);
    cairo_set_line_width(cr, 5.0 * s);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_stroke_preserve(cr);
    setColour(cr, kInk);
    cairo_fill(cr);
  } else {
    setColour(cr, kInk);
    cairo_show_text(cr, text.c_str());
  }
}

// --- Scale bar -----------------------------------------------------------------------------
/// The "nice" length (1, 2 or 5 x 10^k m) closest (in log scale) to `target` metres.
double niceLength(double target) {
  const double k = std::floor(std::log10(target));
  const double base = std::pow(10.0, k);
  double best = base;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (std::abs(std::log(m * base / target)) < std::abs(std::log(best / target))) best = m * base;
  }
  return best;
}

std::string lengthLabel(double metres) {
  if (metres >= 1000.0) return fmt::format("{:g} km", metres / 1000.0);
  if (metres >= 1.0) return fmt::format("{:g} m", metres);
  if (metres >= 0.01) return fmt::format("{:g} cm", std::round(metres * 1e4) / 1e2);
  return fmt::format("{:g} mm", std::round(metres * 1e6) / 1e3);
}

// --- The map ------------------------------------------------------------------------------
SurfacePtr mapImage(const OccupancyGrid& grid, const std::filesystem::path& file) {
  const int w = grid.width();
  const int h = grid.height();
  SurfacePtr img(cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h));
  if (cairo_surface_status(img.get()) != CAIRO_STATUS_SUCCESS) {
    fail(file, fmt::format("cannot create a {} x {} map image: {}", w, h,
                           cairo_status_to_string(cairo_surface_status(img.get()))));
  }
  cairo_surface_flush(img.get());
  unsigned char* data = cairo_image_surface_get_data(img.get());
  const int stride = cairo_image_surface_get_stride(img.get());
  auto pack = [](const Rgb& c) {
    return (static_cast<std::uint32_t>(std::lround(c.r * 255)) << 16) |
           (static_cast<std::uint32_t>(std::lround(c.g * 255)) << 8) |
           static_cast<std::uint32_t>(std::lround(c.b * 255));
  };
  const std::uint32_t free_px = pack(kFreeColour);
  const std::uint32_t occ_px = pack(kOccupiedColour);
  const std::uint32_t unk_px = pack(kUnknownColour);
  for (int r = 0; r < h; ++r) {
    // Image row 0 is the top, grid row 0 the bottom.
    auto* row =
        reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(h - 1 - r) * stride);
    for (int c = 0; c < w; ++c) {
      switch (grid.at({c, r})) {
        case CellState::Free:
          row[c] = free_px;
          break;
        case CellState::Occupied:
          row[c] = occ_px;
          break;
        case CellState::Unknown:
          row[c] = unk_px;
          break;
      }
    }
  }
  cairo_surface_mark_dirty(img.get());
  return img;
}

void drawMap(cairo_t* cr, const OccupancyGrid& grid, cairo_surface_t* img, const Frame& F) {
  cairo_save(cr);
  // image pixel (ix, iy) -> grid (ix, H - iy) -> world -> device.
  cairo_translate(cr, F.x0, F.y0);
  cairo_scale(cr, F.ppm, -F.ppm);
  cairo_translate(cr, -F.xmin, -F.ymax);
  cairo_translate(cr, grid.origin().x, grid.origin().y);
  cairo_rotate(cr, grid.origin().yaw);
  cairo_scale(cr, grid.resolution(), grid.resolution());
  cairo_translate(cr, 0, grid.height());
  cairo_scale(cr, 1, -1);
  cairo_set_source_surface(cr, img, 0, 0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
  cairo_pattern_set_extend(cairo_get_source(cr), CAIRO_EXTEND_PAD);  // no grey seam at edges
  cairo_rectangle(cr, 0, 0, grid.width(), grid.height());
  cairo_fill(cr);
  cairo_restore(cr);
}

void drawMapOutline(cairo_t* cr, const OccupancyGrid& grid, const Frame& F, const Layout& L) {
  const std::array<Vec2, 4> corners = {
      grid.gridToWorld({0.0, 0.0}), grid.gridToWorld({double(grid.width()), 0.0}),
      grid.gridToWorld({double(grid.width()), double(grid.height())}),
      grid.gridToWorld({0.0, double(grid.height())})};
  cairo_new_path(cr);
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const double x = F.px(corners[i].x());
    const double y = F.py(corners[i].y());
    if (i == 0)
      cairo_move_to(cr, x, y);
    else
      cairo_line_to(cr, x, y);
  }
  cairo_close_path(cr);
  setColour(cr, kInk);
  cairo_set_line_width(cr, 1.5 * L.s);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_MITER);
  cairo_stroke(cr);
}

bool finite(const Vec2& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y());
}

}  // namespace

void renderPathFigure(const OccupancyGrid& grid, const std::vector<PathSeries>& series,
                      const Vec2& start, const Vec2& goal, const PathFigureOptions& options,
                      const std::filesystem::path& png_file) {
  // --- Validate the input --------------------------------------------------------------------
  if (grid.width() <= 0 || grid.height() <= 0 || grid.cellCount() == 0)
    fail(png_file, "the map is empty");
  if (!finite(start) || !finite(goal)) fail(png_file, "start or goal is not finite");
  for (const auto& s : series) {
    for (const auto* pts : {&s.waypoints, &s.line}) {
      for (const auto& p : *pts) {
        if (!finite(p)) fail(png_file, "series '" + s.label + "' has a non-finite point");
      }
    }
  }
  if (!(std::isfinite(options.pixels_per_metre) && options.pixels_per_metre >= 0.0)) {
    fail(png_file, "pixels_per_metre must be 0 (auto) or a positive finite number");
  }

  // --- World bounding box of the map and the scale ---------------------------------------------
  Frame F;
  {
    const double w = grid.width();
    const double h = grid.height();
    const std::array<Vec2, 4> corners = {grid.gridToWorld({0, 0}), grid.gridToWorld({w, 0}),
                                         grid.gridToWorld({0, h}), grid.gridToWorld({w, h})};
    F.xmin = F.xmax = corners[0].x();
    F.ymin = F.ymax = corners[0].y();
    for (const auto& c : corners) {
      F.xmin = std::min(F.xmin, c.x());
      F.xmax = std::max(F.xmax, c.x());
      F.ymin = std::min(F.ymin, c.y());
      F.ymax = std::max(F.ymax, c.y());
    }
  }
  const double world_w = F.xmax - F.xmin;
  const double world_h = F.ymax - F.ymin;
  const double long_m = std::max(world_w, world_h);
  if (options.pixels_per_metre > 0.0) {
    F.ppm = options.pixels_per_metre;
  } else {
    F.ppm = std::max(kAutoLongSidePx / long_m, kMinPxPerCell / grid.resolution());
    F.ppm = std::min(F.ppm, kMaxMapSidePx / long_m);
  }
  const double map_w_d = std::max(1.0, std::ceil(world_w * F.ppm - 1e-6));
  const double map_h_d = std::max(1.0, std::ceil(world_h * F.ppm - 1e-6));
  if (map_w_d > kMaxImageSidePx || map_h_d > kMaxImageSidePx) {
    fail(png_file,
         fmt::format("the map would be {:.0f} x {:.0f} px at {:g} px/m (cairo's limit is {} px)",
                     map_w_d, map_h_d, F.ppm, kMaxImageSidePx));
  }
  const int map_w = static_cast<int>(map_w_d);
  const int map_h = static_cast<int>(map_h_d);

  Layout L;
  L.s = std::clamp(std::max(map_w, map_h) / kAutoLongSidePx, 0.75, 2.5);
  L.margin = std::round(32.0 * L.s);
  L.font = 26.0 * L.s;
  L.title_font = 32.0 * L.s;
  L.line_w = 3.5 * L.s;
  L.marker_r = 6.5 * L.s;

  // A scratch context to measure text.
  SurfacePtr scratch(cairo_image_surface_create(CAIRO_FORMAT_RGB24, 1, 1));
  ContextPtr mcr(cairo_create(scratch.get()));
  if (cairo_status(mcr.get()) != CAIRO_STATUS_SUCCESS)
    fail(png_file, "cannot create a cairo context");

  const double title_h = options.title.empty() ? 0.0 : std::round(L.title_font * 1.8);
  double title_w = 0.0;
  if (!options.title.empty()) {
    setFont(mcr.get(), L.title_font, true);
    title_w = textWidth(mcr.get(), options.title);
  }

  // Legend entries: each series, then start and goal.
  const double legend_pad = 16.0 * L.s;
  const double legend_row = L.font * 1.55;
  const double sample_w = 60.0 * L.s;
  const double sample_gap = 14.0 * L.s;
  setFont(mcr.get(), L.font);
  double label_w = std::max(textWidth(mcr.get(), "start"), textWidth(mcr.get(), "goal"));
  for (const auto& s : series) label_w = std::max(label_w, textWidth(mcr.get(), s.label));
  const std::size_t legend_rows = series.size() + 2;
  const double legend_w = std::ceil(2 * legend_pad + sample_w + sample_gap + label_w);
  const double legend_h = std::ceil(2 * legend_pad + legend_rows * legend_row - 0.35 * L.font);
  const double legend_gap = std::round(28.0 * L.s);

  // Scale bar below the map.
  const double bar_len_m = niceLength(world_w / 5.0);
  const std::string bar_label = lengthLabel(bar_len_m);
  const double bar_top_gap = 22.0 * L.s;
  const double bar_block_h = 12.0 * L.s + L.font * 1.4;

  F.x0 = L.margin;
  F.y0 = L.margin + title_h;
  const double legend_x = F.x0 + map_w + legend_gap;
  const double legend_y = F.y0;
  const double img_w_d =
      std::ceil(std::max(legend_x + legend_w + L.margin, F.x0 + title_w + L.margin));
  const double img_h_d = std::ceil(std::max(F.y0 + map_h + bar_top_gap + bar_block_h + L.margin,
                                            legend_y + legend_h + L.margin));
  if (img_w_d > kMaxImageSidePx || img_h_d > kMaxImageSidePx) {
    fail(png_file, fmt::format("the figure would be {:.0f} x {:.0f} px (cairo's limit is {} px)",
                               img_w_d, img_h_d, kMaxImageSidePx));
  }
  const int img_w = static_cast<int>(img_w_d);
  const int img_h = static_cast<int>(img_h_d);

  // --- Draw --------------------------------------------------------------------------------------
  SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, img_w, img_h));
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS) {
    fail(png_file, fmt::format("cannot create a {} x {} image: {}", img_w, img_h,
                               cairo_status_to_string(cairo_surface_status(surface.get()))));
  }
  ContextPtr ctx(cairo_create(surface.get()));
  cairo_t* cr = ctx.get();
  if (cairo_status(cr) != CAIRO_STATUS_SUCCESS) fail(png_file, "cannot create a cairo context");

  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);

  SurfacePtr img = mapImage(grid, png_file);
  drawMap(cr, grid, img.get(), F);
  drawMapOutline(cr, grid, F, L);

  // Path lines, in series order, translucent so that overlaps stay visible.
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  for (std::size_t i = 0; i < series.size(); ++i) {
    const auto& pts = series[i].line.empty() ? series[i].waypoints : series[i].line;
    if (pts.size() < 2) continue;
    cairo_new_path(cr);
    for (std::size_t k = 0; k < pts.size(); ++k) {
      if (k == 0)
        cairo_move_to(cr, F.px(pts[k].x()), F.py(pts[k].y()));
      else
        cairo_line_to(cr, F.px(pts[k].x()), F.py(pts[k].y()));
    }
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
  drawStartMarker(cr, F.px(start.x()), F.py(start.y()), L);
  drawGoalMarker(cr, F.px(goal.x()), F.py(goal.y()), L);
  setFont(cr, L.font * 0.95, true);
  auto label = [&](const std::string& text, const Vec2& p, double marker_r) {
    const double w = textWidth(cr, text);
    const double off = marker_r + 7.0 * L.s;
    double x = F.px(p.x()) + off;
    if (x + w > F.x0 + map_w) x = F.px(p.x()) - off - w;
    drawText(cr, text, x, F.py(p.y()), true, L.s);
  };
  label("start", start, 11.0 * L.s);
  label("goal", goal, 17.0 * L.s);

  // Title.
  if (!options.title.empty()) {
    setFont(cr, L.title_font, true);
    const double x = std::max(L.margin, F.x0 + 0.5 * (map_w - title_w));
    drawText(cr, options.title, x, L.margin + 0.5 * L.title_font, false, L.s);
  }

  // Legend.
  {
    cairo_new_path(cr);
    cairo_rectangle(cr, std::round(legend_x) + 0.5, std::round(legend_y) + 0.5, legend_w, legend_h);
    cairo_set_source_rgba(cr, 1, 1, 1, 0.9);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
    setFont(cr, L.font);
    const double sx = legend_x + legend_pad;
    const double tx = sx + sample_w + sample_gap;
    auto row_y = [&](std::size_t r) {
      return legend_y + legend_pad + (r + 0.5) * legend_row - 0.2 * L.font;
    };
    for (std::size_t i = 0; i < series.size(); ++i) {
      const double y = row_y(i);
      const Rgb& c = kPalette[i % kPalette.size()];
      cairo_new_path(cr);
      cairo_move_to(cr, sx, y);
      cairo_line_to(cr, sx + sample_w, y);
      setColour(cr, c, kLineAlpha);
      cairo_set_line_width(cr, L.line_w);
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
      cairo_stroke(cr);
      if (options.show_waypoints) {
        drawWaypointMarker(cr, kMarkers[i % kMarkers.size()], c, sx + 0.5 * sample_w, y, L);
      }
      drawText(cr, series[i].label, tx, y, false, L.s);
    }
    const double cx = sx + 0.5 * sample_w;
    drawStartMarker(cr, cx, row_y(series.size()), L);
    setFont(cr, L.font);
    drawText(cr, "start", tx, row_y(series.size()), false, L.s);
    drawGoalMarker(cr, cx, row_y(series.size() + 1), L);
    drawText(cr, "goal", tx, row_y(series.size() + 1), false, L.s);
  }

  // Scale bar: a solid bar with end ticks, its label centred below.
  {
    const double len_px = bar_len_m * F.ppm;
    const double x = F.x0;
    const double y = std::round(F.y0 + map_h + bar_top_gap);
    const double tick = 10.0 * L.s;
    const double lw = 3.0 * L.s;
    cairo_new_path(cr);
    cairo_move_to(cr, x, y);
    cairo_line_to(cr, x, y + tick);
    cairo_line_to(cr, x + len_px, y + tick);
    cairo_line_to(cr, x + len_px, y);
    setColour(cr, kInk);
    cairo_set_line_width(cr, lw);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_SQUARE);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_MITER);
    cairo_stroke(cr);
    setFont(cr, L.font);
    const double w = textWidth(cr, bar_label);
    drawText(cr, bar_label, x + 0.5 * len_px - 0.5 * w, y + tick + 0.8 * L.font, false, L.s);
  }

  if (cairo_status(cr) != CAIRO_STATUS_SUCCESS) {
    fail(png_file, std::string("drawing failed: ") + cairo_status_to_string(cairo_status(cr)));
  }
  cairo_surface_flush(surface.get());

  // --- Write atomically ----------------------------------------------------------------------
  io::AtomicOutputGroup out;
  const std::filesystem::path tmp =
      out.add(png_file);  // throws naming the file if the folder is missing
  const cairo_status_t st = cairo_surface_write_to_png(surface.get(), tmp.c_str());
  if (st != CAIRO_STATUS_SUCCESS) {
    fail(png_file, std::string("cannot write the PNG: ") + cairo_status_to_string(st));
  }  // (the group's destructor removes the temporary)
  out.commit();
}

}  // namespace ofnav::plot
