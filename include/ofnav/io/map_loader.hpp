// Loads any supported map file by its extension: .yaml/.yml (ROS map_server) or .map (Moving AI).
#pragma once

#include <filesystem>

#include "ofnav/map/occupancy_grid.hpp"

namespace ofnav::io {

/// Throws FormatError naming the file on any problem, including an unknown extension.
OccupancyGrid loadMap(const std::filesystem::path& file);

}  // namespace ofnav::io
