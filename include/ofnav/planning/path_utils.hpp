// Small polyline helpers shared by planners, metrics and plotting.
#pragma once

#include <vector>

#include "ofnav/geometry/types.hpp"

namespace ofnav {

/// Sum of segment lengths [m].
double polylineLength(const std::vector<Vec2>& points);

/// Resamples a polyline so that consecutive points are at most `spacing` apart. Every original
/// vertex is kept and each segment is split into equal parts. Throws std::invalid_argument when
/// spacing is not positive and finite.
std::vector<Vec2> densify(const std::vector<Vec2>& points, double spacing);

/// Heading changes [rad, wrapped to (-pi, pi]] at each interior vertex, skipping zero-length
/// segments.
std::vector<double> headingChanges(const std::vector<Vec2>& points);

}  // namespace ofnav
