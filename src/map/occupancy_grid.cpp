#include "ofnav/map/occupancy_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ofnav {

OccupancyGrid::OccupancyGrid(int width, int height, double resolution, Pose2 origin, CellState fill)
    : width_(width), height_(height), resolution_(resolution), origin_(origin) {
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument("OccupancyGrid: width and height must be positive, got " +
                                std::to_string(width) + " x " + std::to_string(height));
  }
  if (static_cast<std::size_t>(width) * static_cast<std::size_t>(height) > kMaxGridCells) {
    throw std::invalid_argument("OccupancyGrid: " + std::to_string(width) + " x " +
                                std::to_string(height) + " cells exceeds the limit of " +
                                std::to_string(kMaxGridCells) + " cells");
  }
  if (!(std::isfinite(resolution) && resolution > 0.0)) {
    throw std::invalid_argument("OccupancyGrid: resolution must be a positive finite number, got " +
                                std::to_string(resolution));
  }
  if (!(std::isfinite(origin.x) && std::isfinite(origin.y) && std::isfinite(origin.yaw))) {
    throw std::invalid_argument("OccupancyGrid: origin must be finite");
  }
  cos_yaw_ = std::cos(origin.yaw);
  sin_yaw_ = std::sin(origin.yaw);
  // An exact zero yaw must give an exact identity rotation (cos(0) is 1, sin(0) is 0).
  cells_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), fill);
}

std::vector<std::uint8_t> OccupancyGrid::blockedMask(UnknownCells unknown) const {
  std::vector<std::uint8_t> mask(cells_.size());
  for (std::size_t i = 0; i < cells_.size(); ++i) {
    const CellState s = cells_[i];
    mask[i] =
        (s == CellState::Occupied || (s == CellState::Unknown && unknown == UnknownCells::Occupied))
            ? 1
            : 0;
  }
  return mask;
}

CellCounts OccupancyGrid::counts() const {
  CellCounts c;
  for (CellState s : cells_) {
    switch (s) {
      case CellState::Free:
        ++c.free;
        break;
      case CellState::Occupied:
        ++c.occupied;
        break;
      case CellState::Unknown:
        ++c.unknown;
        break;
    }
  }
  return c;
}

Vec2 OccupancyGrid::worldToGrid(const Vec2& world) const {
  const double dx = world.x() - origin_.x;
  const double dy = world.y() - origin_.y;
  // Rotate by -yaw into the map frame.
  const double u = cos_yaw_ * dx + sin_yaw_ * dy;
  const double v = -sin_yaw_ * dx + cos_yaw_ * dy;
  return {u / resolution_, v / resolution_};
}

Vec2 OccupancyGrid::gridToWorld(const Vec2& grid) const {
  const double u = grid.x() * resolution_;
  const double v = grid.y() * resolution_;
  return {origin_.x + cos_yaw_ * u - sin_yaw_ * v, origin_.y + sin_yaw_ * u + cos_yaw_ * v};
}

namespace {
// floor() that treats values within rounding error of an integer as that integer, so a point
// typed in as lying on a cell border (0.6 m at 0.2 m/cell gives 2.9999999999999996 cells) lands
// in the cell the border belongs to, as it would in exact arithmetic.
double snappedFloor(double g) {
  const double r = std::round(g);
  if (std::abs(g - r) <= 1e-9 * std::max(1.0, std::abs(g))) return r;
  return std::floor(g);
}
}  // namespace

std::optional<Cell> OccupancyGrid::worldToCell(const Vec2& world) const {
  const Vec2 g = worldToGrid(world);
  if (!(std::isfinite(g.x()) && std::isfinite(g.y()))) return std::nullopt;
  const double fc = snappedFloor(g.x());
  const double fr = snappedFloor(g.y());
  if (fc < 0.0 || fr < 0.0 || fc >= width_ || fr >= height_) return std::nullopt;
  return Cell{static_cast<int>(fc), static_cast<int>(fr)};
}

Vec2 OccupancyGrid::cellCenter(Cell c) const {
  return gridToWorld({c.col + 0.5, c.row + 0.5});
}

}  // namespace ofnav
