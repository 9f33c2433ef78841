#include "ofnav/map/distance_field.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ofnav {

void distanceTransform1d(const double* f, int n, double* d, int* v, double* z) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // Lower envelope of the parabolas y = (q - p)^2 + f[p] over the sites p with finite f
  // (a site with f = +inf never attains the minimum, and skipping it avoids inf - inf).
  auto intersect = [&](int q, int p) {
    return ((f[q] + static_cast<double>(q) * q) - (f[p] + static_cast<double>(p) * p)) /
           (2.0 * (q - p));
  };
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (f[q] == kInf) continue;
    if (k < 0) {
      k = 0;
      v[0] = q;
      z[0] = -kInf;
      z[1] = kInf;
      continue;
    }
    double s = intersect(q, v[k]);
    while (s <= z[k]) {  // terminates: z[0] = -inf
      --k;
      s = intersect(q, v[k]);
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kInf;
  }
  if (k < 0) {
    std::fill(d, d + n, kInf);
    return;
  }
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (z[j + 1] < q) ++j;
    const double dq = static_cast<double>(q - v[j]);
    d[q] = dq * dq + f[v[j]];
  }
}

DistanceField::DistanceField(const OccupancyGrid& grid, DistanceFieldOptions options)
    : width_(grid.width()),
      height_(grid.height()),
      resolution_(grid.resolution()),
      options_(options),
      frame_(1, 1, grid.resolution(), grid.origin()),
      blocked_(grid.blockedMask(options.unknown)) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // With a blocked border, work on a grid padded by one blocked cell on every side.
  const int pad = options.border_is_obstacle ? 1 : 0;
  const int W = width_ + 2 * pad;
  const int H = height_ + 2 * pad;
  std::vector<double> f(static_cast<std::size_t>(W) * H, kInf);
  for (int r = 0; r < H; ++r) {
    for (int c = 0; c < W; ++c) {
      const int ic = c - pad;
      const int ir = r - pad;
      const bool inside = ic >= 0 && ir >= 0 && ic < width_ && ir < height_;
      const bool blocked =
          inside ? blocked_[static_cast<std::size_t>(ir) * width_ + ic] != 0 : true;
      if (blocked) f[static_cast<std::size_t>(r) * W + c] = 0.0;
    }
  }
  const int n = std::max(W, H);
  std::vector<double> in(n), out(n), z(n + 1);
  std::vector<int> v(n);
  // Columns.
  for (int c = 0; c < W; ++c) {
    for (int r = 0; r < H; ++r) in[r] = f[static_cast<std::size_t>(r) * W + c];
    distanceTransform1d(in.data(), H, out.data(), v.data(), z.data());
    for (int r = 0; r < H; ++r) f[static_cast<std::size_t>(r) * W + c] = out[r];
  }
  // Rows.
  for (int r = 0; r < H; ++r) {
    double* row = &f[static_cast<std::size_t>(r) * W];
    distanceTransform1d(row, W, out.data(), v.data(), z.data());
    std::copy(out.begin(), out.begin() + W, row);
  }
  distance_.resize(static_cast<std::size_t>(width_) * height_);
  for (int r = 0; r < height_; ++r) {
    for (int c = 0; c < width_; ++c) {
      const double d2 = f[static_cast<std::size_t>(r + pad) * W + (c + pad)];
      distance_[static_cast<std::size_t>(r) * width_ + c] =
          d2 == kInf ? kInf : std::sqrt(d2) * resolution_;
    }
  }
}

double DistanceField::clearance(Cell c) const {
  const double half = 0.5 * resolution_;
  if (c.col < 0 || c.row < 0 || c.col >= width_ || c.row >= height_) {
    if (options_.border_is_obstacle) return -half;
    c.col = std::clamp(c.col, 0, width_ - 1);
    c.row = std::clamp(c.row, 0, height_ - 1);
  }
  const std::size_t i = index(c);
  if (blocked_[i]) return -half;
  return distance_[i] - half;
}

double DistanceField::clearanceAt(const Vec2& world) const {
  const Vec2 g = frame_.worldToGrid(world);
  if (!(std::isfinite(g.x()) && std::isfinite(g.y()))) return -0.5 * resolution_;
  // Cell centres sit at integer + 0.5; interpolate between the four around g.
  const double gx = g.x() - 0.5;
  const double gy = g.y() - 0.5;
  // Far outside the map: no need to interpolate.
  if (gx < -1.0 || gy < -1.0 || gx > width_ || gy > height_) {
    if (options_.border_is_obstacle) return -0.5 * resolution_;
  }
  const double fx = std::floor(gx);
  const double fy = std::floor(gy);
  const int c0 = static_cast<int>(std::clamp(fx, -2.0, static_cast<double>(width_ + 1)));
  const int r0 = static_cast<int>(std::clamp(fy, -2.0, static_cast<double>(height_ + 1)));
  const double tx = std::clamp(gx - fx, 0.0, 1.0);
  const double ty = std::clamp(gy - fy, 0.0, 1.0);
  const double c00 = clearance({c0, r0});
  const double c10 = clearance({c0 + 1, r0});
  const double c01 = clearance({c0, r0 + 1});
  const double c11 = clearance({c0 + 1, r0 + 1});
  // An infinite field (nothing blocked anywhere) stays infinite.
  if (std::isinf(c00) || std::isinf(c10) || std::isinf(c01) || std::isinf(c11)) {
    return std::numeric_limits<double>::infinity();
  }
  return (1 - ty) * ((1 - tx) * c00 + tx * c10) + ty * ((1 - tx) * c01 + tx * c11);
}

