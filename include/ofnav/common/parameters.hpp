// One parameter table per struct: each field's name, unit, range and one-line doc are declared
// once, in the struct's `describe(visitor)`, and its default is the member's initialiser. The
// same table drives validate() (ParamValidator below), the YAML readers (ofnav::io), the
// parameter reference in the docs (`ofnav params`) and, later, the Python bindings. Drake's
// Serialize(Archive*) and grid_map's parameter tables follow the same idea.
//
// A struct's table:
//   template <class V> void describe(V& v) {
//     v.number({"lookahead_m", "m", 0.05, 10.0, "look-ahead distance along the path"},
//     lookahead_m); v.integer({"horizon_steps", "steps", 1, 100, "..."}, horizon_steps);
//     v.flag({"braking_check", "", 0, 1, "..."}, braking_check);
//     v.choice({"screening", "", 0, 0, "..."}, screening, kExpertScreenings);
//     v.group({"shield", "", 0, 0, "..."}, shield);   // a nested struct with its own table
//     v.numbers({"alphas", "", 0.0, 2.0, "..."}, alphas);  // a non-empty list, each in range
//     v.seed({"seed", "", 0, 0, "..."}, seed);             // any unsigned 64-bit integer
//     v.text({"name", "", 0, 0, "..."}, name);             // free text
//     v.file({"file", "", 0, 0, "...", true}, file);       // relative to the file naming it
//     v.range({"speed_mps", "m/s", 0, 20, "..."}, lo, hi); // a number or [lo, hi] in range
//     v.angle({"spread_deg", "deg", 0, 180, "..."}, rad);  // degrees in files, radians here
//     v.point({"offset", "m", -1e9, 1e9, "..."}, p);       // [x, y]
//     v.points({"route", "m", -1e9, 1e9, "..."}, ps);      // [[x, y], ...]
//     v.box({"region", "m", -1e9, 1e9, "..."}, b);         // [x_min, y_min, x_max, y_max]
//     v.optional({"generator", "", 0, 0, "..."}, gen);     // std::optional of a table
//     v.pose({"start", "m", -1e9, 1e9, "..."}, pose, goal); // [x, y] facing goal, [x, y, yaw_deg]
//     v.files({"scenarios", "", 0, 0, "...", true}, fs);   // a non-empty list of file names
//   }
// Rows may depend on a field read before them (an obstacle group's rows on its `model`).
// A row marked `required` (ParamInfo's last member) must be in the file. Fields a caller
// derives (e.g. from the robot) stay out of the table; validate() checks them.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "ofnav/common/validation.hpp"

namespace ofnav {

/// The description of one field. `lo` and `hi` bound numbers and integers (inclusive).
struct ParamInfo {
  std::string_view name;
  std::string_view unit;  ///< "" for a dimensionless number, a switch or a choice
  double lo = 0.0;
  double hi = 0.0;
  std::string_view doc;
  bool required = false;  ///< the readers reject a file without it
};

/// Degrees (files) to radians (structs), for angle rows.
inline constexpr double kParamDegToRad = 3.14159265358979323846 / 180.0;

/// One value of an enumerated field, by the name files use.
template <class E>
struct ParamChoice {
  std::string_view name;
  E value;
};

/// The name of `value` in `choices` ("?" when it is not there).
template <class E>
std::string_view choiceName(E value, std::span<const ParamChoice<E>> choices) {
  for (const auto& c : choices) {
    if (c.value == value) return c.name;
  }
  return "?";
}

/// Checks every number and integer of a table against its range: throws
/// std::invalid_argument "<group>.<field> = <value> is outside the allowed range [lo, hi]"
/// (requireInRange's message; nested groups are dotted).
class ParamValidator {
 public:
  explicit ParamValidator(std::string group) : group_(std::move(group)) {}

