// The comparison figure of `ofnav compare`: one episode, every configuration's executed path
// overlaid on the map, rendered with cairo and written atomically as a PNG.
//
// Layout (device pixels; s, margin and title_h as in path_figure.cpp): the map's world bounding
// box has its top-left corner (xmin, ymax) at pixel (margin, margin + title_h) and a world point
// p is at (margin + (p.x - xmin) * ppm, margin + title_h + (ymax - p.y) * ppm); the legend is
// right of the map, round(28 s) px from it, its top level with the map's; the scale bar is
// below the map. The image is as wide as the legend's right edge (or the title) plus a margin
// and as tall as the lower of the scale bar and the legend plus a margin. Paths are 3.5 s px
// wide over a white casing 3 s px wider, so crossings stay readable; colours and shapes are in
// comparison_figure.hpp.
#include "ofnav/plot/comparison_figure.hpp"

#include <cairo.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "figure_common.hpp"

namespace ofnav::plot {

namespace {

using namespace detail;

constexpr std::string_view kKind = "comparison figure";
constexpr Rgb kBlack = hex(0x000000);  // Okabe–Ito's eighth: the 7th run gets a colour of its own
constexpr double kPathAlpha = 0.92;
constexpr double kTrackAlpha = 0.5;          // an obstacle that came near a robot
constexpr double kQuietTrackAlpha = 0.13;    // one that never did: context only
constexpr double kInteractionRadiusM = 1.0;  // "near": its disc within this of the robot's centre
constexpr double kAutoMarks = 8.0;  // time marks over the longest run that did not time out

Rgb runColour(std::size_t i) {
  return i < kPalette.size()    ? kPalette[i]
         : i == kPalette.size() ? kBlack
                                : kPalette[i % kPalette.size()];
}

/// From the 8th run on, colours repeat: a dash keeps the lines apart.
void setRunDash(cairo_t* cr, std::size_t i, const Layout& L) {
  if (i <= kPalette.size()) {
    cairo_set_dash(cr, nullptr, 0, 0.0);
    return;
  }
  const std::array<double, 2> dash = {14.0 * L.s, 7.0 * L.s};
  cairo_set_dash(cr, dash.data(), 2, 0.0);
}

/// Dash pattern of the k-th distinct global path: dashed, dotted, dash-dot, ...
void setGlobalPathStyle(cairo_t* cr, std::size_t k, const Layout& L) {
  setReferenceStyle(cr, L);
  const double s = L.s;
  switch (k % 3) {
    case 0:
      break;  // the reference style's own dash
    case 1: {
      const std::array<double, 2> dot = {2.5 * s, 5.0 * s};
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
      cairo_set_dash(cr, dot.data(), 2, 0.0);
      break;
    }
    default: {
      const std::array<double, 4> dash_dot = {12.0 * s, 5.0 * s, 2.5 * s, 5.0 * s};
      cairo_set_dash(cr, dash_dot.data(), 4, 0.0);
      break;
    }
  }
}

bool finitePose(const Pose2& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.yaw);
}

double endTime(const EpisodeResult& r) {
  const double t = std::isfinite(r.final_time_s) ? r.final_time_s : 0.0;
  return r.trace.empty() ? t : std::max(t, r.trace.back().t);
}

std::string outcomeText(const EpisodeResult& r) {
  const double t = endTime(r);
  switch (r.metrics.outcome) {
    case EpisodeOutcome::Success:
      return fmt::format("goal in {:.1f} s", t);
    case EpisodeOutcome::CollisionDynamic:
      return fmt::format("collision with an obstacle at {:.1f} s", t);
    case EpisodeOutcome::CollisionStatic:
      return fmt::format("collision with a wall at {:.1f} s", t);
    case EpisodeOutcome::Timeout:
      return fmt::format("timeout after {:.0f} s", t);
    case EpisodeOutcome::PlanningFailed:
      return "no path";
  }
  return "?";
}

std::vector<TimedPoint> robotTrail(const EpisodeResult& r) {
  std::vector<TimedPoint> pts;
  pts.reserve(r.trace.size() + 1);
  for (const auto& st : r.trace) pts.push_back({st.t, {st.pose.x, st.pose.y}, true});
  pts.push_back({endTime(r), {r.final_pose.x, r.final_pose.y}, true});
  return pts;
}

/// The obstacles' trails over run `r` (its trace, then its final obstacle states).
std::vector<std::vector<TimedPoint>> obstacleTrails(const EpisodeResult& r) {
  std::size_t n = r.final_obstacles.size();
  for (const auto& st : r.trace) n = std::max(n, st.obstacles.size());
  std::vector<std::vector<TimedPoint>> trails(n);
  for (std::size_t j = 0; j < n; ++j) {
    for (const auto& st : r.trace) {
      if (j < st.obstacles.size())
        trails[j].push_back({st.t, st.obstacles[j].position, st.obstacles[j].present});
    }
    if (j < r.final_obstacles.size()) {
      const auto& o = r.final_obstacles[j];
      trails[j].push_back({endTime(r), o.position, o.present});
    }
  }
  return trails;
}

/// Whether every run's obstacles were where the source run's were at each step both ran: false
/// when the obstacles react to the robot (ObstacleReaction) and the runs drove differently.
bool sameObstaclesInEveryRun(const std::vector<ComparisonRun>& runs, const EpisodeResult& source) {
  for (const auto& run : runs) {
    const auto& trace = run.result.trace;
    const std::size_t n = std::min(trace.size(), source.trace.size());
    for (std::size_t k = 0; k < n; ++k) {
      const auto& a = trace[k].obstacles;
      const auto& b = source.trace[k].obstacles;
      if (a.size() != b.size()) return false;
      for (std::size_t j = 0; j < a.size(); ++j) {
        if (a[j].present != b[j].present || (a[j].present && a[j].position != b[j].position))
          return false;
      }
    }
  }
  return true;
}

/// Whether obstacle j came within kInteractionRadiusM of any run's robot at the same time.
bool interacts(std::size_t j, const std::vector<ComparisonRun>& runs) {
  for (const auto& run : runs) {
    for (const auto& st : run.result.trace) {
      if (j >= st.obstacles.size() || !st.obstacles[j].present) continue;
      const ObstacleState& o = st.obstacles[j];
      if ((o.position - Vec2(st.pose.x, st.pose.y)).norm() < o.radius + kInteractionRadiusM)
        return true;
    }
  }
  return false;
}

/// A marker of shape `m` in colour `c` with a white rim (legible over other paths).
void drawRunMarker(cairo_t* cr, Marker m, const Rgb& c, double x, double y, double r,
                   const Layout& L) {
  cairo_set_dash(cr, nullptr, 0, 0.0);
  cairo_new_path(cr);
  markerPath(cr, m, x, y, r);
  setColour(cr, c);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_set_line_width(cr, 1.5 * L.s);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_MITER);
  cairo_stroke(cr);
}

