// Publication-quality figure of one simulated episode (the paper's Fig. 2), drawn with cairo:
// the map, the reference path, the executed robot path coloured by commanded speed, the moving
// obstacles' trails and final discs, and, after a collision, where it happened.
#pragma once

#include <filesystem>
#include <string>

#include "ofnav/geometry/types.hpp"
#include "ofnav/map/occupancy_grid.hpp"
#include "ofnav/sim/episode.hpp"

namespace ofnav::plot {

struct EpisodeFigureOptions {
  std::string title;              ///< optional, drawn above the map (e.g. config and outcome)
  double pixels_per_metre = 0.0;  ///< 0 picks a scale giving roughly 1600 px on the long side
  double speed_max_mps = 1.0;     ///< top of the colour scale [m/s]; faster is drawn as the top
  /// Time markers (dots, some labelled "5 s", "10 s", ...) along the obstacle trails and the
  /// robot path every this many seconds of simulated time; 0 draws none.
  double trail_marker_interval_s = 5.0;
  double robot_radius_m = 0.12;  ///< the robot's footprint, drawn at its final pose
};

/// Renders the episode in `result` on `grid` and writes a PNG atomically:
///  - the map (free white, occupied dark, unknown grey), as renderPathFigure does;
///  - result.reference.dense (its waypoints when dense is empty) as a dashed grey line;
///  - the executed path, the poses of result.trace followed by result.final_pose, each step's
///    segment coloured by its commanded |v| on the viridis colour map from 0 to speed_max_mps,
///    with a vertical colour bar labelled "speed [m/s]";
///  - each obstacle's trail (its positions over the trace and at the end, only while present)
///    as a thin line with time markers, and its disc at the end (result.final_obstacles, or
///    the last trace step's obstacles when that is empty) at its true radius;
///  - start and goal markers, the robot's footprint at its final pose, and, when the outcome is
///    a collision, a red X at the final pose (plus a red disc for the obstacle hit);
///  - a legend, a scale bar and the title.
/// Throws std::invalid_argument (naming the file) when result.trace is empty, the map is empty,
/// a pose, point or option is not finite, or an option is out of range (pixels_per_metre < 0,
/// speed_max_mps <= 0, trail_marker_interval_s < 0, robot_radius_m <= 0). Throws
/// std::runtime_error naming the file when the figure would exceed cairo's size limit or
/// cannot be written (e.g. its folder does not exist); no file or temporary is left behind.
void renderEpisodeFigure(const OccupancyGrid& grid, const EpisodeResult& result, const Vec2& start,
                         const Vec2& goal, const EpisodeFigureOptions& options,
                         const std::filesystem::path& png_file);

}  // namespace ofnav::plot