  /// A range unbounded above also takes +inf.
  void number(const ParamInfo& info, double value) {
    if (std::isinf(info.hi) && value == info.hi) return;
    requireInRange(value, info.lo, info.hi, group_, info.name);
  }
  void integer(const ParamInfo& info, double value) {
    requireInRange(value, info.lo, info.hi, group_, info.name);
  }
  void flag(const ParamInfo&, bool) {}
  void seed(const ParamInfo&, std::uint64_t) {}
  void numbers(const ParamInfo& info, const std::vector<double>& values) {
    if (values.empty()) {
      throw std::invalid_argument(prefix() + std::string(info.name) + ": at least one value");
    }
    for (std::size_t i = 0; i < values.size(); ++i) {
      requireInRange(values[i], info.lo, info.hi, group_,
                     std::string(info.name) + "[" + std::to_string(i) + "]");
    }
  }
  /// Enumerations are typed; a choice held as text must be one of the table's names.
  template <class E>
  void choice(const ParamInfo& info, const E& value, std::span<const ParamChoice<E>> choices) {
    if constexpr (std::is_same_v<E, std::string>) {
      std::string list;
      for (const auto& c : choices) {
        if (c.value == value) return;
        list += (list.empty() ? "" : ", ") + std::string(c.name);
      }
      throw std::invalid_argument(prefix() + std::string(info.name) + ": '" + value +
                                  "' is not one of " + list);
    }
  }
  void text(const ParamInfo&, const std::string&) {}
  void file(const ParamInfo&, const std::string&) {}
  /// lo in [info.lo, info.hi], hi in [lo, info.hi].
  void range(const ParamInfo& info, double lo, double hi) {
    requireInRange(lo, info.lo, info.hi, group_, std::string(info.name) + "[0]");
    requireInRange(hi, lo, info.hi, group_, std::string(info.name) + "[1]");
  }
  /// The table's bounds are degrees; the value is radians.
  void angle(const ParamInfo& info, double rad) {
    // Compared in radians: deg * k is monotone in deg, so a bound read from a file holds here.
    if (std::isfinite(rad) && rad >= info.lo * kParamDegToRad && rad <= info.hi * kParamDegToRad) {
      return;
    }
    throw std::invalid_argument(prefix() + std::string(info.name) + " = " +
                                shortText(rad / kParamDegToRad) +
                                " deg is outside the allowed range [" + shortText(info.lo) + ", " +
                                shortText(info.hi) + "]");
  }
  /// Any 2-D point type with x() and y().
  template <class Point>
  void point(const ParamInfo& info, const Point& p) {
    requireInRange(p.x(), info.lo, info.hi, group_, std::string(info.name) + ".x");
    requireInRange(p.y(), info.lo, info.hi, group_, std::string(info.name) + ".y");
  }
  template <class Point>
  void points(const ParamInfo& info, const std::vector<Point>& ps) {
    for (std::size_t i = 0; i < ps.size(); ++i) {
      const std::string n = std::string(info.name) + "[" + std::to_string(i) + "]";
      requireInRange(ps[i].x(), info.lo, info.hi, group_, n + ".x");
      requireInRange(ps[i].y(), info.lo, info.hi, group_, n + ".y");
    }
  }
  /// Any pose type with x, y and yaw members; the position in range, the heading finite.
  template <class Pose, class Point>
  void pose(const ParamInfo& info, const Pose& p, const Point&) {
    requireInRange(p.x, info.lo, info.hi, group_, std::string(info.name) + ".x");
    requireInRange(p.y, info.lo, info.hi, group_, std::string(info.name) + ".y");
    requireInRange(p.yaw, -1e9, 1e9, group_, std::string(info.name) + ".yaw");
  }
  template <class Path>
  void files(const ParamInfo&, const std::vector<Path>&) {}
  /// A box with `min` and `max` corners; one with max < min on an axis is empty (unset).
  template <class Box>
  void box(const ParamInfo& info, const Box& b) {
    if (b.max.x() < b.min.x() || b.max.y() < b.min.y()) return;
    point(info, b.min);
    point(info, b.max);
  }
  template <class P>
  void group(const ParamInfo& info, P& nested) {
    ParamValidator inner(group_.empty() ? std::string(info.name)
                                        : group_ + "." + std::string(info.name));
    nested.describe(inner);
  }
  /// A nested table that may be absent (std::optional).
  template <class Opt>
  void optional(const ParamInfo& info, Opt& nested) {
    if (nested) group(info, *nested);
  }

 private:
  std::string prefix() const { return group_.empty() ? "" : group_ + "."; }
  static std::string shortText(double v) {  // as requireInRange prints: 0.2, 1e+05
    std::ostringstream out;
    out.precision(6);
    out << v;
    return out.str();
  }
  std::string group_;
};

/// Validates `params` against its table (a copy is described: describe() takes the fields by
/// reference so one table also serves the readers).
template <class P>
void validateTable(const P& params, std::string group) {
  P copy = params;
  ParamValidator v(std::move(group));
  copy.describe(v);
}

}  // namespace ofnav