/// The timeout mark: a thick ring in colour `c` over a white halo.
void drawTimeoutRing(cairo_t* cr, const Rgb& c, double x, double y, double r, const Layout& L) {
  cairo_set_dash(cr, nullptr, 0, 0.0);
  cairo_new_path(cr);
  cairo_arc(cr, x, y, r, 0, 2 * kPi);
  cairo_set_source_rgba(cr, 1, 1, 1, 0.95);
  cairo_set_line_width(cr, 7.0 * L.s);
  cairo_stroke_preserve(cr);
  setColour(cr, c);
  cairo_set_line_width(cr, 4.0 * L.s);
  cairo_stroke(cr);
}

/// A legend row's line sample for run i.
void drawRunSample(cairo_t* cr, std::size_t i, double x0, double x1, double y, const Layout& L) {
  cairo_new_path(cr);
  cairo_move_to(cr, x0, y);
  cairo_line_to(cr, x1, y);
  setColour(cr, runColour(i), kPathAlpha);
  cairo_set_line_width(cr, L.line_w);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  setRunDash(cr, i, L);
  cairo_stroke(cr);
  drawRunMarker(cr, kMarkers[i % kMarkers.size()], runColour(i), 0.5 * (x0 + x1), y, L.marker_r, L);
}

void validate(const std::vector<ComparisonRun>& runs, const OccupancyGrid& grid, const Vec2& start,
              const Vec2& goal, const ComparisonFigureOptions& options, const Target& target) {
  if (runs.empty()) invalid(target, "there are no runs to draw");
  if (std::none_of(runs.begin(), runs.end(), [](const auto& r) { return !r.result.trace.empty(); }))
    invalid(target, "no run has a trace (run them with keep_trace = true)");
  if (grid.width() <= 0 || grid.height() <= 0 || grid.cellCount() == 0)
    invalid(target, "the map is empty");
  if (!finite(start) || !finite(goal)) invalid(target, "start or goal is not finite");
  if (!(std::isfinite(options.pixels_per_metre) && options.pixels_per_metre >= 0.0))
    invalid(target, "pixels_per_metre must be 0 (auto) or a positive finite number");
  if (!(std::isfinite(options.time_marker_interval_s) && options.time_marker_interval_s >= 0.0))
    invalid(target, "time_marker_interval_s must be 0 (auto) or a positive finite number");
  for (const auto& run : runs) {
    const EpisodeResult& r = run.result;
    const std::string who = "run '" + run.label + "'";
    for (std::size_t i = 0; i < r.trace.size(); ++i) {
      const auto& st = r.trace[i];
      if (!std::isfinite(st.t) || !finitePose(st.pose))
        invalid(target, fmt::format("{}: trace step {} has a non-finite time or pose", who, i));
      for (const auto& o : st.obstacles) {
        if (o.present && !(finite(o.position) && std::isfinite(o.radius) && o.radius >= 0.0))
          invalid(target, fmt::format("{}: an obstacle at trace step {} is not finite", who, i));
      }
    }
    if (!r.trace.empty() && !finitePose(r.final_pose))
      invalid(target, who + ": the final pose is not finite");
    for (const auto& o : r.final_obstacles) {
      if (o.present && !(finite(o.position) && std::isfinite(o.radius) && o.radius >= 0.0))
        invalid(target, who + ": an obstacle at the end is not finite");
    }
    for (const auto* pts : {&r.reference.dense, &r.reference.waypoints}) {
      for (const auto& p : *pts) {
        if (!finite(p)) invalid(target, who + ": the global path has a non-finite point");
      }
    }
  }
}

