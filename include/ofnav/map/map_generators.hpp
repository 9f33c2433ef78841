// Seeded procedural map generators (random clutter, rooms, maze, corridors).
//
// All of them are deterministic functions of their options: the same seed gives the same map,
// on any platform (they draw from ofnav::Rng, not from std:: distributions).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "ofnav/map/occupancy_grid.hpp"

namespace ofnav {

enum class MapKind : std::uint8_t { Random, Rooms, Maze, Corridors };

std::string_view toString(MapKind kind);
/// Throws std::invalid_argument for an unknown name.
MapKind mapKindFromString(std::string_view name);

struct MapGeneratorOptions {
  MapKind kind = MapKind::Random;
  double width_m = 20.0;    ///< [m]
  double height_m = 20.0;   ///< [m]
  double resolution = 0.2;  ///< [m/cell]
  std::uint64_t seed = 1;
  bool border_walls = true;  ///< surround the map with a one-cell wall

  // random: axis-aligned rectangular blocks dropped until `density` of the area is occupied.
  double density = 0.15;        ///< target occupied fraction in [0, 0.9]
  double obstacle_min_m = 0.4;  ///< smallest block side [m]
  double obstacle_max_m = 1.6;  ///< largest block side [m]

  // rooms: recursive division into rooms joined by doors.
  double room_min_m = 3.0;    ///< rooms are not split below this side [m]
  double door_width_m = 1.0;  ///< [m]

  // maze (recursive backtracker) and corridors (a warehouse of blocks between aisles).
  double corridor_width_m = 1.2;  ///< [m]
  double wall_thickness_m = 0.2;  ///< maze walls and rooms walls [m]
  double block_m = 2.0;           ///< corridors: side of a block between aisles [m]

  /// Throws std::invalid_argument naming the field, the value and the allowed range.
  void validate() const;
};

OccupancyGrid generateMap(const MapGeneratorOptions& options);

}  // namespace ofnav
