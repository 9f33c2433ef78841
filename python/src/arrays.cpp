// NumPy conversions with the checks every array argument gets.
#include <cmath>
#include <stdexcept>
#include <string>

#include "bindings.hpp"

namespace ofnav::python {

namespace {

std::string shapeText(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) {
    s += (i ? ", " : "") + std::to_string(a.shape(i));
  }
  return s + (a.ndim() == 1 ? ",)" : ")");
}

/// A float64 (N, k) view of `obj` for one of the allowed column counts, after the dtype check:
/// integers and floats convert, anything else (objects, strings, bools, complex) is refused.
py::array_t<double, py::array::c_style | py::array::forcecast> numericMatrix(
    const py::handle& obj, const std::string& what, std::initializer_list<py::ssize_t> columns,
    const std::string& expected) {
  py::array raw;
  try {
    raw = py::array::ensure(obj);
  } catch (const py::error_already_set&) {
    raw = py::array();
  }
  if (!raw) {
    throw std::invalid_argument(what + ": expected " + expected + ", got a " +
                                std::string(py::str(obj.get_type().attr("__name__"))));
  }
  const char kind = raw.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u') {
    throw std::invalid_argument(what + ": expected " + expected + " of numbers, got dtype " +
                                std::string(py::str(raw.dtype())));
  }
  // An empty list has shape (0,): taken as no rows.
  if (raw.ndim() == 1 && raw.shape(0) == 0) {
    return py::array_t<double, py::array::c_style | py::array::forcecast>(
        std::vector<py::ssize_t>{0, *columns.begin()});
  }
  bool ok = raw.ndim() == 2;
  if (ok) {
    ok = false;
    for (py::ssize_t c : columns) ok = ok || raw.shape(1) == c;
  }
  if (!ok) {
    throw std::invalid_argument(what + ": expected " + expected + ", got shape " +
                                shapeText(raw));
  }
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(raw);
  const double* d = a.data();
  for (py::ssize_t i = 0; i < a.size(); ++i) {
    if (!std::isfinite(d[i])) {
      const py::ssize_t row = i / a.shape(1), col = i % a.shape(1);
      throw std::invalid_argument(what + ": element [" + std::to_string(row) + ", " +
                                  std::to_string(col) + "] is " + std::to_string(d[i]) +
                                  "; every value must be finite");
    }
  }
  return a;
}

}  // namespace

py::array_t<double> pointsToArray(const std::vector<Vec2>& points) {
  py::array_t<double> a({static_cast<py::ssize_t>(points.size()), py::ssize_t{2}});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < points.size(); ++i) {
    m(i, 0) = points[i].x();
    m(i, 1) = points[i].y();
  }
  return a;
}

std::vector<Vec2> arrayToPoints(const py::handle& obj, const std::string& what) {
  const auto a = numericMatrix(obj, what, {2}, "an (N, 2) array of x, y [m]");
  const auto m = a.unchecked<2>();
  std::vector<Vec2> out;
  out.reserve(static_cast<std::size_t>(m.shape(0)));
  for (py::ssize_t i = 0; i < m.shape(0); ++i) out.emplace_back(m(i, 0), m(i, 1));
  return out;
}

std::vector<ObstacleState> arrayToObstacles(const py::handle& obj, const std::string& what) {
  if (obj.is_none()) return {};
  const auto a =
      numericMatrix(obj, what, {4, 5}, "an (M, 4) or (M, 5) array of x, y, vx, vy[, radius]");
  const auto m = a.unchecked<2>();
  std::vector<ObstacleState> out(static_cast<std::size_t>(m.shape(0)));
  for (py::ssize_t i = 0; i < m.shape(0); ++i) {
    ObstacleState& o = out[static_cast<std::size_t>(i)];
    o.position = {m(i, 0), m(i, 1)};
    o.velocity = {m(i, 2), m(i, 3)};
    if (m.shape(1) == 5) {
      if (!(m(i, 4) > 0.0)) {
        throw std::invalid_argument(what + ": the radius of row " + std::to_string(i) +
                                    " is " + std::to_string(m(i, 4)) + "; it must be > 0");
      }
      o.radius = m(i, 4);
    }
  }
  return out;
}

py::array_t<double> obstaclesToArray(const std::vector<ObstacleState>& obstacles) {
  py::array_t<double> a({static_cast<py::ssize_t>(obstacles.size()), py::ssize_t{5}});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const ObstacleState& o = obstacles[i];
    m(i, 0) = o.position.x();
    m(i, 1) = o.position.y();
    m(i, 2) = o.velocity.x();
    m(i, 3) = o.velocity.y();
    m(i, 4) = o.radius;
  }
  return a;
}

double toFiniteDouble(const py::handle& obj, const std::string& what) {
  if (py::isinstance<py::bool_>(obj) || py::isinstance<py::str>(obj) ||
      !py::hasattr(obj, "__float__")) {
    throw std::invalid_argument(what + ": expected a number, got " +
                                std::string(py::str(py::repr(obj))));
  }
  const double v = py::cast<double>(py::float_(py::reinterpret_borrow<py::object>(obj)));
  if (!std::isfinite(v)) {
    throw std::invalid_argument(what + ": expected a finite number, got " + std::to_string(v));
  }
  return v;
}

Vec2 toPoint(const py::handle& obj, const std::string& what) {
  if (py::isinstance<py::str>(obj) || !py::hasattr(obj, "__len__") || py::len(obj) != 2) {
    throw std::invalid_argument(what + ": expected (x, y) [m], got " +
                                std::string(py::str(py::repr(obj))));
  }
  py::sequence s = py::reinterpret_borrow<py::sequence>(obj);
  return {toFiniteDouble(s[0], what + "[0]"), toFiniteDouble(s[1], what + "[1]")};
}

Pose2 toPose(const py::handle& obj, const std::string& what) {
  if (py::hasattr(obj, "yaw") && py::hasattr(obj, "x") && py::hasattr(obj, "y")) {
    return {toFiniteDouble(obj.attr("x"), what + ".x"), toFiniteDouble(obj.attr("y"), what + ".y"),
            toFiniteDouble(obj.attr("yaw"), what + ".yaw")};
  }
  if (py::isinstance<py::str>(obj) || !py::hasattr(obj, "__len__") || py::len(obj) != 3) {
    throw std::invalid_argument(what + ": expected (x, y, yaw) [m, m, rad], got " +
                                std::string(py::str(py::repr(obj))));
  }
  py::sequence s = py::reinterpret_borrow<py::sequence>(obj);
  return {toFiniteDouble(s[0], what + "[0]"), toFiniteDouble(s[1], what + "[1]"),
          toFiniteDouble(s[2], what + "[2]")};
}

}  // namespace ofnav::python
