// Global planning: every registered planner by name, with typed results and NumPy paths.
#include <memory>

#include "bindings.hpp"
#include "ofnav/planning/path_metrics.hpp"
#include "ofnav/planning/planner_factory.hpp"
#include "ofnav/planning/planning_map.hpp"
#include "params.hpp"

namespace ofnav::python {

namespace {

/// A planner with the map it plans on (make_planner keeps the map's Python object alive).
struct PyPlanner {
  const PlanningMap* map = nullptr;
  std::unique_ptr<GlobalPlanner> planner;
};

/// The planner settings from keyword arguments; the key-turning-node robot radius is the map's
/// inflation radius (the robot's), as a scenario sets it from its robot.
PlannerSettings plannerSettings(const PlanningMap& map, py::handle kwargs) {
  PlannerSettings s;
  s.key_turning_nodes.robot_radius_m = map.options().inflation_radius_m;
  readParams(kwargs, s, "make_planner");
  s.validate();
  return s;
}

struct PyPlanResult {
  PlanResult result;
  PathMetrics metrics;
};

}  // namespace

void bindPlanning(py::module_& m) {
  py::enum_<PlanStatus>(m, "PlanStatus", "Why a plan succeeded or not (planning/planner.hpp).")
      .value("SUCCESS", PlanStatus::Success)
      .value("INVALID_REQUEST", PlanStatus::InvalidRequest)
      .value("START_OUT_OF_BOUNDS", PlanStatus::StartOutOfBounds)
      .value("GOAL_OUT_OF_BOUNDS", PlanStatus::GoalOutOfBounds)
      .value("START_OCCUPIED", PlanStatus::StartOccupied)
      .value("GOAL_OCCUPIED", PlanStatus::GoalOccupied)
      .value("NO_PATH", PlanStatus::NoPath)
      .value("ITERATION_LIMIT", PlanStatus::IterationLimit)
      .value("TIME_LIMIT", PlanStatus::TimeLimit)
      .def_property_readonly("label", [](PlanStatus s) { return std::string(toString(s)); },
                             "The name the CLI prints ('Success', 'NoPath', ...).");

  py::class_<PyPlanResult>(m, "PlanResult", "A plan's status, path and statistics.")
      .def_property_readonly("status", [](const PyPlanResult& r) { return r.result.status; })
      .def_property_readonly("ok", [](const PyPlanResult& r) { return r.result.ok(); })
      .def_property_readonly(
          "waypoints", [](const PyPlanResult& r) { return pointsToArray(r.result.path.waypoints); },
          "(N, 2) float64: the planner's vertices [m] (key waypoints for improved-astar).")
      .def_property_readonly(
          "dense", [](const PyPlanResult& r) { return pointsToArray(r.result.path.dense); },
          "(N, 2) float64: the waypoints resampled at dense_spacing_m [m].")
      .def_property_readonly(
          "cells",
          [](const PyPlanResult& r) {
            const auto& c = r.result.path.cells;
            py::array_t<int> a({static_cast<py::ssize_t>(c.size()), py::ssize_t{2}});
            auto v = a.mutable_unchecked<2>();
            for (std::size_t i = 0; i < c.size(); ++i) {
              v(i, 0) = c[i].col;
              v(i, 1) = c[i].row;
            }
            return a;
          },
          "(N, 2) int: the grid planners' 8-connected (col, row) path; empty for theta-star and "
          "rrt-star.")
      .def_property_readonly(
          "stats",
          [](const PyPlanResult& r) {
            py::dict d;
            d["expansions"] = r.result.stats.expansions;
            d["generated"] = r.result.stats.generated;
            d["time_s"] = r.result.stats.time_s;
            d["search_cost"] = r.result.stats.search_cost;
            return d;
          },
          "The search's statistics: expansions, generated, time_s, search_cost.")
      .def_property_readonly(
          "metrics",
          [](const PyPlanResult& r) {
            const PathMetrics& p = r.metrics;
            py::dict d;
            d["length_m"] = p.length_m;
            d["waypoints"] = p.waypoints;
            d["turns"] = p.turns;
            d["total_heading_change_rad"] = p.total_heading_change_rad;
            d["max_heading_change_rad"] = p.max_heading_change_rad;
            d["min_clearance_m"] = p.min_clearance_m;
            d["mean_clearance_m"] = p.mean_clearance_m;
            d["expansions"] = p.expansions;
            d["planning_time_s"] = p.planning_time_s;
            return d;
          },
          "The path-quality metrics `ofnav plan` prints (planning/path_metrics.hpp).")
      .def("__bool__", [](const PyPlanResult& r) { return r.result.ok(); })
      .def("__repr__", [](const PyPlanResult& r) {
        return "PlanResult(status=" + std::string(toString(r.result.status)) + ", waypoints=" +
               std::to_string(r.result.path.waypoints.size()) + ", length_m=" +
               std::string(py::str(py::float_(r.metrics.length_m))) + ")";
      });

  py::class_<PyPlanner>(m, "Planner", "A global planner on one map (make_planner).")
      .def_property_readonly("name",
                             [](const PyPlanner& p) { return std::string(p.planner->name()); })
      .def(
          "plan",
          [](PyPlanner& p, const py::object& start, const py::object& goal, double max_time_s,
             std::size_t max_expansions, std::uint64_t seed) {
            PlanRequest request;
            request.start = toPoint(start, "start");
            request.goal = toPoint(goal, "goal");
            request.limits.max_time_s = max_time_s;
            request.limits.max_expansions = max_expansions;
            validateTable(request.limits, "plan");
            request.seed = seed;
            PyPlanResult out;
            {
              py::gil_scoped_release release;
              out.result = p.planner->plan(request);
              out.metrics = computePathMetrics(out.result, p.map->distanceField());
            }
            return out;
          },
          py::arg("start"), py::arg("goal"), py::kw_only(),
          py::arg("max_time_s") = PlanLimits{}.max_time_s,
          py::arg("max_expansions") = PlanLimits{}.max_expansions, py::arg("seed") = 0,
          "Plans from start (x, y) to goal (x, y) [m]. A request the planner refuses "
          "(out of bounds, occupied) is a PlanResult with that status, not an exception. "
          "Releases the GIL.")
      .def("__repr__", [](const PyPlanner& p) {
        return "Planner('" + std::string(p.planner->name()) + "')";
      });

  m.def("planner_names", &plannerNames, "Every registered planner, built-in first.");
  m.def(
      "make_planner",
      [](const std::string& name, const PlanningMap& map, py::kwargs settings) {
        const PlannerSettings s = plannerSettings(map, settings);
        PyPlanner p;
        p.planner = makePlanner(name, map, s);
        p.map = &map;
        return p;
      },
      py::arg("name"), py::arg("map"), py::keep_alive<0, 2>(),
      "Builds a planner by name on a PlanningMap. The keyword arguments are a scenario's "
      "planner keys (planner_parameters()); unknown keys raise ValueError.");
  m.def(
      "planner_parameters", [] { return writeParams(PlannerSettings{}); },
      "The planners' keys and their defaults.");
}

}  // namespace ofnav::python
