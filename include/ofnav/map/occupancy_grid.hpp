// Occupancy grid with a metric resolution and an origin pose, in the ROS convention.
//
// Conventions (nav_msgs/OccupancyGrid, Nav2 map_server):
//  - The origin pose (x, y, yaw) is the pose of the lower-left corner of cell (0, 0).
//  - Cells are stored row-major with row 0 at the bottom; +row is +y in the (unrotated) map frame.
//  - A world point p lies in cell (floor(u / res), floor(v / res)) where (u, v) = R(-yaw)(p - o).
//    Cells are half-open: a point on a border between two cells belongs to the upper/right one,
//    and a point on the map's top or right edge is outside the map.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "ofnav/common/limits.hpp"
#include "ofnav/geometry/types.hpp"

namespace ofnav {

enum class CellState : std::uint8_t { Free = 0, Occupied = 1, Unknown = 2 };

/// How unknown cells count for planning and collision checking. Occupied is the safe default.
enum class UnknownCells : std::uint8_t { Occupied, Free };

struct CellCounts {
  std::size_t free = 0;
  std::size_t occupied = 0;
  std::size_t unknown = 0;
};

class OccupancyGrid {
 public:
  OccupancyGrid() = default;
  /// Throws std::invalid_argument for non-positive sizes, more than kMaxGridCells cells, a
  /// non-positive or non-finite resolution, or a non-finite origin.
  OccupancyGrid(int width, int height, double resolution, Pose2 origin = {},
                CellState fill = CellState::Free);

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_; }
  const Pose2& origin() const { return origin_; }
  std::size_t cellCount() const { return cells_.size(); }

  bool contains(Cell c) const {
    return c.col >= 0 && c.row >= 0 && c.col < width_ && c.row < height_;
  }
  /// Flat row-major index; the cell must be inside the map.
  std::size_t index(Cell c) const {
    return static_cast<std::size_t>(c.row) * static_cast<std::size_t>(width_) +
           static_cast<std::size_t>(c.col);
  }
  Cell cellAt(std::size_t index) const {
    return Cell{static_cast<int>(index % static_cast<std::size_t>(width_)),
                static_cast<int>(index / static_cast<std::size_t>(width_))};
  }

  CellState at(Cell c) const { return cells_[index(c)]; }
  void set(Cell c, CellState s) { cells_[index(c)] = s; }
  std::span<const CellState> cells() const { return cells_; }
  std::span<CellState> cells() { return cells_; }

  /// Blocked for planning/collision: occupied, or unknown when unknown counts as occupied.
  bool isBlocked(Cell c, UnknownCells unknown = UnknownCells::Occupied) const {
    const CellState s = at(c);
    return s == CellState::Occupied ||
           (s == CellState::Unknown && unknown == UnknownCells::Occupied);
  }
  /// 1 where blocked, 0 elsewhere, row-major.
  std::vector<std::uint8_t> blockedMask(UnknownCells unknown = UnknownCells::Occupied) const;

  CellCounts counts() const;

  // --- World <-> grid ----------------------------------------------------------------------
  /// Continuous grid coordinates [cells] of a world point: (u, v) / res, where cell (c, r)
  /// covers [c, c+1) x [r, r+1).
  Vec2 worldToGrid(const Vec2& world) const;
  /// Inverse of worldToGrid.
  Vec2 gridToWorld(const Vec2& grid) const;
  /// The cell containing a world point, or nullopt when the point is outside the map (or NaN).
  std::optional<Cell> worldToCell(const Vec2& world) const;
  /// World position of a cell's centre. Defined for any cell, inside the map or not.
  Vec2 cellCenter(Cell c) const;

 private:
  int width_ = 0;
  int height_ = 0;
  double resolution_ = 1.0;
  Pose2 origin_{};
  double cos_yaw_ = 1.0;
  double sin_yaw_ = 0.0;
  std::vector<CellState> cells_;
};

}  // namespace ofnav
