// A typed, strict reader over a YAML tree, shared by the io loaders of YAML files (scenarios,
// training configurations). Private to ofnav::io (not installed).
#pragma once

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <span>
#include <sstream>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "ofnav/common/parameters.hpp"
#include "ofnav/geometry/types.hpp"
#include "ofnav/io/format_error.hpp"
#include "yaml_layers.hpp"
#include "yaml_util.hpp"

namespace ofnav::io::detail {

/// Reads typed values out of the YAML tree. Every error names the file, the dotted path of the
/// field (e.g. "obstacles[1].spawn.region") and its line.
class YamlReader {
 public:
  explicit YamlReader(std::filesystem::path file) : file_(std::move(file)) {}
  /// A reader over a merged document (yaml_layers.hpp): errors name, and relative paths resolve
  /// against, the file each node came from. `layers` must outlive the reader.
  explicit YamlReader(const LayeredYaml& layers)
      : file_(layers.sources.back().second), layers_(&layers) {}

  /// Records every value the accessors below return, defaults included, into `resolved`
  /// (nullptr: none). `resolved` must outlive the reader.
  void recordInto(ResolvedConfig* resolved) { resolved_ = resolved; }
  /// Records `value` at `path` (for values read without these accessors).
  void record(const std::string& path, const YAML::Node& value) const {
    if (resolved_) resolved_->set(path, value);
  }
  void record(const std::string& path, double value) const {
    if (resolved_) resolved_->set(path, YAML::Node(yamlNumber(value)));
  }

  /// parent[key], or an undefined node when `parent` is missing or not a map (yaml-cpp throws
  /// on indexing a missing node's child), so a missing section reads as all defaults.
  static YAML::Node child(const YAML::Node& parent, std::string_view key) {
    if (!parent.IsDefined() || !parent.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    return parent[std::string(key)];
  }

  /// The file `node` came from.
  std::filesystem::path fileOf(const YAML::Node& node) const {
    return layers_ ? layers_->fileOf(node) : file_;
  }

  [[noreturn]] void fail(const std::string& path, const YAML::Node& node,
                         const std::string& message) const {
    throw FormatError(fileOf(node), "field '" + path + "'" + markSuffix(node.Mark()), message);
  }

  /// Rejects keys outside `known` and requires `node` to be a map (or absent).
  void checkKeys(const YAML::Node& node, const std::string& path,
                 std::initializer_list<std::string_view> known) const {
    checkKeys(node, path, std::span<const std::string_view>(known.begin(), known.size()));
  }
  void checkKeys(const YAML::Node& node, const std::string& path,
                 std::span<const std::string_view> known) const {
    if (!node.IsDefined() || node.IsNull()) return;
    if (!node.IsMap()) fail(path, node, "expected a map of keys, got " + describe(node));
    std::vector<std::string> seen;
    for (const auto& kv : node) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : describe(kv.first);
      // yaml-cpp keeps the first of two equal keys and drops the second without a word.
      if (std::find(seen.begin(), seen.end(), key) != seen.end()) {
        const std::string where = path.empty() ? "at the top level" : "in '" + path + "'";
        throw FormatError(fileOf(kv.first), "line " + std::to_string(kv.first.Mark().line + 1),
                          "key '" + key + "' appears twice " + where);
      }
      seen.push_back(key);
      bool ok = false;
      for (std::string_view k : known) ok = ok || k == key;
      if (!ok) {
        std::string list;
        for (std::string_view k : known) list += (list.empty() ? "" : ", ") + std::string(k);
        const std::string where = path.empty() ? "at the top level" : "in '" + path + "'";
        throw FormatError(fileOf(kv.first), "line " + std::to_string(kv.first.Mark().line + 1),
                          "unknown key '" + key + "' " + where + " (known: " + list + ")");
      }
    }
  }

  static std::string join(const std::string& path, std::string_view key) {
    return path.empty() ? std::string(key) : path + "." + std::string(key);
  }

