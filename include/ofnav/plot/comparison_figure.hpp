// One episode driven by several configurations, overlaid on one map (`ofnav compare`): where
// each controller went, where it ended and how it fared, next to the moving obstacles it met.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "ofnav/geometry/types.hpp"
#include "ofnav/map/occupancy_grid.hpp"
#include "ofnav/sim/episode.hpp"

namespace ofnav::plot {

/// One configuration's run of the shared episode.
struct ComparisonRun {
  std::string label;          ///< legend text, e.g. "Improved A*-OFMPC"
  std::string planner_label;  ///< its global path's legend text, e.g. "Improved A*"
  /// Run with keep_trace = true. An empty trace (planning failed) is listed in the legend only.
  EpisodeResult result;
};

struct ComparisonFigureOptions {
  std::string title;              ///< optional, drawn above the map (e.g. scenario and run seed)
  double pixels_per_metre = 0.0;  ///< 0 picks a scale giving roughly 1600 px on the long side
  /// Time marks (the run's marker shape) along every path and dots along the obstacle tracks
  /// every this many seconds, so that positions at the same time can be matched; 0 picks a
  /// 1/2/5 x 10^k step giving about 8 marks over the longest run that did not time out.
  double time_marker_interval_s = 0.0;
};

/// Renders, on `grid`, and writes a PNG atomically:
///  - the map (free white, occupied dark, unknown grey), as renderPathFigure does;
///  - the obstacles' tracks, faint, with dots at the time marks; fainter and without dots for
///    an obstacle that never came within 1 m (of its disc) of any run's robot at the same time.
///    Obstacles that do not react to the robot (the default) follow the same tracks in every
///    run: they are taken from the longest run that did not time out (the longest run when all
///    did) and drawn for as long as it lasted. Reacting obstacles (ObstacleReaction) go
///    elsewhere in each run; their tracks are then the first run's that did not time out (the
///    first run's when all did), and the legend names it;
///  - each distinct global path (result.reference, by planner_label) dashed grey, one dash
///    pattern per planner;
///  - run i's executed path (its trace's poses, then final_pose) in colour i (Okabe–Ito
///    #0072B2, #D55E00, #CC79A7, #56B4E9, #E69F00, #009E73, then black; dashed from the 8th
///    on) over a white casing, with marker shape i (circle, square, triangle, diamond, ...) at
///    its time marks; the first run is drawn last (on top);
///  - where each run ended unless it reached the goal: an X in its colour after a collision
///    (with the disc of the obstacle hit, at that time, outlined in its colour) and a ring in
///    its colour after a timeout;
///  - start and goal markers, the title, a scale bar and a legend with each run's label and
///    outcome ("goal in 41.3 s", "collision with an obstacle at 12.0 s", "collision with a
///    wall at ...", "timeout after 600 s", "no path").
/// The output depends only on the input (deterministic).
/// Throws std::invalid_argument (naming the file and the run) when there is no run, no run has
/// a trace, the map is empty, a pose, point, obstacle or option is not finite, or
/// pixels_per_metre / time_marker_interval_s is negative. Throws std::runtime_error naming the
/// file when the figure would exceed cairo's size limit or cannot be written (e.g. its folder
/// does not exist); no file or temporary is left behind.
void renderComparisonFigure(const OccupancyGrid& grid, const std::vector<ComparisonRun>& runs,
                            const Vec2& start, const Vec2& goal,
                            const ComparisonFigureOptions& options,
                            const std::filesystem::path& png_file);

}  // namespace ofnav::plot
