// Internal helpers shared by the cairo figures (path_figure.cpp, episode_figure.cpp,
// comparison_figure.cpp, line_chart.cpp): colours, the series palette and marker shapes, cairo
// RAII, the world->pixel frame and size factor, the map raster, start/goal markers, episode
// pieces (reference, obstacle trails, collision marker), the legend box, text, the scale bar
// and the atomic PNG write. Not installed; not part of the API.
#pragma once

#include <cairo.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "ofnav/geometry/types.hpp"
#include "ofnav/map/occupancy_grid.hpp"
#include "ofnav/sim/episode.hpp"

namespace ofnav::plot::detail {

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

constexpr Rgb kFreeColour = hex(0xFFFFFF);
constexpr Rgb kOccupiedColour = hex(0x222222);
constexpr Rgb kUnknownColour = hex(0xBBBBBB);
constexpr Rgb kStartColour = hex(0x009E73);
constexpr Rgb kGoalColour = hex(0xD62728);
constexpr Rgb kInk = hex(0x1A1A1A);

// Series colours: Okabe–Ito (colour-blind safe). Bluish green comes last because the start
// marker is green; yellow is left out (invisible on white).
constexpr std::array<Rgb, 6> kPalette = {hex(0x0072B2), hex(0xD55E00), hex(0xCC79A7),
                                         hex(0x56B4E9), hex(0xE69F00), hex(0x009E73)};

// Episode pieces (episode and comparison figures).
constexpr Rgb kReferenceColour = hex(0x6E6E6E);  // neutral grey, dashed
constexpr Rgb kTrailColour = hex(0x9C755F);      // muted brown: no viridis hue is near it
constexpr Rgb kCollisionColour = hex(0xE31A1C);
constexpr double kTrailAlpha = 0.8;

// --- RAII for cairo ------------------------------------------------------------------------
struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};
using SurfacePtr = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using ContextPtr = std::unique_ptr<cairo_t, ContextDeleter>;

/// The file being rendered and the kind of figure, for error messages
/// ("<file>: cannot render <kind>: <what>").
struct Target {
  std::filesystem::path file;
  std::string_view kind;  ///< e.g. "path figure"
};

/// Throws std::runtime_error "<file>: cannot render <kind>: <what>".
[[noreturn]] void fail(const Target& target, const std::string& what);
/// The same as std::invalid_argument: bad input rather than a failed write.
[[noreturn]] void invalid(const Target& target, const std::string& what);

void setColour(cairo_t* cr, const Rgb& c, double alpha = 1.0);

bool finite(const Vec2& p);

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

/// The map's world bounding box (of its 4 rotated corners), the scale and the map's size.
struct MapFrame {
  Frame frame;  ///< x0, y0 are left at 0 for the caller to place
  int map_w = 0, map_h = 0;
};

/// Bounding box and scale: `pixels_per_metre`, or 0 for about 1600 px on the long side (at
/// least 2 px per cell, at most 16384 px). Throws (fail) when the map would exceed cairo's
/// limit. The grid must not be empty.
MapFrame mapFrame(const OccupancyGrid& grid, double pixels_per_metre, const Target& target);

/// s = clamp(max(map_w, map_h) / 1600, 0.75, 2.5), margin = round(32 s), fonts 26 s and 32 s,
/// line width 3.5 s, marker radius 6.5 s.
Layout makeLayout(int map_w, int map_h);

/// A 1 x 1 surface's context to measure text with before the figure's size is known.
ContextPtr measuringContext(const Target& target);
/// An RGB24 image surface and its context, painted white. Throws (fail) when cairo cannot.
struct Canvas {
  SurfacePtr surface;
  ContextPtr context;
};
Canvas makeCanvas(int width, int height, const Target& target);
/// Throws (fail) when the figure's size exceeds cairo's limit.
void checkImageSize(double width, double height, const Target& target);
/// The size of a figure with the map (placed by F, map_h px tall) and its scale bar on the left
/// and a box (the legend) right of it: as wide as the box's right edge or the title, as tall as
/// the scale bar or the box's bottom, plus a margin; checked against cairo's limit.
struct ImageSize {
  int width = 0, height = 0;
};
ImageSize sideBoxFigureSize(const Frame& F, int map_h, const Layout& L, double box_right,
                            double box_bottom, double title_w, const Target& target);

// --- Markers -------------------------------------------------------------------------------
/// Series marker shapes, so that series stay apart without colour too.
enum class Marker { Circle, Square, TriangleUp, Diamond, TriangleDown, Pentagon, Hexagon };
constexpr std::array<Marker, 7> kMarkers = {
    Marker::Circle,       Marker::Square,   Marker::TriangleUp, Marker::Diamond,
    Marker::TriangleDown, Marker::Pentagon, Marker::Hexagon};
/// Adds the shape (radius about r, centred on (cx, cy)) to the path as a new sub-path.
void markerPath(cairo_t* cr, Marker m, double cx, double cy, double r);

void starPath(cairo_t* cr, double cx, double cy, double r);
constexpr double kStartMarkerRadius = 11.0;  // times s
constexpr double kGoalMarkerRadius = 17.0;   // times s
void drawStartMarker(cairo_t* cr, double x, double y, const Layout& L);
void drawGoalMarker(cairo_t* cr, double x, double y, const Layout& L);
/// Both markers, then their bold "start" / "goal" labels right of the marker (left when that
/// would leave the map's `map_w` px).
void drawStartAndGoal(cairo_t* cr, const Vec2& start, const Vec2& goal, const Frame& F, int map_w,
                      const Layout& L);

