// Parameter validation shared by every parameter struct's validate().
#pragma once

#include <string_view>

namespace ofnav {

/// Throws std::invalid_argument reading "<group>.<field> = <value> is outside the allowed range
/// [lo, hi]" (just "<field> = ..." when group is empty) when value is NaN, infinite, or outside
/// [lo, hi].
void requireInRange(double value, double lo, double hi, std::string_view group,
                    std::string_view field);

}  // namespace ofnav
