// Exact Euclidean distance transform of an occupancy grid (Felzenszwalb & Huttenlocher, 2012).
//
// distance(c) is the exact Euclidean distance [m] between the centre of cell c and the centre of
// the nearest blocked cell (0 on blocked cells), computed in O(cells) by two passes of the 1-D
// lower-envelope-of-parabolas transform. Clearance metrics, the Safety Distance Matrix, the
// planners' traversability and (later) the simulator's collision checks all share this one field.
//
// Two ways to ask "how far is this point from an obstacle":
//  - obstacleDistance(p) / isClear(p, r) are EXACT: the Euclidean distance from p to the union of
//    blocked cell squares (and to the outside of the map when the border is an obstacle). They
//    use the field to bound the search, then measure the few candidate squares exactly. Every
//    safety decision (traversability, key-turning-node shortcuts, path clearance metrics, and
//    the simulator's collision checks) uses these.
//  - clearance(c) = distance(c) - res/2 and its bilinear interpolation clearanceAt(p) are a
//    smooth, cheap approximation (for costs and gradients): clearance(c) over-estimates by up to
//    (sqrt(2)-1)/2 * res at cell centres, and clearanceAt() by up to 0.354 * res at the convex
//    corner of an obstacle. It is exactly 0 on the face of a straight wall.
#pragma once

#include <cstdint>
#include <optional>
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
  /// World [m] to continuous grid coordinates [cells] (cell (c, r) spans [c, c+1) x [r, r+1)).
  Vec2 worldToGrid(const Vec2& world) const { return frame_.worldToGrid(world); }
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
  /// world point: smooth and cheap, but approximate (see the file comment). Not for safety.
  double clearanceAt(const Vec2& world) const;

  /// Exact Euclidean distance [m] from a world point to the nearest blocked cell square (or to
  /// the map's outside, with a blocked border); 0 inside an obstacle; +inf when nothing is
  /// blocked anywhere.
  double obstacleDistance(const Vec2& world) const;

  /// obstacleDistance(world) where that is below `limit` [m]; elsewhere some value >= limit,
  /// from the field's O(1) bound when it suffices. For callers that only act on small
  /// distances (a running minimum, a slow-down radius): the exact search scans O((d/res)^2)
  /// cells at distance d, which far from walls on fine maps dominates a simulation step.
  double obstacleDistanceBelow(const Vec2& world, double limit) const;

  /// obstacleDistance(world) >= radius, answered without the exact search when the field alone
  /// proves it (the common case away from obstacles).
  bool isClear(const Vec2& world, double radius) const;

  /// A lower bound L [m] on obstacleDistance(world) that is exact whenever the distance is below
  /// `cap` [m]: comparing L with any value up to `cap` gives the exact answer. Cheaper than
  /// obstacleDistance() far from obstacles (no search), and the search near them only reaches
  /// `cap`. Swept-disc checks use it to step along a segment by the certified free distance.
  double distanceLowerBound(const Vec2& world, double cap) const;

 private:
  /// A world point in grid coordinates, with the field's value at the cell containing it and the
  /// point's distance from that cell's centre [cells]. nullopt for a non-finite point or one on
  /// the blocked outside of the map (distance 0).
  struct Probe {
    Vec2 g;
    double d_centre;
    double to_centre;
  };
  std::optional<Probe> probe(const Vec2& world) const;

  /// Exact distance [cells] from grid point g to blocked squares within `reach` cells of the
  /// cell containing g (and to the outside when the border is blocked), capped at `cap`.
  double exactGridDistance(const Vec2& g, int reach, double cap) const;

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