  double number(const YAML::Node& node, const std::string& path) const {
    if (!node.IsScalar()) fail(path, node, "expected a number, got " + describe(node));
    const std::optional<double> v = parseYamlNumber(node.Scalar());
    if (!v) fail(path, node, "expected a number, got " + describe(node));
    if (!std::isfinite(*v)) fail(path, node, "expected a finite number, got " + describe(node));
    return *v;
  }

  /// Like number(), but `.inf` (YAML's infinity) is accepted and returned as +inf.
  double numberOrInfinity(const YAML::Node& parent, const std::string& path, std::string_view key,
                          double fallback, double lo) const {
    const YAML::Node node = child(parent, key);
    const std::string p = join(path, key);
    double v = fallback;
    if (node.IsDefined()) {
      const std::optional<double> inf =
          node.IsScalar() ? parseYamlNumber(node.Scalar()) : std::optional<double>();
      if (inf && std::isinf(*inf) && *inf > 0) {
        v = *inf;
      } else {
        v = number(node, p);
        if (v < lo) fail(p, node, outOfRange(node, lo, std::numeric_limits<double>::infinity()));
      }
    }
    record(p, v);
    return v;
  }

  /// The number at `key` if present (checked against [lo, hi]), else `fallback`.
  double number(const YAML::Node& parent, const std::string& path, std::string_view key,
                double fallback, double lo, double hi) const {
    const YAML::Node node = child(parent, key);
    const std::string p = join(path, key);
    double v = fallback;
    if (node.IsDefined()) {
      v = number(node, p);
      if (v < lo || v > hi) fail(p, node, outOfRange(node, lo, hi));
    }
    record(p, v);
    return v;
  }

  std::int64_t integer(const YAML::Node& parent, const std::string& path, std::string_view key,
                       std::int64_t fallback, std::int64_t lo, std::int64_t hi) const {
    const YAML::Node node = child(parent, key);
    const std::string p = join(path, key);
    std::int64_t out = fallback;
    if (node.IsDefined()) {
      const double v = number(node, p);
      if (v != std::floor(v) || std::abs(v) > 9e15) {
        fail(p, node, "expected an integer, got " + describe(node));
      }
      if (v < static_cast<double>(lo) || v > static_cast<double>(hi)) {
        fail(p, node, outOfRange(node, static_cast<double>(lo), static_cast<double>(hi)));
      }
      out = static_cast<std::int64_t>(v);
    }
    record(p, YAML::Node(std::to_string(out)));
    return out;
  }

  std::uint64_t seed(const YAML::Node& parent, const std::string& path, std::string_view key,
                     std::uint64_t fallback) const {
    const YAML::Node node = child(parent, key);
    const std::string p = join(path, key);
    std::uint64_t v = fallback;
    if (node.IsDefined()) {
      const std::string text = node.IsScalar() ? node.Scalar() : "";
      const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
      if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size()) {
        fail(p, node, "expected an unsigned 64-bit integer, got " + describe(node));
      }
    }
    record(p, YAML::Node(std::to_string(v)));
    return v;
  }

  std::string string(const YAML::Node& parent, const std::string& path, std::string_view key,
                     const std::string& fallback) const {
    const YAML::Node node = child(parent, key);
    std::string v = fallback;
    if (node.IsDefined()) {
      if (!node.IsScalar()) fail(join(path, key), node, "expected text, got " + describe(node));
      v = node.Scalar();
    }
    record(join(path, key), YAML::Node(v));
    return v;
  }

  /// One of `choices`, else an error listing them.
  std::string choice(const YAML::Node& parent, const std::string& path, std::string_view key,
                     const std::string& fallback,
                     std::initializer_list<std::string_view> choices) const {
    const YAML::Node node = child(parent, key);
    const std::string p = join(path, key);
    if (!node.IsDefined()) {
      record(p, YAML::Node(fallback));
      return fallback;
    }
    std::string list;
    for (std::string_view c : choices) {
      if (node.IsScalar() && node.Scalar() == c) {
        record(p, YAML::Node(std::string(c)));
        return std::string(c);
      }
      list += (list.empty() ? "" : ", ") + std::string(c);
    }
    fail(p, node, "expected one of " + list + ", got " + describe(node));
  }

