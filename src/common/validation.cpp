#include "ofnav/common/validation.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace ofnav {

void requireInRange(double value, double lo, double hi, std::string_view group,
                    std::string_view field) {
  if (std::isfinite(value) && value >= lo && value <= hi) return;
  std::ostringstream msg;
  msg.precision(6);  // shortest readable form: 0.2, 1e+05, nan
  if (!group.empty()) msg << group << '.';
  msg << field << " = " << value << " is outside the allowed range [" << lo << ", " << hi << "]";
  throw std::invalid_argument(msg.str());
}

}  // namespace ofnav
