// The Safety Distance Matrix of Zhai et al. (2024), paper §III-1, eq. (1)-(2).
//
// For a node n, K_n is the d x d window of cells centred on n with d = 2*round(L/res) + 1
// (eq. 2 writes d = [2(L x b) + 1] with b the map resolution; we read b as cells per metre,
// 1/res, so that d is an odd cell count covering the safety distance L on each side).
// S(n) = 1 when any blocked cell lies in K_n (and, with a blocked border, when K_n reaches past
// the map edge), else 0. The table is built once per map from a summed-area table in O(cells);
// planners look S(n) up in O(1).
#pragma once

#include <cstdint>
#include <vector>

#include "ofnav/map/distance_field.hpp"

namespace ofnav {

class SafetyDistanceMatrix {
 public:
  SafetyDistanceMatrix() = default;
  /// Uses the field's blocked mask and border convention. Throws std::invalid_argument when
  /// safety_distance_m is negative or not finite.
  SafetyDistanceMatrix(const DistanceField& field, double safety_distance_m);

  /// Half-width of the window in cells: round(L / res).
  int halfWidth() const { return half_; }
  /// Side of the window in cells, d of eq. (2).
  int windowSize() const { return 2 * half_ + 1; }
  /// S(n) of eq. (1), for the cell with flat index i.
  std::uint8_t at(std::size_t i) const { return s_[i]; }
  const std::vector<std::uint8_t>& values() const { return s_; }

 private:
  int half_ = 0;
  std::vector<std::uint8_t> s_;
};

}  // namespace ofnav
