// Helpers shared by the cairo figures; see figure_common.hpp.
#include "figure_common.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ofnav/io/atomic_file.hpp"

namespace ofnav::plot::detail {

void fail(const Target& target, const std::string& what) {
  throw std::runtime_error(target.file.string() + ": cannot render " + std::string(target.kind) +
                           ": " + what);
}

void invalid(const Target& target, const std::string& what) {
  throw std::invalid_argument(target.file.string() + ": cannot render " + std::string(target.kind) +
                              ": " + what);
}

void setColour(cairo_t* cr, const Rgb& c, double alpha) {
  cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha);
}

bool finite(const Vec2& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y());
}

// --- Geometry of the figure ---------------------------------------------------------------
MapFrame mapFrame(const OccupancyGrid& grid, double pixels_per_metre, const Target& target) {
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
  if (pixels_per_metre > 0.0) {
    F.ppm = pixels_per_metre;
  } else {
    F.ppm = std::max(kAutoLongSidePx / long_m, kMinPxPerCell / grid.resolution());
    F.ppm = std::min(F.ppm, kMaxMapSidePx / long_m);
  }
  const double map_w_d = std::max(1.0, std::ceil(world_w * F.ppm - 1e-6));
  const double map_h_d = std::max(1.0, std::ceil(world_h * F.ppm - 1e-6));
  if (map_w_d > kMaxImageSidePx || map_h_d > kMaxImageSidePx) {
    fail(target,
         fmt::format("the map would be {:.0f} x {:.0f} px at {:g} px/m (cairo's limit is {} px)",
                     map_w_d, map_h_d, F.ppm, kMaxImageSidePx));
  }
  return {F, static_cast<int>(map_w_d), static_cast<int>(map_h_d)};
}

Layout makeLayout(int map_w, int map_h) {
  Layout L;
  L.s = std::clamp(std::max(map_w, map_h) / kAutoLongSidePx, 0.75, 2.5);
  L.margin = std::round(32.0 * L.s);
  L.font = 26.0 * L.s;
  L.title_font = 32.0 * L.s;
  L.line_w = 3.5 * L.s;
  L.marker_r = 6.5 * L.s;
  return L;
}

ContextPtr measuringContext(const Target& target) {
  SurfacePtr scratch(cairo_image_surface_create(CAIRO_FORMAT_RGB24, 1, 1));
  ContextPtr mcr(cairo_create(scratch.get()));  // holds its own reference to the surface
  if (cairo_status(mcr.get()) != CAIRO_STATUS_SUCCESS)
    fail(target, "cannot create a cairo context");
  return mcr;
}

void checkImageSize(double width, double height, const Target& target) {
  if (width > kMaxImageSidePx || height > kMaxImageSidePx) {
    fail(target, fmt::format("the figure would be {:.0f} x {:.0f} px (cairo's limit is {} px)",
                             width, height, kMaxImageSidePx));
  }
}

ImageSize sideBoxFigureSize(const Frame& F, int map_h, const Layout& L, double box_right,
                            double box_bottom, double title_w, const Target& target) {
  const double w = std::ceil(std::max(box_right + L.margin, F.x0 + title_w + L.margin));
  const double h = std::ceil(std::max(
      F.y0 + map_h + scaleBarTopGap(L) + scaleBarBlockHeight(L) + L.margin, box_bottom + L.margin));
  checkImageSize(w, h, target);
  return {static_cast<int>(w), static_cast<int>(h)};
}

Canvas makeCanvas(int width, int height, const Target& target) {
  Canvas c;
  c.surface.reset(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height));
  if (cairo_surface_status(c.surface.get()) != CAIRO_STATUS_SUCCESS) {
    fail(target, fmt::format("cannot create a {} x {} image: {}", width, height,
                             cairo_status_to_string(cairo_surface_status(c.surface.get()))));
  }
  c.context.reset(cairo_create(c.surface.get()));
  cairo_t* cr = c.context.get();
  if (cairo_status(cr) != CAIRO_STATUS_SUCCESS) fail(target, "cannot create a cairo context");
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  return c;
}

// --- Markers -------------------------------------------------------------------------------
namespace {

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

}  // namespace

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

void drawStartMarker(cairo_t* cr, double x, double y, const Layout& L) {
  cairo_new_path(cr);
  cairo_arc(cr, x, y, kStartMarkerRadius * L.s, 0, 2 * kPi);
  setColour(cr, kStartColour);
  cairo_fill_preserve(cr);
  setColour(cr, kInk);
  cairo_set_line_width(cr, 2.0 * L.s);
  cairo_stroke(cr);
}