// --- The figure's steps: collect, lay out, draw -------------------------------------------------

/// The run whose obstacles are drawn: the longest run that did not time out (a timeout's
/// wandering would bury the map under tracks), else the longest. Reacting obstacles go elsewhere
/// in each run, and the longest run's tracks would then be one run's among many: the first run
/// that did not time out (the first listed, by convention the method under study) gives them
/// instead, and the legend names it.
struct ObstacleSource {
  std::size_t run = 0;
  bool same_in_every_run = true;
};

ObstacleSource obstacleSource(const std::vector<ComparisonRun>& runs) {
  std::size_t source = runs.size();
  for (int pass = 0; pass < 2 && source == runs.size(); ++pass) {
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const EpisodeResult& r = runs[i].result;
      if (r.trace.empty() || (pass == 0 && r.metrics.outcome == EpisodeOutcome::Timeout)) continue;
      if (source == runs.size() || endTime(r) > endTime(runs[source].result)) source = i;
    }
  }
  const bool same_obstacles = sameObstaclesInEveryRun(runs, runs[source].result);
  if (!same_obstacles) {
    for (int pass = 0, found = 0; pass < 2 && !found; ++pass) {
      for (std::size_t i = 0; i < runs.size() && !found; ++i) {
        const EpisodeResult& r = runs[i].result;
        if (r.trace.empty() || (pass == 0 && r.metrics.outcome == EpisodeOutcome::Timeout))
          continue;
        source = i;
        found = 1;
      }
    }
  }
  return {source, same_obstacles};
}

/// A distinct global path, with the planner that produced it.
struct GlobalPath {
  std::string label;
  const std::vector<Vec2>* points;
};

/// What the figure draws besides the runs themselves.
struct ComparisonData {
  ObstacleSource source;
  double interval = 0;  // time marks' spacing [s]
  std::vector<std::vector<TimedPoint>> tracks;
  std::vector<GlobalPath> global_paths;  // in order of first appearance
  bool any_collision = false, any_timeout = false;
};

