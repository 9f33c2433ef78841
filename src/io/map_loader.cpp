#include "ofnav/io/map_loader.hpp"

#include <algorithm>
#include <cctype>
#include <string>

#include "ofnav/io/format_error.hpp"
#include "ofnav/io/moving_ai.hpp"
#include "ofnav/io/ros_map.hpp"

namespace ofnav::io {

OccupancyGrid loadMap(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  // Extensions are matched case-insensitively: MAP.YAML written on a case-insensitive file
  // system is still a ROS map.
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".yaml" || ext == ".yml") return loadRosMap(file);
  if (ext == ".map") return loadMovingAiMap(file, 1.0);
  if (ext.empty()) {
    throw FormatError(file, "",
                      "cannot tell the map format: the file name has no extension (expected "
                      ".yaml or .yml for a ROS map, .map for a Moving AI map)");
  }
  throw FormatError(file, "",
                    "unsupported map file extension '" + file.extension().string() +
                        "' (expected .yaml or .yml for a ROS map, .map for a Moving AI map)");
}

}  // namespace ofnav::io
