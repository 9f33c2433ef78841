// Seeded procedural map generators (random clutter, rooms, maze, corridors).
//
// All of them are deterministic functions of their options: the same seed gives the same map,
// on any platform (they draw from ofnav::Rng, not from std:: distributions).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "ofnav/common/parameters.hpp"
#include "ofnav/map/occupancy_grid.hpp"

namespace ofnav {

enum class MapKind : std::uint8_t { Random, Rooms, Maze, Corridors };

std::string_view toString(MapKind kind);
/// Throws std::invalid_argument for an unknown name.
MapKind mapKindFromString(std::string_view name);
inline constexpr ParamChoice<MapKind> kMapKinds[] = {{"random", MapKind::Random},
                                                     {"rooms", MapKind::Rooms},
                                                     {"maze", MapKind::Maze},
                                                     {"corridors", MapKind::Corridors}};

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

  /// The table of a scenario's `map.generator` block. Sizes below one cell (resolution) and
  /// maps above 1e8 cells are rejected by validate().
  template <class V>
  void describe(V& v) {
    v.choice({"kind", "", 0, 0, "random clutter, rooms, a maze or warehouse corridors"}, kind,
             std::span<const ParamChoice<MapKind>>(kMapKinds));
    v.number({"width_m", "m", 1e-3, 1e5, "map width"}, width_m);
    v.number({"height_m", "m", 1e-3, 1e5, "map height"}, height_m);
    v.number({"resolution", "m/cell", 1e-3, 100.0, "cell side"}, resolution);
    v.seed({"seed", "", 0, 0, "the generator's seed"}, seed);
    v.integer({"border_walls", "", 0, 1, "1: surround the map with a one-cell wall"}, border_walls);
    v.number({"density", "", 0.0, 0.9, "random: target occupied fraction"}, density);
    v.number({"obstacle_min_m", "m", 0.0, 1e4, "random: smallest block side"}, obstacle_min_m);
    v.number({"obstacle_max_m", "m", 0.0, 1e4, "random: largest block side"}, obstacle_max_m);
    v.number({"room_min_m", "m", 0.0, 1e4, "rooms: no room is split below this side"}, room_min_m);
    v.number({"door_width_m", "m", 0.0, 1e4, "rooms: door width"}, door_width_m);
    v.number({"corridor_width_m", "m", 0.0, 1e4, "maze, corridors: corridor width"},
             corridor_width_m);
    v.number({"wall_thickness_m", "m", 0.0, 1e4, "maze and rooms: wall thickness"},
             wall_thickness_m);
    v.number({"block_m", "m", 0.0, 1e4, "corridors: side of a block between aisles"}, block_m);
  }
  /// Throws std::invalid_argument naming the field, the value and the allowed range.
  void validate() const;
};

OccupancyGrid generateMap(const MapGeneratorOptions& options);

}  // namespace ofnav
