// Parameter tables (common/parameters.hpp) to and from Python: keyword arguments are read
// through the same describe() tables as the YAML files, so a Python call takes exactly the keys
// a scenario file takes, with the same names, defaults, units and ranges.
//
//  - ParamsReader fills a struct from a dict: an unknown key is a ValueError naming it and the
//    keys allowed there; a value of the wrong type is a ValueError naming the key and the value.
//    Ranges are then checked by the struct's own validate(), as for files.
//  - ParamsWriter turns a struct into a dict of the same keys (the defaults a user can read).
// Angles are in degrees, as in files (the rows end in _deg).
#pragma once

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <set>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "bindings.hpp"
#include "ofnav/common/parameters.hpp"

namespace ofnav::python {

namespace py = pybind11;

/// `value` as the user wrote it, for messages: repr() and the type name.
inline std::string shown(const py::handle& value) {
  return std::string(py::str(py::repr(value))) + " (" +
         std::string(py::str(value.get_type().attr("__name__"))) + ")";
}

class ParamsReader {
 public:
  /// `path` prefixes messages ("mppi", "generator"); `dict` may be None (nothing given).
  ParamsReader(py::handle dict, std::string path) : path_(std::move(path)) {
    if (dict.is_none()) return;
    if (!py::isinstance<py::dict>(dict)) {
      throw std::invalid_argument(where() + "expected a dict of parameters, got " + shown(dict));
    }
    dict_ = py::reinterpret_borrow<py::dict>(dict);
    for (auto item : dict_) {
      if (!py::isinstance<py::str>(item.first)) {
        throw std::invalid_argument(where() + "parameter names are strings, got " +
                                    shown(item.first));
      }
    }
  }

  /// Throws when a key was not read by the table (after describe()).
  void finish() const {
    for (auto item : dict_) {
      const std::string key = py::cast<std::string>(item.first);
      if (seen_.count(key) == 0) {
        std::string allowed;
        for (const auto& k : keys_) allowed += (allowed.empty() ? "" : ", ") + k;
        throw std::invalid_argument(where() + "unknown parameter '" + key + "' (allowed: " +
                                    (allowed.empty() ? "none" : allowed) + ")");
      }
    }
  }

