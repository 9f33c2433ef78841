// Moving AI Lab grid benchmarks (Sturtevant, 2012): `type octile` .map files and `version 1`
// .scen scenario files.
//
// Map coordinates: x is the column and y the row counted from the top. ofnav grids count rows
// from the bottom, so a Moving AI cell (x, y) is ofnav Cell{x, height - 1 - y}.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "ofnav/map/occupancy_grid.hpp"

namespace ofnav::io {

/// Loads a .map: '.', 'G', 'S' are free; '@', 'O', 'T', 'W' are occupied; any other character
/// is an error naming the line and column. CRLF and a missing final newline are accepted.
/// The grid gets `resolution` [m/cell] and a zero origin.
OccupancyGrid loadMovingAiMap(const std::filesystem::path& file, double resolution = 1.0);

struct MovingAiQuery {
  int bucket = 0;
  std::string map;  ///< as written in the file
  int map_width = 0;
  int map_height = 0;
  int start_x = 0, start_y = 0;  ///< Moving AI coordinates (y from the top)
  int goal_x = 0, goal_y = 0;
  double optimal_length = 0.0;  ///< in cell units
  int line = 0;                 ///< 1-based line number in the .scen file
};

/// Loads a `version 1` .scen (tab- or space-separated). Throws FormatError naming the line.
std::vector<MovingAiQuery> loadMovingAiScenario(const std::filesystem::path& file);

/// Moving AI (x, y) to an ofnav cell of a map `height` rows tall.
inline Cell movingAiCell(int x, int y, int height) {
  return Cell{x, height - 1 - y};
}

}  // namespace ofnav::io
