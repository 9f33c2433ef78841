#include "ofnav/planning/safety_distance_matrix.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ofnav {

SafetyDistanceMatrix::SafetyDistanceMatrix(const DistanceField& field, double safety_distance_m) {
  if (!(std::isfinite(safety_distance_m) && safety_distance_m >= 0.0)) {
    throw std::invalid_argument("SdmOptions.safety_distance_m must be finite and >= 0, got " +
                                std::to_string(safety_distance_m));
  }
  // Eq. (2): d = 2*round(L/res) + 1 cells. A ratio within rounding error below a half rounds
  // up, as in exact arithmetic: 0.3 / 0.2 is 1.4999999999999998 in floating point, not 1.5.
  // A window wider than the map means the same as one just as wide (it reaches the border
  // everywhere); capping it keeps c +- half_ in int range whatever the caller asks for.
  const double cells = std::min(safety_distance_m / field.resolution(),
                                static_cast<double>(std::max(field.width(), field.height())));
  half_ = static_cast<int>(std::lround(cells + 1e-9 * std::max(1.0, cells)));
  const int w = field.width();
  const int h = field.height();
  const auto& blocked = field.blockedMask();
  // Summed-area table with a zero first row/column: sat(r, c) = blocked cells in [0,r) x [0,c).
  const std::size_t sw = static_cast<std::size_t>(w) + 1;
  std::vector<std::uint32_t> sat(sw * (static_cast<std::size_t>(h) + 1), 0);
  for (int r = 0; r < h; ++r) {
    std::uint32_t row_sum = 0;
    for (int c = 0; c < w; ++c) {
      row_sum += blocked[static_cast<std::size_t>(r) * w + c];
      sat[(r + 1) * sw + (c + 1)] = sat[r * sw + (c + 1)] + row_sum;
    }
  }
  const bool border = field.options().border_is_obstacle;
  s_.assign(static_cast<std::size_t>(w) * h, 0);
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const int c0 = c - half_, c1 = c + half_, r0 = r - half_, r1 = r + half_;
      if (border && (c0 < 0 || r0 < 0 || c1 >= w || r1 >= h)) {
        s_[static_cast<std::size_t>(r) * w + c] = 1;  // the window reaches the border wall
        continue;
      }
      const int cc0 = std::max(c0, 0), cc1 = std::min(c1, w - 1);
      const int rr0 = std::max(r0, 0), rr1 = std::min(r1, h - 1);
      const std::uint32_t count = sat[(rr1 + 1) * sw + (cc1 + 1)] - sat[rr0 * sw + (cc1 + 1)] -
                                  sat[(rr1 + 1) * sw + cc0] + sat[rr0 * sw + cc0];
      s_[static_cast<std::size_t>(r) * w + c] = count > 0 ? 1 : 0;
    }
  }
}

}  // namespace ofnav