void drawGoalMarker(cairo_t* cr, double x, double y, const Layout& L) {
  cairo_new_path(cr);
  starPath(cr, x, y, kGoalMarkerRadius * L.s);
  setColour(cr, kGoalColour);
  cairo_fill_preserve(cr);
  setColour(cr, kInk);
  cairo_set_line_width(cr, 2.0 * L.s);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_stroke(cr);
}

void drawStartAndGoal(cairo_t* cr, const Vec2& start, const Vec2& goal, const Frame& F, int map_w,
                      const Layout& L) {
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
  label("start", start, kStartMarkerRadius * L.s);
  label("goal", goal, kGoalMarkerRadius * L.s);
}

// --- Episode pieces ------------------------------------------------------------------------
bool isCollision(EpisodeOutcome o) {
  return o == EpisodeOutcome::CollisionDynamic || o == EpisodeOutcome::CollisionStatic;
}

void polyline(cairo_t* cr, const std::vector<Vec2>& pts, const Frame& F) {
  cairo_new_path(cr);
  for (std::size_t k = 0; k < pts.size(); ++k) {
    if (k == 0)
      cairo_move_to(cr, F.px(pts[k].x()), F.py(pts[k].y()));
    else
      cairo_line_to(cr, F.px(pts[k].x()), F.py(pts[k].y()));
  }
}

void setReferenceStyle(cairo_t* cr, const Layout& L) {
  const std::array<double, 2> dash = {9.0 * L.s, 6.0 * L.s};
  cairo_set_dash(cr, dash.data(), 2, 0.0);
  setColour(cr, kReferenceColour, 0.9);
  cairo_set_line_width(cr, 2.2 * L.s);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
}

void setTrailStyle(cairo_t* cr, const Layout& L, double alpha) {
  cairo_set_dash(cr, nullptr, 0, 0.0);
  setColour(cr, kTrailColour, alpha);
  cairo_set_line_width(cr, 1.6 * L.s);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
}

void drawCollisionMarker(cairo_t* cr, double x, double y, double arm, const Layout& L,
                         const Rgb& colour) {
  cairo_set_dash(cr, nullptr, 0, 0.0);
  cairo_new_path(cr);
  cairo_move_to(cr, x - arm, y - arm);
  cairo_line_to(cr, x + arm, y + arm);
  cairo_move_to(cr, x - arm, y + arm);
  cairo_line_to(cr, x + arm, y - arm);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_set_source_rgba(cr, 1, 1, 1, 0.95);  // white halo: visible on dark cells and paths
  cairo_set_line_width(cr, 7.5 * L.s);
  cairo_stroke_preserve(cr);
  setColour(cr, colour);
  cairo_set_line_width(cr, 4.5 * L.s);
  cairo_stroke(cr);
}

std::vector<TimeMarker> timeMarkers(const std::vector<TimedPoint>& pts, double interval) {
  constexpr double kMaxMarkersPerTrail = 100000;
  std::vector<TimeMarker> out;
  if (interval <= 0.0 || pts.size() < 2) return out;
  const double n = std::min(std::floor(pts.back().t / interval + 1e-9), kMaxMarkersPerTrail);
  std::size_t i = 0;
  for (double k = 1; k <= n; ++k) {
    const double t = k * interval;
    while (i + 2 < pts.size() && pts[i + 1].t < t) ++i;
    const TimedPoint& a = pts[i];
    const TimedPoint& b = pts[i + 1];
    if (t < a.t - 1e-9 || t > b.t + 1e-9 || !a.present || !b.present) continue;
    const double span = b.t - a.t;
    const double f = span > 0.0 ? std::clamp((t - a.t) / span, 0.0, 1.0) : 1.0;
    out.push_back({t, a.p + f * (b.p - a.p)});
  }
  return out;
}

void trailPath(cairo_t* cr, const std::vector<TimedPoint>& trail, const Frame& F) {
  cairo_new_path(cr);
  bool pen_down = false;
  for (const auto& q : trail) {
    if (!q.present) {
      pen_down = false;
      continue;
    }
    if (pen_down)
      cairo_line_to(cr, F.px(q.p.x()), F.py(q.p.y()));
    else
      cairo_move_to(cr, F.px(q.p.x()), F.py(q.p.y()));
    pen_down = true;
  }
}

double trailDotRadius(const Layout& L) {
  return 3.5 * L.s;
}

void drawTrailDot(cairo_t* cr, double x, double y, const Layout& L, double alpha) {
  cairo_new_path(cr);
  cairo_arc(cr, x, y, trailDotRadius(L), 0, 2 * kPi);
  setColour(cr, kTrailColour, alpha);
  cairo_fill(cr);
}

// --- Legend --------------------------------------------------------------------------------
LegendMetrics legendMetrics(const Layout& L) {
  return {16.0 * L.s, L.font * 1.55, 60.0 * L.s, 14.0 * L.s};
}