// --- Episode pieces ------------------------------------------------------------------------
bool isCollision(EpisodeOutcome o);
/// The polyline through `pts` as the current path (not stroked).
void polyline(cairo_t* cr, const std::vector<Vec2>& pts, const Frame& F);
/// Dashed grey, 2.2 s px: the planned (reference) path.
void setReferenceStyle(cairo_t* cr, const Layout& L);
/// Thin brown, round: an obstacle's trail, at `alpha`.
void setTrailStyle(cairo_t* cr, const Layout& L, double alpha = kTrailAlpha);
/// An X of half-width `arm` in `colour`, 4.5 s px wide over a white halo (visible on dark cells
/// and paths).
void drawCollisionMarker(cairo_t* cr, double x, double y, double arm, const Layout& L,
                         const Rgb& colour = kCollisionColour);

/// A point of a trail at a time; `present` is false while an obstacle is absent.
struct TimedPoint {
  double t = 0.0;
  Vec2 p{0.0, 0.0};
  bool present = true;
};
/// A time marker: where the trail is at t = k * interval (only where it is present).
struct TimeMarker {
  double t = 0.0;
  Vec2 p{0.0, 0.0};
};
/// The markers at t = interval, 2 interval, ... up to the trail's last time (at most 100000;
/// none when interval <= 0), linearly interpolated between the trail's points.
std::vector<TimeMarker> timeMarkers(const std::vector<TimedPoint>& pts, double interval);
/// The trail as the current path (not stroked), broken where the obstacle is absent.
void trailPath(cairo_t* cr, const std::vector<TimedPoint>& trail, const Frame& F);
double trailDotRadius(const Layout& L);
/// A filled dot (radius trailDotRadius) in the trail colour at `alpha`.
void drawTrailDot(cairo_t* cr, double x, double y, const Layout& L, double alpha = 1.0);

// --- Legend --------------------------------------------------------------------------------
/// The legend box of the map figures: inner padding, row pitch, the line sample's width and the
/// gap to the text.
struct LegendMetrics {
  double pad = 0, row = 0, sample_w = 0, sample_gap = 0;
};
LegendMetrics legendMetrics(const Layout& L);
/// The box's width for text `label_w` wide and its height for `rows` rows.
double legendWidth(const LegendMetrics& M, double label_w);
double legendHeight(const LegendMetrics& M, std::size_t rows, const Layout& L);
/// The vertical centre of row r of a box whose top is at y.
double legendRowY(const LegendMetrics& M, double y, std::size_t r, const Layout& L);
/// The white, translucent, thinly framed box.
void drawLegendBox(cairo_t* cr, double x, double y, double w, double h);

// --- Text ----------------------------------------------------------------------------------
void setFont(cairo_t* cr, double size, bool bold = false);
double textWidth(cairo_t* cr, const std::string& text);
/// Draws `text` with its left end at x and its vertical centre (of the font's ascent) at cy.
/// With `halo`, a white outline keeps it legible over obstacles and paths.
void drawText(cairo_t* cr, const std::string& text, double x, double cy, bool halo, double s);
/// title_h = round(1.8 * title_font), or 0 without a title.
double titleHeight(const std::string& title, const Layout& L);
/// The title's width in its bold font (0 without a title).
double titleWidth(cairo_t* measure, const std::string& title, const Layout& L);

/// What every map figure starts from: the map's frame placed at the margin under the title,
/// its size in pixels, the layout, a context to measure text with, and the title's size.
/// Callers unpack it with a structured binding, so the member order is part of the interface.
struct MapFigureSetup {
  Frame frame;  ///< x0 = margin, y0 = margin + title_h
  int map_w = 0, map_h = 0;
  Layout layout;
  ContextPtr measure;
  double title_h = 0, title_w = 0;  ///< the title's height and width (0 without one)
};
MapFigureSetup mapFigureSetup(const OccupancyGrid& grid, double pixels_per_metre,
                              const std::string& title, const Target& target);

/// Draws the title centred over the map (not left of the margin).
void drawTitle(cairo_t* cr, const std::string& title, double title_w, const Frame& F, int map_w,
               const Layout& L);

// --- Scale bar -----------------------------------------------------------------------------
/// The "nice" length (1, 2 or 5 x 10^k m) closest (in log scale) to `target` metres.
double niceLength(double target);
std::string lengthLabel(double metres);
/// Gap between the map's bottom and the bar's top, and the bar block's height [px].
double scaleBarTopGap(const Layout& L);
double scaleBarBlockHeight(const Layout& L);
/// A solid bar of `len_m` (with end ticks) from the map's left edge, its top at
/// round(map bottom + scaleBarTopGap), and its label centred below.
void drawScaleBar(cairo_t* cr, double len_m, const Frame& F, int map_h, const Layout& L);

// --- The map ------------------------------------------------------------------------------
SurfacePtr mapImage(const OccupancyGrid& grid, const Target& target);
void drawMap(cairo_t* cr, const OccupancyGrid& grid, cairo_surface_t* img, const Frame& F);
void drawMapOutline(cairo_t* cr, const OccupancyGrid& grid, const Frame& F, const Layout& L);

// --- Output --------------------------------------------------------------------------------
/// Checks the context's status, then writes the surface as a PNG atomically (a temporary next
/// to the file renamed into place; removed on failure). Throws (fail) on failure.
void writePng(cairo_t* cr, cairo_surface_t* surface, const Target& target);

}  // namespace ofnav::plot::detail