  /// A switch written `on` or `off` (the error is choice()'s).
  bool onOff(const YAML::Node& parent, const std::string& path, std::string_view key,
             bool fallback) const {
    return choice(parent, path, key, fallback ? "on" : "off", {"on", "off"}) == "on";
  }

  /// A sequence of exactly `n` finite numbers.
  std::vector<double> numbers(const YAML::Node& node, const std::string& path, std::size_t n,
                              const std::string& shape) const {
    if (!node.IsSequence() || node.size() != n) {
      fail(path, node, "expected " + shape + ", got " + describe(node));
    }
    std::vector<double> out;
    for (std::size_t i = 0; i < n; ++i) {
      out.push_back(number(node[i], path + "[" + std::to_string(i) + "]"));
    }
    record(path, numberSequence(out));
    return out;
  }

  Vec2 point(const YAML::Node& node, const std::string& path) const {
    const auto v = numbers(node, path, 2, "[x, y]");
    return {v[0], v[1]};
  }
  /// The point at `key` if present, else `fallback`.
  Vec2 point(const YAML::Node& parent, const std::string& path, std::string_view key,
             const Vec2& fallback) const {
    const YAML::Node node = child(parent, key);
    if (node.IsDefined()) return point(node, join(path, key));
    record(join(path, key), numberSequence({fallback.x(), fallback.y()}));
    return fallback;
  }

  /// A scalar (lo = hi) or a sequence [lo, hi] with lo <= hi, both in [min, max].
  std::pair<double, double> range(const YAML::Node& parent, const std::string& path,
                                  std::string_view key, std::pair<double, double> fallback,
                                  double min, double max) const {
    const YAML::Node node = child(parent, key);
    const std::string p = join(path, key);
    std::pair<double, double> r = fallback;
    if (node.IsDefined()) {
      if (node.IsScalar()) {
        r.first = r.second = number(node, p);
      } else {
        const auto v = numbers(node, p, 2, "a number or a range [lo, hi]");
        r = {v[0], v[1]};
        if (r.first > r.second) fail(p, node, "range " + describe(node) + " has lo > hi");
      }
      if (r.first < min || r.second > max) fail(p, node, outOfRange(node, min, max));
    }
    if (r.first == r.second) {
      record(p, r.first);
    } else {
      record(p, numberSequence({r.first, r.second}));
    }
    return r;
  }

  std::filesystem::path file(const YAML::Node& parent, const std::string& path,
                             std::string_view key) const {
    const YAML::Node node = child(parent, key);
    if (!node.IsDefined()) fail(join(path, key), parent, "missing: a file name is required");
    if (!node.IsScalar() || node.Scalar().empty()) {
      fail(join(path, key), node, "expected a file name, got " + describe(node));
    }
    const std::filesystem::path f = node.Scalar();
    const std::filesystem::path resolved = f.is_absolute() ? f : fileOf(node).parent_path() / f;
    // Recorded absolute: the printed configuration reads back from any folder.
    record(join(path, key),
           YAML::Node(std::filesystem::absolute(resolved).lexically_normal().string()));
    return resolved;
  }

  const std::filesystem::path& path() const { return file_; }

 private:
  static std::string fmtNumber(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }
  static std::string outOfRange(const YAML::Node& node, double lo, double hi) {
    return describe(node) + " is outside the allowed range [" + fmtNumber(lo) + ", " +
           fmtNumber(hi) + "]";
  }

  std::filesystem::path file_;
  const LayeredYaml* layers_ = nullptr;
  ResolvedConfig* resolved_ = nullptr;
};