ComparisonData collectComparison(const std::vector<ComparisonRun>& runs,
                                 const ComparisonFigureOptions& options) {
  ComparisonData d;
  d.source = obstacleSource(runs);
  const EpisodeResult& source_run = runs[d.source.run].result;
  d.interval = options.time_marker_interval_s > 0.0
                   ? options.time_marker_interval_s
                   : niceLength(std::max(endTime(source_run), 1e-3) / kAutoMarks);
  d.tracks = obstacleTrails(source_run);
  for (const auto& run : runs) {
    const auto& pts = run.result.reference.dense.empty() ? run.result.reference.waypoints
                                                         : run.result.reference.dense;
    if (pts.size() < 2) continue;
    const bool known = std::any_of(
        d.global_paths.begin(), d.global_paths.end(),
        [&](const auto& g) { return g.label == run.planner_label || *g.points == pts; });
    if (!known) d.global_paths.push_back({run.planner_label, &pts});
  }
  d.any_collision = std::any_of(runs.begin(), runs.end(), [](const auto& r) {
    return isCollision(r.result.metrics.outcome);
  });
  d.any_timeout = std::any_of(runs.begin(), runs.end(), [](const auto& r) {
    return r.result.metrics.outcome == EpisodeOutcome::Timeout;
  });
  return d;
}

/// A legend row below the runs.
struct KeyRow {
  enum Kind { GlobalPathRow, Track, TimeMark, Collision, Timeout, Start, Goal } kind;
  std::string text;
  std::size_t index = 0;
};

/// Where everything goes: the map as in every map figure, the legend right of it.
struct ComparisonLayout {
  MapFigureSetup map;  // the map's frame, size and layout, and the measuring context
  std::vector<KeyRow> key;
  LegendMetrics M;
  double sub_font = 0, run_row = 0, section_gap = 0;
  double legend_x = 0, legend_y = 0, legend_w = 0, legend_h = 0;
  double bar_len_m = 0;
  ImageSize size;
};

ComparisonLayout layoutComparison(const OccupancyGrid& grid, const std::vector<ComparisonRun>& runs,
                                  const ComparisonData& d, const ComparisonFigureOptions& options,
                                  const Target& target) {
  ComparisonLayout y;
  y.map = mapFigureSetup(grid, options.pixels_per_metre, options.title, target);
  const Frame& F = y.map.frame;
  const Layout& L = y.map.layout;
  const int map_w = y.map.map_w, map_h = y.map.map_h;
  cairo_t* mcr = y.map.measure.get();

  // Legend rows: the runs (label in bold, outcome below it in the regular face), then the key.
  for (std::size_t k = 0; k < d.global_paths.size(); ++k)
    y.key.push_back({KeyRow::GlobalPathRow, "global path: " + d.global_paths[k].label, k});
  if (!d.tracks.empty()) {
    // Reacting obstacles went elsewhere in the other runs: say whose run the tracks are from.
    const std::string whose =
        d.source.same_in_every_run ? std::string() : " in " + runs[d.source.run].label + "'s run";
    y.key.push_back(
        {KeyRow::Track, fmt::format("obstacle track{} (dot every {:g} s)", whose, d.interval)});
  }
  // (tracks of obstacles that never came near a robot are fainter and undotted)
  y.key.push_back({KeyRow::TimeMark, fmt::format("robot every {:g} s", d.interval)});
  if (d.any_collision) y.key.push_back({KeyRow::Collision, "collision"});
  if (d.any_timeout) y.key.push_back({KeyRow::Timeout, "timeout"});
  y.key.push_back({KeyRow::Start, "start"});
  y.key.push_back({KeyRow::Goal, "goal"});

  y.M = legendMetrics(L);
  y.sub_font = 0.8 * L.font;
  y.run_row = y.M.row + 1.15 * y.sub_font;  // two lines: label, outcome
  y.section_gap = 0.6 * y.M.row;
  double label_w = 0.0;
  for (const auto& run : runs) {
    setFont(mcr, L.font, true);
    label_w = std::max(label_w, textWidth(mcr, run.label));
    setFont(mcr, y.sub_font);
    label_w = std::max(label_w, textWidth(mcr, outcomeText(run.result)));
  }
  setFont(mcr, L.font);
  for (const auto& k : y.key) label_w = std::max(label_w, textWidth(mcr, k.text));
  y.legend_w = legendWidth(y.M, label_w);
  y.legend_h = legendHeight(y.M, y.key.size(), L) + runs.size() * y.run_row + y.section_gap;
  y.legend_x = F.x0 + map_w + std::round(28.0 * L.s);
  y.legend_y = F.y0;

  y.bar_len_m = niceLength((F.xmax - F.xmin) / 5.0);
  y.size = sideBoxFigureSize(F, map_h, L, y.legend_x + y.legend_w, y.legend_y + y.legend_h,
                             y.map.title_w, target);
  return y;
}

