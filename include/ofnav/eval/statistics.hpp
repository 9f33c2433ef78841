// Small statistics used by the evaluation reports.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

namespace ofnav::eval {

/// 95 % Wilson score interval for `successes` out of `trials` (z = 1.959964). Unlike the
/// normal approximation it stays inside [0, 1] and is sensible at 0 % and 100 %: for 100/100 it
/// is [0.963, 1]. trials = 0 gives [0, 1].
std::pair<double, double> wilsonInterval(std::size_t successes, std::size_t trials,
                                         double z = 1.959963984540054);

/// Nearest-rank percentile (q in [0, 100]) of `values`, which it sorts: the smallest value with
/// at least q % of the values at or below it. q = 0 gives the minimum, q = 100 the maximum.
/// An empty vector gives NaN.
double percentileNearestRank(std::vector<double>& values, double q);

}  // namespace ofnav::eval