/// The keys of a parameter table, in its order.
class ParamKeys {
 public:
  std::vector<std::string_view> keys;
  void number(const ParamInfo& info, double&) { keys.push_back(info.name); }
  template <class T>
  void integer(const ParamInfo& info, T&) {
    keys.push_back(info.name);
  }
  void flag(const ParamInfo& info, bool&) { keys.push_back(info.name); }
  void seed(const ParamInfo& info, std::uint64_t&) { keys.push_back(info.name); }
  void numbers(const ParamInfo& info, std::vector<double>&) { keys.push_back(info.name); }
  template <class E>
  void choice(const ParamInfo& info, E&, std::span<const ParamChoice<E>>) {
    keys.push_back(info.name);
  }
  template <class P>
  void group(const ParamInfo& info, P&) {
    keys.push_back(info.name);
  }
  template <class Opt>
  void optional(const ParamInfo& info, Opt&) {
    keys.push_back(info.name);
  }
  void text(const ParamInfo& info, std::string&) { keys.push_back(info.name); }
  void file(const ParamInfo& info, std::string&) { keys.push_back(info.name); }
  void range(const ParamInfo& info, double&, double&) { keys.push_back(info.name); }
  void angle(const ParamInfo& info, double&) { keys.push_back(info.name); }
  template <class Point>
  void point(const ParamInfo& info, Point&) {
    keys.push_back(info.name);
  }
  template <class Point>
  void points(const ParamInfo& info, std::vector<Point>&) {
    keys.push_back(info.name);
  }
  template <class Box>
  void box(const ParamInfo& info, Box&) {
    keys.push_back(info.name);
  }
  template <class Pose, class Point>
  void pose(const ParamInfo& info, Pose&, const Point&) {
    keys.push_back(info.name);
  }
  template <class Path>
  void files(const ParamInfo& info, std::vector<Path>&) {
    keys.push_back(info.name);
  }
};

/// Reads a parameter struct from a YAML map through its table (common/parameters.hpp): unknown
/// and duplicate keys are errors, each value is checked against the table's range where it is
/// written (the error names the file, the dotted field and its line), switches are `on`/`off`,
/// choices are the table's names, and a group is a nested map read by its own table. Absent
/// keys keep the struct's values.
template <class P>
void readParams(const YamlReader& r, const YAML::Node& node, const std::string& path, P& params);

class ParamReader {
 public:
  ParamReader(const YamlReader& r, const YAML::Node& node, std::string path)
      : r_(r), node_(node), path_(std::move(path)) {}