/// Obstacle tracks: faint, fainter still (and without time dots) for the obstacles that never
/// came near a robot, so that the encounters stand out.
void drawTracks(cairo_t* cr, const std::vector<ComparisonRun>& runs, const ComparisonData& d,
                const Frame& F, const Layout& L) {
  for (std::size_t j = 0; j < d.tracks.size(); ++j) {
    const bool near = interacts(j, runs);
    setTrailStyle(cr, L, near ? kTrackAlpha : kQuietTrackAlpha);
    trailPath(cr, d.tracks[j], F);
    cairo_stroke(cr);
    if (!near) continue;
    for (const auto& m : timeMarkers(d.tracks[j], d.interval))
      drawTrailDot(cr, F.px(m.p.x()), F.py(m.p.y()), L, 0.7);
  }
}

/// The obstacle each collided run hit, where it was then, in the run's colour.
void drawHitObstacles(cairo_t* cr, const std::vector<ComparisonRun>& runs, const Frame& F,
                      const Layout& L) {
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const EpisodeResult& r = runs[i].result;
    if (r.metrics.outcome != EpisodeOutcome::CollisionDynamic || r.collided_obstacle < 0 ||
        static_cast<std::size_t>(r.collided_obstacle) >= r.final_obstacles.size())
      continue;
    const ObstacleState& o = r.final_obstacles[static_cast<std::size_t>(r.collided_obstacle)];
    cairo_set_dash(cr, nullptr, 0, 0.0);
    cairo_new_path(cr);
    cairo_arc(cr, F.px(o.position.x()), F.py(o.position.y()), std::max(o.radius * F.ppm, 1.0), 0,
              2 * kPi);
    setColour(cr, runColour(i), 0.18);
    cairo_fill_preserve(cr);
    setColour(cr, runColour(i), 0.95);
    cairo_set_line_width(cr, 2.5 * L.s);
    cairo_stroke(cr);
  }
}

/// Executed paths, each over a white casing; the first run (by convention the method under
/// study) last, so that it is on top. Returns each run's timed points.
std::vector<std::vector<TimedPoint>> drawExecutedPaths(cairo_t* cr,
                                                       const std::vector<ComparisonRun>& runs,
                                                       const Frame& F, const Layout& L) {
  std::vector<std::vector<TimedPoint>> trails(runs.size());
  for (std::size_t i = runs.size(); i-- > 0;) {
    if (runs[i].result.trace.empty()) continue;
    trails[i] = robotTrail(runs[i].result);
    std::vector<Vec2> pts;
    pts.reserve(trails[i].size());
    for (const auto& q : trails[i]) pts.push_back(q.p);
    polyline(cr, pts, F);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_set_dash(cr, nullptr, 0, 0.0);
    cairo_set_source_rgba(cr, 1, 1, 1, 0.75);
    cairo_set_line_width(cr, L.line_w + 3.0 * L.s);
    cairo_stroke_preserve(cr);
    setRunDash(cr, i, L);
    setColour(cr, runColour(i), kPathAlpha);
    cairo_set_line_width(cr, L.line_w);
    cairo_stroke(cr);
  }
  return trails;
}

/// Where the runs that did not reach the goal ended: a cross for a collision, a ring for a
/// timeout.
void drawRunEnds(cairo_t* cr, const std::vector<ComparisonRun>& runs, const Frame& F,
                 const Layout& L) {
  const double end_mark = 13.0 * L.s;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const EpisodeResult& r = runs[i].result;
    if (r.trace.empty()) continue;
    const double x = F.px(r.final_pose.x), y = F.py(r.final_pose.y);
    if (isCollision(r.metrics.outcome)) drawCollisionMarker(cr, x, y, end_mark, L, runColour(i));
    if (r.metrics.outcome == EpisodeOutcome::Timeout)
      drawTimeoutRing(cr, runColour(i), x, y, end_mark, L);
  }
}

