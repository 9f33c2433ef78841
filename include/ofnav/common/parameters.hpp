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
//     v.choice({"base", "", 0, 0, "..."}, base, kResidualBases);
//     v.group({"shield", "", 0, 0, "..."}, shield);   // a nested struct with its own table
//     v.numbers({"alphas", "", 0.0, 2.0, "..."}, alphas);  // a non-empty list, each in range
//     v.seed({"seed", "", 0, 0, "..."}, seed);             // any unsigned 64-bit integer
//   }
// Fields a caller derives (e.g. from the robot) stay out of the table; validate() checks them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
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
};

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

  void number(const ParamInfo& info, double value) {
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
  template <class E>
  void choice(const ParamInfo&, E, std::span<const ParamChoice<E>>) {}
  template <class P>
  void group(const ParamInfo& info, P& nested) {
    ParamValidator inner(group_.empty() ? std::string(info.name)
                                        : group_ + "." + std::string(info.name));
    nested.describe(inner);
  }

 private:
  std::string prefix() const { return group_.empty() ? "" : group_ + "."; }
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