  void number(const ParamInfo& info, double& value) {
    if (auto v = take(info)) value = toNumber(*v, info);
  }
  template <class T>
  void integer(const ParamInfo& info, T& value) {
    if (auto v = take(info)) {
      const long long i = toInteger(*v, info);
      if constexpr (std::is_same_v<T, bool>) {
        if (i != 0 && i != 1) throw bad(info, *v, "0 or 1");
        value = i != 0;
      } else {
        if (i < static_cast<long long>(std::numeric_limits<T>::min()) ||
            (std::is_signed_v<T> && i > static_cast<long long>(std::numeric_limits<T>::max()))) {
          throw bad(info, *v, "an integer in range");
        }
        value = static_cast<T>(i);
      }
    }
  }
  void flag(const ParamInfo& info, bool& value) {
    if (auto v = take(info)) {
      if (!py::isinstance<py::bool_>(*v)) throw bad(info, *v, "True or False");
      value = py::cast<bool>(*v);
    }
  }
  void seed(const ParamInfo& info, std::uint64_t& value) {
    if (auto v = take(info)) {
      if (py::isinstance<py::bool_>(*v) || !py::hasattr(*v, "__index__")) {
        throw bad(info, *v, "an integer in [0, 2^64)");
      }
      try {
        value = py::cast<std::uint64_t>(py::reinterpret_steal<py::object>(
            PyNumber_Index(v->ptr())));
      } catch (const py::cast_error&) {
        throw bad(info, *v, "an integer in [0, 2^64)");
      }
    }
  }
  void numbers(const ParamInfo& info, std::vector<double>& values) {
    if (auto v = take(info)) {
      values.clear();
      for (const auto& x : sequence(*v, info)) values.push_back(toNumber(x, info));
    }
  }
  template <class E>
  void choice(const ParamInfo& info, E& value, std::span<const ParamChoice<E>> choices) {
    if (auto v = take(info)) {
      std::string list;
      for (const auto& c : choices) list += (list.empty() ? "" : ", ") + std::string(c.name);
      if (!py::isinstance<py::str>(*v)) throw bad(info, *v, "one of " + list);
      const std::string name = py::cast<std::string>(*v);
      for (const auto& c : choices) {
        if (c.name == name) {
          value = c.value;
          return;
        }
      }
      throw bad(info, *v, "one of " + list);
    }
  }
  void text(const ParamInfo& info, std::string& value) {
    if (auto v = take(info)) value = toText(*v, info);
  }
  void file(const ParamInfo& info, std::string& value) {
    if (auto v = take(info)) value = py::cast<std::string>(py::str(pathText(*v, info)));
  }
  void range(const ParamInfo& info, double& lo, double& hi) {
    if (auto v = take(info)) {
      if (py::isinstance<py::sequence>(*v) && !py::isinstance<py::str>(*v)) {
        const auto s = sequence(*v, info);
        if (s.size() != 2) throw bad(info, *v, "a number or [lo, hi]");
        lo = toNumber(s[0], info);
        hi = toNumber(s[1], info);
      } else {
        lo = hi = toNumber(*v, info);
      }
    }
  }
  void angle(const ParamInfo& info, double& rad) {
    if (auto v = take(info)) rad = toNumber(*v, info) * kParamDegToRad;
  }
  template <class Point>
  void point(const ParamInfo& info, Point& p) {
    if (auto v = take(info)) p = toPoint(*v, info);
  }
  template <class Point>
  void points(const ParamInfo& info, std::vector<Point>& ps) {
    if (auto v = take(info)) {
      ps.clear();
      for (const auto& x : sequence(*v, info)) ps.push_back(toPoint(x, info));
    }
  }
  template <class Box>
  void box(const ParamInfo& info, Box& b) {
    if (auto v = take(info)) {
      const auto s = sequence(*v, info);
      if (s.size() != 4) throw bad(info, *v, "[x_min, y_min, x_max, y_max]");
      b.min = {toNumber(s[0], info), toNumber(s[1], info)};
      b.max = {toNumber(s[2], info), toNumber(s[3], info)};
    }
  }
  template <class Pose, class Point>
  void pose(const ParamInfo& info, Pose& p, const Point& facing) {
    if (auto v = take(info)) {
      const auto s = sequence(*v, info);
      if (s.size() != 2 && s.size() != 3) throw bad(info, *v, "[x, y] or [x, y, yaw_deg]");
      p.x = toNumber(s[0], info);
      p.y = toNumber(s[1], info);
      p.yaw = s.size() == 3 ? toNumber(s[2], info) * kParamDegToRad
                            : std::atan2(facing.y() - p.y, facing.x() - p.x);
    }
  }
  template <class Path>
  void files(const ParamInfo& info, std::vector<Path>& fs) {
    if (auto v = take(info)) {
      fs.clear();
      for (const auto& x : sequence(*v, info)) {
        fs.push_back(Path(py::cast<std::string>(py::str(pathText(x, info)))));
      }
    }
  }
  template <class P>
  void group(const ParamInfo& info, P& nested) {
    if (auto v = take(info)) {
      ParamsReader inner(*v, dotted(info));
      nested.describe(inner);
      inner.finish();
    }
  }
  template <class Opt>
  void optional(const ParamInfo& info, Opt& nested) {
    if (auto v = take(info)) {
      if (v->is_none()) {
        nested.reset();
        return;
      }
      if (!nested) nested.emplace();
      ParamsReader inner(*v, dotted(info));
      nested->describe(inner);
      inner.finish();
    }
  }

 private:
  std::string where() const { return path_.empty() ? "" : path_ + ": "; }
  std::string dotted(const ParamInfo& info) const {
    return path_.empty() ? std::string(info.name) : path_ + "." + std::string(info.name);
  }
  std::optional<py::object> take(const ParamInfo& info) {
    const std::string key(info.name);
    keys_.push_back(key);
    seen_.insert(key);
    if (!dict_.contains(key)) return std::nullopt;
    return py::reinterpret_borrow<py::object>(dict_[py::str(key)]);
  }
  std::invalid_argument bad(const ParamInfo& info, const py::handle& v,
                            const std::string& expected) const {
    return std::invalid_argument(dotted(info) + ": expected " + expected + ", got " + shown(v));
  }
  double toNumber(const py::handle& v, const ParamInfo& info) const {
    if (py::isinstance<py::bool_>(v) || !(py::isinstance<py::float_>(v) || py::hasattr(v, "__float__")) ||
        py::isinstance<py::str>(v)) {
      throw bad(info, v, "a number");
    }
    return py::cast<double>(py::float_(py::reinterpret_borrow<py::object>(v)));
  }
  long long toInteger(const py::handle& v, const ParamInfo& info) const {
    if (py::isinstance<py::bool_>(v) || !py::hasattr(v, "__index__")) {
      throw bad(info, v, "an integer");
    }
    try {
      return py::cast<long long>(
          py::reinterpret_steal<py::object>(PyNumber_Index(v.ptr())));
    } catch (const py::cast_error&) {
      throw bad(info, v, "an integer in range");
    }
  }
  std::string toText(const py::handle& v, const ParamInfo& info) const {
    if (!py::isinstance<py::str>(v)) throw bad(info, v, "a string");
    return py::cast<std::string>(v);
  }
  py::object pathText(const py::handle& v, const ParamInfo& info) const {
    // str or os.PathLike
    if (py::isinstance<py::str>(v)) return py::reinterpret_borrow<py::object>(v);
    if (py::hasattr(v, "__fspath__")) return v.attr("__fspath__")();
    throw bad(info, v, "a file name (str or os.PathLike)");
  }
  std::vector<py::object> sequence(const py::handle& v, const ParamInfo& info) const {
    if (py::isinstance<py::str>(v) || !py::hasattr(v, "__iter__")) throw bad(info, v, "a list");
    std::vector<py::object> out;
    for (auto x : v) out.push_back(py::reinterpret_borrow<py::object>(x));
    return out;
  }
  Vec2 toPoint(const py::handle& v, const ParamInfo& info) const {
    const auto s = sequence(v, info);
    if (s.size() != 2) throw bad(info, v, "[x, y]");
    return {toNumber(s[0], info), toNumber(s[1], info)};
  }

