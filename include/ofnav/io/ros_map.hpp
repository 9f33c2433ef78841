// ROS map_server maps: a YAML metadata file plus a PGM or PNG image, with the semantics of
// Nav2's nav2_map_server map_io (loadMapYaml / loadMapFromFile / saveMapToFile).
#pragma once

#include <filesystem>
#include <string>

#include "ofnav/map/occupancy_grid.hpp"

namespace ofnav::io {

enum class RosMapMode { Trinary, Scale, Raw };

struct RosMapMetadata {
  std::filesystem::path image;  ///< resolved against the YAML's folder when relative
  double resolution = 0.0;      ///< [m/cell]
  Pose2 origin{};               ///< lower-left corner of cell (0,0) [m, m, rad]
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.25;
  RosMapMode mode = RosMapMode::Trinary;
};

/// Parses and validates the YAML. Required: image, resolution, origin, occupied_thresh,
/// free_thresh, negate (0/1 or true/false); optional: mode (trinary|scale|raw, default trinary).
/// Unknown keys, NaN, resolution <= 0, thresholds outside [0,1] or free >= occupied are errors.
RosMapMetadata readRosMapYaml(const std::filesystem::path& yaml_file);

/// Loads YAML + image into a grid (throws FormatError).
OccupancyGrid loadRosMap(const std::filesystem::path& yaml_file);

/// Writes `<stem>.yaml` + `<stem>.pgm` (trinary: free 254, occupied 0, unknown 205, with
/// occupied_thresh 0.65 and free_thresh 0.196 so that 205 reads back as unknown), atomically.
/// `yaml_file` must end in .yaml; the image goes beside it.
void saveRosMap(const OccupancyGrid& grid, const std::filesystem::path& yaml_file);

}  // namespace ofnav::io
