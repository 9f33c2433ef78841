// Publication-quality figure of planned paths on a map (the paper's Fig. 1), drawn with cairo.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "ofnav/geometry/types.hpp"
#include "ofnav/map/occupancy_grid.hpp"

namespace ofnav::plot {

struct PathSeries {
  std::string label;            ///< legend text, e.g. "Improved A*"
  std::vector<Vec2> waypoints;  ///< drawn as markers [m]
  std::vector<Vec2> line;       ///< drawn as the path line [m]; waypoints when empty
};

struct PathFigureOptions {
  std::string title;              ///< optional, drawn above the map
  double pixels_per_metre = 0.0;  ///< 0 picks a scale giving roughly 1600 px on the long side
  bool show_waypoints = true;
};

/// Renders the map (free white, occupied dark, unknown grey), each series in its own colour
/// with waypoint markers, start and goal markers, a legend and a scale bar, and writes a PNG
/// atomically. Throws std::runtime_error naming the file on failure.
void renderPathFigure(const OccupancyGrid& grid, const std::vector<PathSeries>& series,
                      const Vec2& start, const Vec2& goal, const PathFigureOptions& options,
                      const std::filesystem::path& png_file);

}  // namespace ofnav::plot
