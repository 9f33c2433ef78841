// Exact Euclidean distance transform of an occupancy grid (Felzenszwalb & Huttenlocher, 2012).
//
// distance(c) is the exact Euclidean distance [m] between the centre of cell c and the centre of
// the nearest blocked cell (0 on blocked cells), computed in O(cells) by two passes of the 1-D
// lower-envelope-of-parabolas transform. Clearance metrics, the Safety Distance Matrix, the
// planners' traversability and (later) the simulator's collision checks all share this one field.
//
// clearance(c) = distance(c) - res/2 approximates the distance from the cell centre to the
// *boundary* of the blocked region (the union of blocked squares): it is exact when the nearest
// obstacle face is axis-aligned with the cell, and over-estimates by at most (sqrt(2)-1)/2 * res
// (0.041 m at 0.2 m/cell) when the nearest point is an obstacle corner. Blocked cells get
// -res/2, so the bilinear interpolation clearanceAt() is exactly 0 on a face between a free and
// a blocked cell.
#pragma once

#include <cstdint>
#include <vector>

#include "ofnav/map/occupancy_grid.hpp"

namespace ofnav {

struct DistanceFieldOptions {
  UnknownCells unknown = UnknownCells::Occupied;
  /// Treat everything outside the map as an obstacle, so the map border is a wall.
  bool border_is_obstacle = true;
};

class DistanceField {
 public:
  DistanceField() = default;
  explicit DistanceField(const OccupancyGrid& grid, DistanceFieldOptions options = {});

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_; }
  const DistanceFieldOptions& options() const { return options_; }

  bool isBlocked(Cell c) const { return blocked_[index(c)] != 0; }
  const std::vector<std::uint8_t>& blockedMask() const { return blocked_; }

  /// Centre-to-centre distance [m] to the nearest blocked cell; +inf when nothing is blocked.
  /// The cell must be inside the map.
  double distance(Cell c) const { return distance_[index(c)]; }
  const std::vector<double>& distances() const { return distance_; }

  /// Approximate distance [m] from the cell centre to the nearest obstacle boundary
  /// (distance - res/2; -res/2 on blocked cells). Cells outside the map give -res/2 when the
  /// border is an obstacle, otherwise the value of the nearest cell inside.
  double clearance(Cell c) const;

  /// Bilinear interpolation of clearance() between the four surrounding cell centres, at a
  /// world point. This is the field every continuous check samples.
  double clearanceAt(const Vec2& world) const;

 private:
  std::size_t index(Cell c) const {
    return static_cast<std::size_t>(c.row) * static_cast<std::size_t>(width_) +
           static_cast<std::size_t>(c.col);
  }

  int width_ = 0;
  int height_ = 0;
  double resolution_ = 1.0;
  DistanceFieldOptions options_{};
  OccupancyGrid frame_;  // geometry only (resolution, origin), for world -> grid conversion
  std::vector<std::uint8_t> blocked_;
  std::vector<double> distance_;
};

/// 1-D squared distance transform of a sampled function f (Felzenszwalb & Huttenlocher):
/// d[q] = min_p ((q - p)^2 + f[p]). f may hold +inf. Exposed for testing.
void distanceTransform1d(const double* f, int n, double* d, int* v, double* z);

}  // namespace ofnav
