// Shared pieces of the Python module ofnav._core: the per-area binders, NumPy conversions
// with the checks every array argument gets, and the parameter tables read from keyword
// arguments. The module is an adapter: it holds no logic of its own beyond conversion.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "ofnav/geometry/types.hpp"
#include "ofnav/world/dynamic_obstacles.hpp"

namespace ofnav::python {

namespace py = pybind11;

void bindErrors(py::module_& m);
void bindMaps(py::module_& m);
void bindPlanning(py::module_& m);
void bindControl(py::module_& m);
void bindScenarios(py::module_& m);
void bindSession(py::module_& m);

/// An (N, 2) float64 array of points (a copy).
py::array_t<double> pointsToArray(const std::vector<Vec2>& points);

/// Points from an (N, 2) array or a sequence of (x, y) pairs. Throws std::invalid_argument
/// (ValueError) naming `what`, the expected shape and what was given, for another shape, a
/// non-numeric dtype, or a non-finite value.
std::vector<Vec2> arrayToPoints(const py::handle& obj, const std::string& what);

/// Obstacles from an (M, 4) or (M, 5) array: x, y, vx, vy[, radius]; four columns take
/// ObstacleState's default radius (0.25 m, the paper's). Checked as arrayToPoints; a radius must
/// be > 0.
std::vector<ObstacleState> arrayToObstacles(const py::handle& obj, const std::string& what);

/// (M, 5) float64: x, y, vx, vy, radius of each obstacle, and an (M,) bool of which are present.
py::array_t<double> obstaclesToArray(const std::vector<ObstacleState>& obstacles);

/// A finite float from a Python number (not a bool), or std::invalid_argument naming `what`.
double toFiniteDouble(const py::handle& obj, const std::string& what);

/// A point from (x, y) [m], finite.
Vec2 toPoint(const py::handle& obj, const std::string& what);

/// A pose from (x, y, yaw) or an object with x, y, yaw attributes.
Pose2 toPose(const py::handle& obj, const std::string& what);

}  // namespace ofnav::python