double legendWidth(const LegendMetrics& M, double label_w) {
  return std::ceil(2 * M.pad + M.sample_w + M.sample_gap + label_w);
}

double legendHeight(const LegendMetrics& M, std::size_t rows, const Layout& L) {
  return std::ceil(2 * M.pad + rows * M.row - 0.35 * L.font);
}

double legendRowY(const LegendMetrics& M, double y, std::size_t r, const Layout& L) {
  return y + M.pad + (r + 0.5) * M.row - 0.2 * L.font;
}

void drawLegendBox(cairo_t* cr, double x, double y, double w, double h) {
  cairo_new_path(cr);
  cairo_rectangle(cr, std::round(x) + 0.5, std::round(y) + 0.5, w, h);
  cairo_set_source_rgba(cr, 1, 1, 1, 0.9);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
}

// --- Text ----------------------------------------------------------------------------------
void setFont(cairo_t* cr, double size, bool bold) {
  cairo_select_font_face(cr, kFont, CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

double textWidth(cairo_t* cr, const std::string& text) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, text.c_str(), &e);
  return e.x_advance;
}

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

double titleHeight(const std::string& title, const Layout& L) {
  return title.empty() ? 0.0 : std::round(L.title_font * 1.8);
}

double titleWidth(cairo_t* measure, const std::string& title, const Layout& L) {
  if (title.empty()) return 0.0;
  setFont(measure, L.title_font, true);
  return textWidth(measure, title);
}

MapFigureSetup mapFigureSetup(const OccupancyGrid& grid, double pixels_per_metre,
                              const std::string& title, const Target& target) {
  const MapFrame mf = mapFrame(grid, pixels_per_metre, target);
  MapFigureSetup g;
  g.frame = mf.frame;
  g.map_w = mf.map_w;
  g.map_h = mf.map_h;
  g.layout = makeLayout(mf.map_w, mf.map_h);
  g.measure = measuringContext(target);
  g.title_h = titleHeight(title, g.layout);
  g.title_w = titleWidth(g.measure.get(), title, g.layout);
  g.frame.x0 = g.layout.margin;
  g.frame.y0 = g.layout.margin + g.title_h;
  return g;
}

void drawTitle(cairo_t* cr, const std::string& title, double title_w, const Frame& F, int map_w,
               const Layout& L) {
  if (title.empty()) return;
  setFont(cr, L.title_font, true);
  const double x = std::max(L.margin, F.x0 + 0.5 * (map_w - title_w));
  drawText(cr, title, x, L.margin + 0.5 * L.title_font, false, L.s);
}

// --- Scale bar -----------------------------------------------------------------------------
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

double scaleBarTopGap(const Layout& L) {
  return 22.0 * L.s;
}
double scaleBarBlockHeight(const Layout& L) {
  return 12.0 * L.s + L.font * 1.4;
}

void drawScaleBar(cairo_t* cr, double len_m, const Frame& F, int map_h, const Layout& L) {
  const std::string label = lengthLabel(len_m);
  const double len_px = len_m * F.ppm;
  const double x = F.x0;
  const double y = std::round(F.y0 + map_h + scaleBarTopGap(L));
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
  const double w = textWidth(cr, label);
  drawText(cr, label, x + 0.5 * len_px - 0.5 * w, y + tick + 0.8 * L.font, false, L.s);
}

// --- The map ------------------------------------------------------------------------------
SurfacePtr mapImage(const OccupancyGrid& grid, const Target& target) {
  const int w = grid.width();
  const int h = grid.height();
  SurfacePtr img(cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h));
  if (cairo_surface_status(img.get()) != CAIRO_STATUS_SUCCESS) {
    fail(target, fmt::format("cannot create a {} x {} map image: {}", w, h,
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

// --- Output --------------------------------------------------------------------------------
void writePng(cairo_t* cr, cairo_surface_t* surface, const Target& target) {
  if (cairo_status(cr) != CAIRO_STATUS_SUCCESS) {
    fail(target, std::string("drawing failed: ") + cairo_status_to_string(cairo_status(cr)));
  }
  cairo_surface_flush(surface);
  io::AtomicOutputGroup out;
  const std::filesystem::path tmp =
      out.add(target.file);  // throws naming the file if the folder is missing
  const cairo_status_t st = cairo_surface_write_to_png(surface, tmp.c_str());
  if (st != CAIRO_STATUS_SUCCESS) {
    fail(target, std::string("cannot write the PNG: ") + cairo_status_to_string(st));
  }  // (the group's destructor removes the temporary)
  out.commit();
}

}  // namespace ofnav::plot::detail