  /// A range unbounded above also takes `.inf`.
  void number(const ParamInfo& info, double& value) {
    present(info);
    value = std::isinf(info.hi) ? r_.numberOrInfinity(node_, path_, info.name, value, info.lo)
                                : r_.number(node_, path_, info.name, value, info.lo, info.hi);
  }
  template <class T>
  void integer(const ParamInfo& info, T& value) {
    present(info);
    value = static_cast<T>(r_.integer(node_, path_, info.name, static_cast<std::int64_t>(value),
                                      static_cast<std::int64_t>(info.lo),
                                      static_cast<std::int64_t>(info.hi)));
  }
  void flag(const ParamInfo& info, bool& value) {
    present(info);
    value = r_.onOff(node_, path_, info.name, value);
  }
  void seed(const ParamInfo& info, std::uint64_t& value) {
    present(info);
    value = r_.seed(node_, path_, info.name, value);
  }
  /// A non-empty list of numbers, each in [lo, hi].
  void numbers(const ParamInfo& info, std::vector<double>& values) {
    const YAML::Node n = present(info);
    const std::string p = YamlReader::join(path_, info.name);
    if (n.IsDefined()) {
      if (!n.IsSequence() || n.size() == 0) {
        r_.fail(p, n,
                "expected a non-empty list of numbers in [" + fmtNumber(info.lo) + ", " +
                    fmtNumber(info.hi) + "], got " + describe(n));
      }
      values.clear();
      for (std::size_t i = 0; i < n.size(); ++i) {
        const std::string q = p + "[" + std::to_string(i) + "]";
        const double v = r_.number(n[i], q);
        if (v < info.lo || v > info.hi) {
          r_.fail(q, n[i],
                  describe(n[i]) + " is outside [" + fmtNumber(info.lo) + ", " +
                      fmtNumber(info.hi) + "]");
        }
        values.push_back(v);
      }
    }
    r_.record(p, numberSequence(values));
  }
  template <class E>
  void choice(const ParamInfo& info, E& value, std::span<const ParamChoice<E>> choices) {
    const YAML::Node n = present(info);
    const std::string p = YamlReader::join(path_, info.name);
    if (!n.IsDefined()) {
      for (const auto& c : choices) {
        if (c.value == value) r_.record(p, YAML::Node(std::string(c.name)));
      }
      return;
    }
    std::string list;
    for (const auto& c : choices) {
      if (n.IsScalar() && n.Scalar() == c.name) {
        value = c.value;
        r_.record(p, YAML::Node(std::string(c.name)));
        return;
      }
      list += (list.empty() ? "" : ", ") + std::string(c.name);
    }
    r_.fail(p, n, "expected one of " + list + ", got " + describe(n));
  }
  template <class P>
  void group(const ParamInfo& info, P& nested) {
    readParams(r_, present(info), YamlReader::join(path_, info.name), nested);
  }
  /// Present: the nested table, from its defaults; absent: left as it is (nothing recorded).
  template <class Opt>
  void optional(const ParamInfo& info, Opt& nested) {
    const YAML::Node n = present(info);
    if (!n.IsDefined()) return;
    nested.emplace();
    readParams(r_, n, YamlReader::join(path_, info.name), *nested);
  }
  void text(const ParamInfo& info, std::string& value) {
    present(info);
    value = r_.string(node_, path_, info.name, value);
  }
  /// Resolved against the file the key is in; absent and not required: left as it is.
  void file(const ParamInfo& info, std::string& value) {
    if (!YamlReader::child(node_, info.name).IsDefined() && !info.required) return;
    value = r_.file(node_, path_, info.name).string();
  }
  void range(const ParamInfo& info, double& lo, double& hi) {
    present(info);
    std::tie(lo, hi) = r_.range(node_, path_, info.name, {lo, hi}, info.lo, info.hi);
  }
  /// Degrees in the file, radians in the struct (the default round-trips through degrees).
  void angle(const ParamInfo& info, double& rad) {
    present(info);
    rad =
        r_.number(node_, path_, info.name, rad / kParamDegToRad, info.lo, info.hi) * kParamDegToRad;
  }
  template <class Point>
  void point(const ParamInfo& info, Point& value) {
    const YAML::Node n = present(info);
    const std::string p = YamlReader::join(path_, info.name);
    if (!n.IsDefined()) {
      r_.record(p, numberSequence({value.x(), value.y()}));
      return;
    }
    value = inRange(r_.point(n, p), info, n, p);
  }
  template <class Point>
  void points(const ParamInfo& info, std::vector<Point>& values) {
    const YAML::Node n = present(info);
    if (!n.IsDefined()) return;
    const std::string p = YamlReader::join(path_, info.name);
    if (!n.IsSequence() || n.size() == 0) {
      r_.fail(p, n, "expected a list of points [[x, y], ...], got " + describe(n));
    }
    values.clear();
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string q = p + "[" + std::to_string(i) + "]";
      values.push_back(inRange(r_.point(n[i], q), info, n[i], q));
    }
  }
  /// [x, y], facing `facing`, or [x, y, yaw_deg]; absent: left as it is (nothing recorded).
  template <class Pose, class Point>
  void pose(const ParamInfo& info, Pose& value, const Point& facing) {
    const YAML::Node n = present(info);
    if (!n.IsDefined()) return;
    const std::string p = YamlReader::join(path_, info.name);
    if (n.IsSequence() && n.size() == 3) {
      const auto v = r_.numbers(n, p, 3, "[x, y] or [x, y, yaw_deg]");
      inRange(Point(v[0], v[1]), info, n, p);
      value = {v[0], v[1], v[2] * kParamDegToRad};
      return;
    }
    if (!n.IsSequence() || n.size() != 2) {
      r_.fail(p, n, "expected [x, y] or [x, y, yaw_deg], got " + describe(n));
    }
    const Point a = inRange(r_.point(n, p), info, n, p);
    value = {a.x(), a.y(), std::atan2(facing.y() - a.y(), facing.x() - a.x())};
  }
  /// A non-empty list of file names, each resolved against the file it is in.
  template <class Path>
  void files(const ParamInfo& info, std::vector<Path>& values) {
    const YAML::Node n = present(info);
    const std::string p = YamlReader::join(path_, info.name);
    if (!n.IsDefined()) return;
    if (!n.IsSequence() || n.size() == 0) {
      r_.fail(p, n, "expected a non-empty list of file names, got " + describe(n));
    }
    values.clear();
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string q = p + "[" + std::to_string(i) + "]";
      if (!n[i].IsScalar() || n[i].Scalar().empty()) {
        r_.fail(q, n[i], "expected a file name, got " + describe(n[i]));
      }
      const std::filesystem::path f = n[i].Scalar();
      values.push_back(f.is_absolute() ? f : r_.fileOf(n[i]).parent_path() / f);
      r_.record(q,
                YAML::Node(std::filesystem::absolute(values.back()).lexically_normal().string()));
    }
  }
  /// [x_min, y_min, x_max, y_max]; absent: left as it is (nothing recorded).
  template <class Box>
  void box(const ParamInfo& info, Box& value) {
    const YAML::Node n = present(info);
    if (!n.IsDefined()) return;
    const std::string p = YamlReader::join(path_, info.name);
    const auto v = r_.numbers(n, p, 4, "[x_min, y_min, x_max, y_max]");
    if (v[2] < v[0] || v[3] < v[1]) {
      r_.fail(p, n, "x_max < x_min or y_max < y_min in " + describe(n));
    }
    for (double c : v) {
      if (c < info.lo || c > info.hi) r_.fail(p, n, outside(n, info));
    }
    value.min = {v[0], v[1]};
    value.max = {v[2], v[3]};
  }

 private:
  /// The node of a row's key; a required row that is absent is an error.
  YAML::Node present(const ParamInfo& info) const {
    const YAML::Node n = YamlReader::child(node_, info.name);
    if (!n.IsDefined() && info.required) {
      r_.fail(YamlReader::join(path_, info.name), node_, "missing: a required key");
    }
    return n;
  }
  template <class Point>
  Point inRange(const Point& p, const ParamInfo& info, const YAML::Node& n,
                const std::string& path) const {
    if (p.x() < info.lo || p.x() > info.hi || p.y() < info.lo || p.y() > info.hi) {
      r_.fail(path, n, outside(n, info));
    }
    return p;
  }
  static std::string outside(const YAML::Node& n, const ParamInfo& info) {
    return "a coordinate of " + describe(n) + " is outside [" + fmtNumber(info.lo) + ", " +
           fmtNumber(info.hi) + "]";
  }
  static std::string fmtNumber(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }
  const YamlReader& r_;
  YAML::Node node_;
  std::string path_;
};

/// The keys of P's table, in its order.
template <class P>
std::vector<std::string_view> paramKeys() {
  P params{};
  ParamKeys keys;
  params.describe(keys);
  return keys.keys;
}

/// Rejects keys outside P's table (readParams' first step, for loaders with checks of their own
/// to make before reading).
template <class P>
void checkParamKeys(const YamlReader& r, const YAML::Node& node, const std::string& path) {
  r.checkKeys(node, path, paramKeys<P>());
}

/// readParams' second step alone, for a block that holds keys of its own beside the table's
/// (the caller checks the keys).
template <class P>
void readParamValues(const YamlReader& r, const YAML::Node& node, const std::string& path,
                     P& params) {
  // A missing or empty block reads as the struct's values (and records them).
  ParamReader reader(r, node, path);
  params.describe(reader);
}

template <class P>
void readParams(const YamlReader& r, const YAML::Node& node, const std::string& path, P& params) {
  checkParamKeys<P>(r, node, path);
  readParamValues(r, node, path, params);
}

}  // namespace ofnav::io::detail