void drawComparisonLegend(cairo_t* cr, const std::vector<ComparisonRun>& runs,
                          const ComparisonLayout& lay) {
  const Layout& L = lay.map.layout;
  const LegendMetrics& M = lay.M;
  drawLegendBox(cr, lay.legend_x, lay.legend_y, lay.legend_w, lay.legend_h);
  const double sx = lay.legend_x + M.pad;
  const double tx = sx + M.sample_w + M.sample_gap;
  const double cx = sx + 0.5 * M.sample_w;
  double y = legendRowY(M, lay.legend_y, 0, L);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    drawRunSample(cr, i, sx, sx + M.sample_w, y, L);
    setFont(cr, L.font, true);
    drawText(cr, runs[i].label, tx, y, false, L.s);
    setFont(cr, lay.sub_font);
    drawText(cr, outcomeText(runs[i].result), tx, y + 1.15 * lay.sub_font, false, L.s);
    y += lay.run_row;
  }
  y += lay.section_gap;
  for (const auto& k : lay.key) {
    switch (k.kind) {
      case KeyRow::GlobalPathRow:
        cairo_new_path(cr);
        cairo_move_to(cr, sx, y);
        cairo_line_to(cr, sx + M.sample_w, y);
        setGlobalPathStyle(cr, k.index, L);
        cairo_stroke(cr);
        break;
      case KeyRow::Track:
        cairo_new_path(cr);
        cairo_move_to(cr, sx, y);
        cairo_line_to(cr, sx + M.sample_w, y);
        setTrailStyle(cr, L, kTrackAlpha);
        cairo_stroke(cr);
        drawTrailDot(cr, cx, y, L, 0.7);
        break;
      case KeyRow::TimeMark:
        for (std::size_t m = 0; m < std::min<std::size_t>(runs.size(), 3); ++m) {
          drawRunMarker(cr, kMarkers[m], kInk, sx + (m + 0.5) * M.sample_w / 3.0, y,
                        0.85 * L.marker_r, L);
        }
        break;
      case KeyRow::Collision:
        drawCollisionMarker(cr, cx, y, 0.3 * L.font, L, kInk);
        break;
      case KeyRow::Timeout:
        drawTimeoutRing(cr, kInk, cx, y, 0.32 * L.font, L);
        break;
      case KeyRow::Start:
        drawStartMarker(cr, cx, y, L);
        break;
      case KeyRow::Goal:
        drawGoalMarker(cr, cx, y, L);
        break;
    }
    setFont(cr, L.font);
    drawText(cr, k.text, tx, y, false, L.s);
    y += M.row;
  }
}

}  // namespace

void renderComparisonFigure(const OccupancyGrid& grid, const std::vector<ComparisonRun>& runs,
                            const Vec2& start, const Vec2& goal,
                            const ComparisonFigureOptions& options,
                            const std::filesystem::path& png_file) {
  const Target target{png_file, kKind};
  validate(runs, grid, start, goal, options, target);
  const ComparisonData d = collectComparison(runs, options);
  const ComparisonLayout lay = layoutComparison(grid, runs, d, options, target);
  const Frame& F = lay.map.frame;
  const Layout& L = lay.map.layout;

  const Canvas canvas = makeCanvas(lay.size.width, lay.size.height, target);
  cairo_t* cr = canvas.context.get();
  SurfacePtr img = mapImage(grid, target);
  drawMap(cr, grid, img.get(), F);

  cairo_save(cr);  // lines, discs and dots are clipped to the map; end marks are not
  cairo_rectangle(cr, F.x0, F.y0, lay.map.map_w, lay.map.map_h);
  cairo_clip(cr);
  drawTracks(cr, runs, d, F, L);
  drawHitObstacles(cr, runs, F, L);
  for (std::size_t k = 0; k < d.global_paths.size(); ++k) {
    polyline(cr, *d.global_paths[k].points, F);
    setGlobalPathStyle(cr, k, L);
    cairo_stroke(cr);
  }
  const auto trails = drawExecutedPaths(cr, runs, F, L);
  drawMapOutline(cr, grid, F, L);
  // Time marks above every path.
  for (std::size_t i = runs.size(); i-- > 0;) {
    for (const auto& m : timeMarkers(trails[i], d.interval)) {
      drawRunMarker(cr, kMarkers[i % kMarkers.size()], runColour(i), F.px(m.p.x()), F.py(m.p.y()),
                    0.85 * L.marker_r, L);
    }
  }
  cairo_restore(cr);

  drawStartAndGoal(cr, start, goal, F, lay.map.map_w, L);
  drawRunEnds(cr, runs, F, L);
  drawTitle(cr, options.title, lay.map.title_w, F, lay.map.map_w, L);
  drawComparisonLegend(cr, runs, lay);
  drawScaleBar(cr, lay.bar_len_m, F, lay.map.map_h, L);
  writePng(cr, canvas.surface.get(), target);
}

}  // namespace ofnav::plot
