#include "cli_common.hpp"

#include <fmt/core.h>

#include <charconv>
#include <cmath>

namespace ofnav::cli {

namespace {

bool parseDouble(const std::string& s, double& out) {
  const char* begin = s.data();
  const char* end = s.data() + s.size();
  while (begin < end && *begin == ' ') ++begin;
  while (end > begin && end[-1] == ' ') --end;
  if (begin == end) return false;
  const auto r = std::from_chars(begin, end, out);
  return r.ec == std::errc() && r.ptr == end && std::isfinite(out);
}

}  // namespace

CLI::Validator finiteNumber(double lo, bool lo_allowed) {
  const bool bounded = lo > -1e308;
  const std::string what = !bounded ? "a finite number"
                                    : (lo_allowed ? "a finite number >= " : "a finite number > ") +
                                          fmt::format("{}", lo);
  return CLI::Validator(
      [lo, lo_allowed, what](std::string& value) -> std::string {
        double v = 0.0;
        if (!parseDouble(value, v) || v < lo || (!lo_allowed && v == lo)) {
          return "expected " + what + ", got '" + value + "'";
        }
        return {};
      },
      bounded ? (lo_allowed ? "NONNEGATIVE" : "POSITIVE") : "FINITE");
}

CLI::Validator notNegative() {
  return CLI::Validator(
      [](std::string& value) -> std::string {
        const auto first = value.find_first_not_of(' ');
        if (first != std::string::npos && value[first] == '-') {
          return "expected a non-negative integer, got '" + value + "'";
        }
        return {};
      },
      "NONNEGATIVE");
}

Vec2 parsePair(const std::string& text, const std::string& option) {
  const auto comma = text.find(',');
  double x = 0.0, y = 0.0;
  if (comma == std::string::npos || !parseDouble(text.substr(0, comma), x) ||
      !parseDouble(text.substr(comma + 1), y)) {
    throw InputError(option + ": expected two finite numbers X,Y in metres, got '" + text + "'");
  }
  return {x, y};
}

Cell parseCellPair(const std::string& text, const std::string& option) {
  const Vec2 v = parsePair(text, option);
  if (v.x() != std::floor(v.x()) || v.y() != std::floor(v.y()) || std::abs(v.x()) > 1e9 ||
      std::abs(v.y()) > 1e9) {
    throw InputError(option + ": expected two integers C,R, got '" + text + "'");
  }
  return Cell{static_cast<int>(v.x()), static_cast<int>(v.y())};
}

}  // namespace ofnav::cli
