// Basic geometric types shared by every module.
//
// World coordinates are metres in the map frame (x right, y up). Grid coordinates are integer
// cells (col, row) with row 0 at the bottom, as in nav_msgs/OccupancyGrid. Keeping the two in
// distinct types (as grid_map does with Position/Index) makes it a compile error to mix them.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <compare>

namespace ofnav {

/// A point or vector in world coordinates [m].
using Vec2 = Eigen::Vector2d;

/// An integer grid cell: col grows with x, row grows with y (row 0 is the bottom row).
struct Cell {
  int col = 0;
  int row = 0;
  friend constexpr bool operator==(const Cell&, const Cell&) = default;
};

/// A planar pose: position [m] and heading [rad], counter-clockwise from +x.
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
  friend constexpr bool operator==(const Pose2&, const Pose2&) = default;
};

/// Wraps an angle to (-pi, pi].
inline double wrapAngle(double a) {
  constexpr double kPi = 3.14159265358979323846;
  a = std::remainder(a, 2.0 * kPi);
  if (a <= -kPi) a += 2.0 * kPi;
  return a;
}

}  // namespace ofnav