  std::string path_;
  py::dict dict_;
  std::vector<std::string> keys_;
  std::set<std::string> seen_;
};

/// A struct's table as a dict of its current values (the same keys ParamsReader takes).
class ParamsWriter {
 public:
  py::dict dict;

  void number(const ParamInfo& info, double value) { set(info, py::float_(value)); }
  template <class T>
  void integer(const ParamInfo& info, T value) {
    set(info, py::int_(static_cast<long long>(value)));
  }
  void flag(const ParamInfo& info, bool value) { set(info, py::bool_(value)); }
  void seed(const ParamInfo& info, std::uint64_t value) { set(info, py::int_(value)); }
  void numbers(const ParamInfo& info, const std::vector<double>& values) {
    set(info, py::cast(values));
  }
  template <class E>
  void choice(const ParamInfo& info, const E& value, std::span<const ParamChoice<E>> choices) {
    if constexpr (std::is_same_v<E, std::string>) {
      set(info, py::str(value));
    } else {
      set(info, py::str(std::string(choiceName(value, choices))));
    }
  }
  void text(const ParamInfo& info, const std::string& value) { set(info, py::str(value)); }
  void file(const ParamInfo& info, const std::string& value) { set(info, py::str(value)); }
  void range(const ParamInfo& info, double lo, double hi) {
    if (lo == hi) {
      set(info, py::float_(lo));
    } else {
      set(info, py::make_tuple(lo, hi));
    }
  }
  void angle(const ParamInfo& info, double rad) { set(info, py::float_(rad / kParamDegToRad)); }
  template <class Point>
  void point(const ParamInfo& info, const Point& p) {
    set(info, py::make_tuple(p.x(), p.y()));
  }
  template <class Point>
  void points(const ParamInfo& info, const std::vector<Point>& ps) {
    py::list l;
    for (const auto& p : ps) l.append(py::make_tuple(p.x(), p.y()));
    set(info, l);
  }
  template <class Box>
  void box(const ParamInfo& info, const Box& b) {
    if (b.max.x() < b.min.x() || b.max.y() < b.min.y()) {
      set(info, py::none());
    } else {
      set(info, py::make_tuple(b.min.x(), b.min.y(), b.max.x(), b.max.y()));
    }
  }
  template <class Pose, class Point>
  void pose(const ParamInfo& info, const Pose& p, const Point&) {
    set(info, py::make_tuple(p.x, p.y, p.yaw / kParamDegToRad));
  }
  template <class Path>
  void files(const ParamInfo& info, const std::vector<Path>& fs) {
    py::list l;
    for (const auto& f : fs) l.append(py::str(std::string(f)));
    set(info, l);
  }
  template <class P>
  void group(const ParamInfo& info, P& nested) {
    ParamsWriter inner;
    nested.describe(inner);
    set(info, inner.dict);
  }
  template <class Opt>
  void optional(const ParamInfo& info, Opt& nested) {
    if (!nested) {
      set(info, py::none());
      return;
    }
    group(info, *nested);
  }

 private:
  void set(const ParamInfo& info, py::object value) {
    dict[py::str(std::string(info.name))] = std::move(value);
  }
};

/// `params` filled from `kwargs` (unknown keys and wrong types refused), not yet validated.
template <class P>
void readParams(py::handle kwargs, P& params, const std::string& path) {
  ParamsReader reader(kwargs, path);
  params.describe(reader);
  reader.finish();
}

/// The table of `params` as a dict.
template <class P>
py::dict writeParams(P params) {
  ParamsWriter writer;
  params.describe(writer);
  return writer.dict;
}

}  // namespace ofnav::python
