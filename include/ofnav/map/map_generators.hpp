// Seeded procedural map generators (random clutter, rooms, maze, corridors, BARN-style worlds).
//
// All of them are deterministic functions of their options: the same seed gives the same map,
// on any platform (they draw from ofnav::Rng, not from std:: distributions).
#pragma once

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "ofnav/common/parameters.hpp"
#include "ofnav/map/occupancy_grid.hpp"

namespace ofnav {

enum class MapKind : std::uint8_t { Random, Rooms, Maze, Corridors, Barn };

std::string_view toString(MapKind kind);
/// Throws std::invalid_argument for an unknown name.
MapKind mapKindFromString(std::string_view name);
inline constexpr ParamChoice<MapKind> kMapKinds[] = {{"random", MapKind::Random},
                                                     {"rooms", MapKind::Rooms},
                                                     {"maze", MapKind::Maze},
                                                     {"corridors", MapKind::Corridors},
                                                     {"barn", MapKind::Barn}};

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

  // barn (Perille et al., SSRR 2020): a field_cells x field_cells cellular-automaton field of
  // cylinders, cell_m apart, between containment walls; width_m and height_m follow from it.
  double fill_fraction = 0.2;    ///< initial probability that a cell holds a cylinder
  int smoothing_iterations = 3;  ///< cellular-automaton smoothing passes
  double cell_m = 0.15;          ///< cylinder diameter and spacing [m]
  int field_cells = 30;          ///< the field is field_cells x field_cells cylinder cells
  double path_radius_m = 0.25;   ///< a path from start to goal exists for this robot radius [m]
  int max_attempts = 1000;       ///< fields drawn before giving up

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
    v.number({"fill_fraction", "", 0.0, 0.9, "barn: initial fill probability of a cell"},
             fill_fraction);
    v.integer({"smoothing_iterations", "", 0, 20, "barn: cellular-automaton smoothing passes"},
              smoothing_iterations);
    v.number({"cell_m", "m", 0.01, 10.0, "barn: cylinder diameter and spacing"}, cell_m);
    v.integer({"field_cells", "", 3, 200, "barn: the field's side in cylinder cells"}, field_cells);
    v.number({"path_radius_m", "m", 0.0, 10.0,
              "barn: only worlds with a start-goal path for this robot radius are kept"},
             path_radius_m);
    v.integer({"max_attempts", "", 1, 1000000, "barn: fields drawn before giving up"},
              max_attempts);
  }
  /// Throws std::invalid_argument naming the field, the value and the allowed range.
  void validate() const;
};

/// Thrown when a generator cannot meet its guarantee (barn: no field with a path within
/// max_attempts draws): a valid request that did not succeed.
class MapGenerationFailed : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Throws std::invalid_argument on invalid options, MapGenerationFailed as above.
OccupancyGrid generateMap(const MapGeneratorOptions& options);

/// The BARN task on a `barn` map (docs/maps.md#barn-style-worlds): the map is the field's width
/// (field_cells * cell_m) wide; the robot starts in the start corridor, 1 m from the bottom edge
/// in the middle, facing +y; the field begins 2 m from the bottom edge; the goal is 10 m ahead of
/// the start, in the open area beyond the field.
struct BarnTask {
  Vec2 start{0.0, 0.0};
  double start_yaw = 0.0;  ///< [rad], +y
  Vec2 goal{0.0, 0.0};
  double width_m = 0.0;     ///< of the map
  double height_m = 0.0;    ///< of the map
  double field_y0_m = 0.0;  ///< where the field begins
};
BarnTask barnTask(const MapGeneratorOptions& options);

/// One smoothing pass of BARN's cellular automaton over an n x n field (cell (i, j) at
/// j * n + i, i lateral, j along the travel direction; 1 = cylinder): a cell with more than 4
/// filled neighbours (of 8) fills, one with fewer than 2 empties, others keep their state.
/// Neighbours beyond the lateral edges count as filled, beyond the ends as empty.
void smoothBarnField(std::vector<std::uint8_t>& cells, int n);

}  // namespace ofnav