namespace {

// Distance from x to the interval [lo, lo + 1] (0 inside).
inline double gapTo(double x, double lo) {
  return std::max({lo - x, x - (lo + 1.0), 0.0});
}

}  // namespace

double DistanceField::exactGridDistance(const Vec2& g, int reach, double cap) const {
  double best2 = cap * cap;
  if (options_.border_is_obstacle) {
    // Everything outside [0, W] x [0, H] is blocked: the distance to it is the distance to the
    // nearest map edge (0 when g is outside).
    const double edge = std::min({g.x(), g.y(), width_ - g.x(), height_ - g.y()});
    const double e = std::max(edge, 0.0);
    best2 = std::min(best2, e * e);
  }
  const int cc = static_cast<int>(std::floor(g.x()));
  const int cr = static_cast<int>(std::floor(g.y()));
  const int c0 = std::max(cc - reach, 0), c1 = std::min(cc + reach, width_ - 1);
  const int r0 = std::max(cr - reach, 0), r1 = std::min(cr + reach, height_ - 1);
  for (int r = r0; r <= r1; ++r) {
    const double dy = gapTo(g.y(), r);
    const double dy2 = dy * dy;
    if (dy2 >= best2) continue;
    const std::uint8_t* row = &blocked_[static_cast<std::size_t>(r) * width_];
    for (int c = c0; c <= c1; ++c) {
      if (!row[c]) continue;
      const double dx = gapTo(g.x(), c);
      best2 = std::min(best2, dx * dx + dy2);
    }
  }
  return std::sqrt(best2);
}

std::optional<DistanceField::Probe> DistanceField::probe(const Vec2& world) const {
  const Vec2 g = frame_.worldToGrid(world);
  if (!(std::isfinite(g.x()) && std::isfinite(g.y()))) return std::nullopt;
  const bool inside = g.x() >= 0.0 && g.y() >= 0.0 && g.x() < width_ && g.y() < height_;
  if (!inside && options_.border_is_obstacle) return std::nullopt;  // on the blocked outside
  // The cell containing g (the nearest one for points outside an open border) and how far g is
  // from its centre: the field's value there bounds the distance from g both ways.
  const Cell c{std::clamp(static_cast<int>(std::floor(g.x())), 0, width_ - 1),
               std::clamp(static_cast<int>(std::floor(g.y())), 0, height_ - 1)};
  return Probe{g, distance_[index(c)] / resolution_, (g - Vec2(c.col + 0.5, c.row + 0.5)).norm()};
}

double DistanceField::obstacleDistance(const Vec2& world) const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const auto pr = probe(world);
  if (!pr) return 0.0;
  if (pr->d_centre == kInf && !options_.border_is_obstacle) return kInf;
  // Upper bound through the nearest blocked centre of the cell containing g (triangle
  // inequality: |g - q| <= |g - centre| + |centre - q|); the squares farther than that cannot
  // be nearest, so the exact search needs only this reach.
  const Vec2& g = pr->g;
  double bound = pr->d_centre + pr->to_centre;
  if (options_.border_is_obstacle) {
    bound = std::min(bound, std::min({g.x(), g.y(), width_ - g.x(), height_ - g.y()}) + 1.0);
  }
  const int reach = static_cast<int>(std::ceil(bound)) + 1;
  return exactGridDistance(g, reach, bound + 1.0) * resolution_;
}

double DistanceField::obstacleDistanceBelow(const Vec2& world, double limit) const {
  if (const auto pr = probe(world)) {
    // A blocked square is at least (distance to its centre - half diagonal) away; the margin,
    // far above rounding, keeps a value returned from here >= the exact distance's any bit.
    constexpr double kHalfDiagonal = 0.70710678118654752440;
    const double lower = (pr->d_centre - pr->to_centre - kHalfDiagonal) * resolution_;
    if (lower > limit + 1e-9 * std::max(1.0, std::abs(limit))) return lower;
  }
  return obstacleDistance(world);
}

double DistanceField::distanceLowerBound(const Vec2& world, double cap) const {
  const auto pr = probe(world);
  if (!pr) return 0.0;
  const double cap_cells = std::max(cap, 0.0) / resolution_;
  // Lower bound: a blocked square is at least (distance to its centre - half diagonal) away, and
  // every blocked centre (border padding included) at least d_centre - |g - centre|.
  constexpr double kHalfDiagonal = 0.70710678118654752440;
  const double lower = pr->d_centre - pr->to_centre - kHalfDiagonal;
  if (lower >= cap_cells) return lower * resolution_;
  // Otherwise measure exactly; min(true distance, cap + 1 cell) is still a lower bound.
  const int reach = static_cast<int>(std::ceil(cap_cells)) + 1;
  return exactGridDistance(pr->g, reach, cap_cells + 1.0) * resolution_;
}

bool DistanceField::isClear(const Vec2& world, double radius) const {
  if (!(radius > 0.0)) return !std::isnan(radius);  // every distance is >= 0
  // Not clear for sure when a blocked centre is nearer than the radius, by a margin far above
  // rounding (a blocked square is no farther than its centre): the exact search below could
  // not change the answer, and skipping it keeps wide radii in cluttered maps cheap.
  if (const auto pr = probe(world);
      pr && (pr->d_centre + pr->to_centre) * resolution_ < radius * (1.0 - 1e-9)) {
    return false;
  }
  return distanceLowerBound(world, radius) >= radius;
}

}  // namespace ofnav
