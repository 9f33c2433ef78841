// Local control: every registered controller by name, the Controller base class a Python
// subclass derives from, and register_controller(), which puts a Python controller into the
// C++ factory so that the episode runner and the evaluation harness run it like any other.
#include <memory>
#include <mutex>

#include "bindings.hpp"
#include "ofnav/control/controller_factory.hpp"
#include "ofnav/io/model_file.hpp"
#include "ofnav/planning/planning_map.hpp"
#include "params.hpp"

namespace ofnav::python {

namespace {

/// Pose, previous command and obstacles as the Python compute() receives them.
py::tuple inputArgs(const ControlInput& input) {
  std::vector<ObstacleState> obstacles(input.obstacles.begin(), input.obstacles.end());
  return py::make_tuple(input.pose, py::make_tuple(input.previous.v, input.previous.omega),
                        obstaclesToArray(obstacles), input.step);
}

ControlStatus statusFrom(const py::handle& obj) {
  if (py::isinstance<ControlStatus>(obj)) return py::cast<ControlStatus>(obj);
  throw std::invalid_argument("Controller.compute: a status must be a ControlStatus, got " +
                              shown(obj));
}

/// A Python compute()'s return value: a ControlResult, (v, omega) or (v, omega, status).
ControlResult resultFrom(const py::handle& obj) {
  if (py::isinstance<ControlResult>(obj)) {
    ControlResult r = py::cast<ControlResult>(obj);
    r.diagnostics = {};
    return r;
  }
  const bool sequence = !py::isinstance<py::str>(obj) && py::hasattr(obj, "__len__");
  const std::size_t n = sequence ? py::len(obj) : 0;
  if (n != 2 && n != 3) {
    throw std::invalid_argument(
        "Controller.compute: expected a ControlResult, (v, omega) or (v, omega, status), got " +
        shown(obj));
  }
  py::sequence s = py::reinterpret_borrow<py::sequence>(obj);
  ControlResult r;
  r.command.v = toFiniteDouble(s[0], "Controller.compute: v");
  r.command.omega = toFiniteDouble(s[1], "Controller.compute: omega");
  if (n == 3) r.status = statusFrom(s[2]);
  return r;
}

/// The trampoline of a Python subclass of Controller: reset() and compute() are the Python
/// methods of those names.
class PyController : public Controller {
 public:
  explicit PyController(std::string name) : name_(std::move(name)) {}
  std::string_view name() const override { return name_; }

 protected:
  void doReset(const ReferencePath& path) override {
    py::gil_scoped_acquire gil;
    py::function f = py::get_override(static_cast<const Controller*>(this), "reset");
    if (!f) throw std::runtime_error("Controller '" + name_ + "' does not define reset(path)");
    f(path);
  }
  ControlResult doCompute(const ControlInput& input) override {
    py::gil_scoped_acquire gil;
    py::function f = py::get_override(static_cast<const Controller*>(this), "compute");
    if (!f) {
      throw std::runtime_error("Controller '" + name_ +
                               "' does not define compute(pose, previous, obstacles, step)");
    }
    return resultFrom(f(*inputArgs(input)));
  }

 private:
  std::string name_;
};

/// What the C++ factory builds for a registered Python controller: it holds the Python object,
/// calls it with the GIL held, and applies the robot's limits (eq. 8) to its command, so that
/// a Python controller cannot drive the simulated robot beyond them.
class PythonBackedController final : public Controller {
 public:
  PythonBackedController(std::string name, py::object object, std::shared_ptr<Controller> target,
                         UnicycleLimits limits, double dt)
      : name_(std::move(name)),
        object_(std::move(object)),
        target_(std::move(target)),
        limits_(limits),
        dt_(dt) {}
  ~PythonBackedController() override {
    py::gil_scoped_acquire gil;
    target_.reset();
    object_ = py::object();
  }
  std::string_view name() const override { return name_; }

 private:
  void doReset(const ReferencePath& path) override {
    py::gil_scoped_acquire gil;
    target_->reset(path);
  }
  ControlResult doCompute(const ControlInput& input) override {
    ControlResult r;
    {
      py::gil_scoped_acquire gil;
      r = target_->compute(input);
    }
    r.command = applyLimits(r.command, input.previous, limits_, dt_);
    r.diagnostics = {};
    return r;
  }

  std::string name_;
  py::object object_;
  std::shared_ptr<Controller> target_;
  UnicycleLimits limits_;
  double dt_;
};

/// A distance field the caller keeps alive: a PlanningMap's, or a standalone one.
const DistanceField& fieldOf(const py::handle& map) {
  if (py::isinstance<PlanningMap>(map)) return py::cast<const PlanningMap&>(map).distanceField();
  if (py::isinstance<DistanceField>(map)) return py::cast<const DistanceField&>(map);
  throw std::invalid_argument(
      "make_controller: map must be a PlanningMap or a DistanceField, got " + shown(map));
}

/// The table of controller `name` inside ControllerSettings (its `controller.<name>` block).
struct GroupReader {
  std::string name;
  py::handle kwargs;
  bool found = false;
  template <class P>
  void group(const ParamInfo& info, P& nested) {
    if (info.name != name) return;
    found = true;
    readParams(kwargs, nested, name);
  }
};

py::dict contextDict(const ControllerContext& c) {
  py::dict d;
  d["field"] = py::cast(&c.field, py::return_value_policy::reference);
  d["limits"] = writeParams(c.limits);
  d["robot_radius_m"] = c.robot_radius_m;
  d["dt"] = c.dt;
  d["seed"] = c.seed;
  d["goal_tolerance_m"] = c.goal_tolerance_m;
  return d;
}

/// ControllerContext's defaults (robot radius, dt, goal tolerance), for the keyword defaults.
const ControllerContext& defaultContext() {
  static const DistanceField empty;
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
  static const ControllerContext context{empty};  // every other member at its default
#pragma GCC diagnostic pop
  return context;
}

ReferencePath toReferencePath(const py::handle& obj) {
  if (py::isinstance<ReferencePath>(obj)) return py::cast<ReferencePath>(obj);
  return ReferencePath(arrayToPoints(obj, "path"));
}

}  // namespace

void bindControl(py::module_& m) {
  py::class_<DistanceField>(m, "DistanceField",
                            "Distances to the static obstacles of a map (map/distance_field.hpp).")
      .def_property_readonly("width", &DistanceField::width)
      .def_property_readonly("height", &DistanceField::height)
      .def_property_readonly("resolution", &DistanceField::resolution)
      .def(
          "obstacle_distance",
          [](const DistanceField& f, double x, double y) { return f.obstacleDistance(Vec2(x, y)); },
          py::arg("x"), py::arg("y"),
          "Exact distance [m] from a world point to the nearest blocked cell (0 inside one).")
      .def(
          "is_clear",
          [](const DistanceField& f, double x, double y, double radius) {
            return f.isClear(Vec2(x, y), radius);
          },
          py::arg("x"), py::arg("y"), py::arg("radius"),
          "True when a disc of that radius [m] at the point touches no obstacle.")
      .def("__repr__", [](const DistanceField& f) {
        return "DistanceField(" + std::to_string(f.width()) + "x" + std::to_string(f.height()) +
               " cells, resolution=" + std::string(py::str(py::float_(f.resolution()))) + ")";
      });

  py::enum_<ControlStatus>(m, "ControlStatus", "What a controller decided at one step.")
      .value("OK", ControlStatus::Ok)
      .value("BRAKING", ControlStatus::Braking)
      .value("NO_VALID_COMMAND", ControlStatus::NoValidCommand)
      .value("AT_GOAL", ControlStatus::AtGoal)
      .def_property_readonly("label", [](ControlStatus s) { return std::string(toString(s)); });

  py::class_<ControlResult>(m, "ControlResult", "One control step's command, status and values.")
      .def(py::init([](double v, double omega, ControlStatus status) {
             ControlResult r;
             r.command = {v, omega};
             r.status = status;
             return r;
           }),
           py::arg("v"), py::arg("omega"), py::arg("status") = ControlStatus::Ok)
      .def_property_readonly("v", [](const ControlResult& r) { return r.command.v; })
      .def_property_readonly("omega", [](const ControlResult& r) { return r.command.omega; })
      .def_property_readonly(
          "command",
          [](const ControlResult& r) { return py::make_tuple(r.command.v, r.command.omega); })
      .def_property_readonly("status", [](const ControlResult& r) { return r.status; })
      .def_property_readonly(
          "diagnostics",
          [](const ControlResult& r) {
            py::dict d;
            for (const Diagnostic& x : r.diagnostics) d[py::str(std::string(x.name))] = x.value;
            return d;
          },
          "The controller's own values of this step (d_min, alpha, ...), by name.")
      .def("__repr__", [](const ControlResult& r) {
        return "ControlResult(v=" + std::string(py::str(py::float_(r.command.v))) +
               ", omega=" + std::string(py::str(py::float_(r.command.omega))) +
               ", status=" + std::string(toString(r.status)) + ")";
      });

  py::class_<ReferencePath>(m, "ReferencePath", "The polyline a controller tracks.")
      .def(py::init([](const py::object& points) { return toReferencePath(points); }),
           py::arg("points"))
      .def_property_readonly("points",
                             [](const ReferencePath& p) { return pointsToArray(p.points()); })
      .def_property_readonly("length", &ReferencePath::length)
      .def(
          "project",
          [](const ReferencePath& p, double x, double y) {
            const auto proj = p.project(Vec2(x, y));
            return py::make_tuple(proj.s, py::make_tuple(proj.point.x(), proj.point.y()),
                                  proj.distance);
          },
          py::arg("x"), py::arg("y"), "(s, (x, y), distance) of the closest point of the path.")
      .def("__repr__", [](const ReferencePath& p) {
        return "ReferencePath(" + std::to_string(p.points().size()) + " points, length " +
               std::string(py::str(py::float_(p.length()))) + " m)";
      });

  py::class_<ResidualMlp, std::shared_ptr<ResidualMlp>>(
      m, "ResidualModel", "A Neural-OFMPC residual network (load_model).")
      .def_property_readonly("training_seed", [](const ResidualMlp& r) { return r.training_seed; })
      .def_property_readonly("commit", [](const ResidualMlp& r) { return r.commit; })
      .def_property_readonly("training_kernels",
                             [](const ResidualMlp& r) { return r.training_kernels; })
      .def_property_readonly("delta_omega_max",
                             [](const ResidualMlp& r) { return r.delta_omega_max; })
      .def("__repr__", [](const ResidualMlp& r) {
        return "ResidualModel(training_seed=" + std::to_string(r.training_seed) + ", commit='" +
               r.commit + "')";
      });
  m.def(
      "load_model",
      [](const py::object& path) {
        const std::string file =
            py::cast<std::string>(py::str(py::module_::import("os").attr("fspath")(path)));
        return std::make_shared<ResidualMlp>(io::loadResidualModel(file));
      },
      py::arg("path"), "Reads a Neural-OFMPC model file (.ofnn).");

  py::class_<Controller, PyController, std::shared_ptr<Controller>>(
      m, "Controller", py::dynamic_attr(),
      "A local controller. Built-in ones come from make_controller(); a subclass defines "
      "reset(self, path) and compute(self, pose, previous, obstacles, step), returning "
      "(v, omega), (v, omega, status) or a ControlResult, and calls "
      "super().__init__(name).")
      .def(py::init<std::string>(), py::arg("name"))
      .def_property_readonly("name", [](const Controller& c) { return std::string(c.name()); })
      .def(
          "reset",
          [](py::object self, const py::object& path) {
            py::cast<Controller&>(self).reset(toReferencePath(path));
            self.attr("_ofnav_has_path") = true;  // compute() before any reset() is refused
          },
          py::arg("path"),
          "Starts tracking a path: a ReferencePath or an (N, 2) array of points [m].")
      .def(
          "compute",
          [](py::object self, const py::object& pose, const py::object& previous,
             const py::object& obstacles, int step) {
            if (!py::hasattr(self, "_ofnav_has_path")) {
              throw std::runtime_error("Controller.compute: call reset(path) first");
            }
            Controller& c = py::cast<Controller&>(self);
            ControlInput input;
            input.pose = toPose(pose, "pose");
            const Vec2 prev = toPoint(previous, "previous");
            input.previous = {prev.x(), prev.y()};
            const std::vector<ObstacleState> obs = arrayToObstacles(obstacles, "obstacles");
            input.obstacles = obs;
            input.step = step;
            ControlResult r = c.compute(input);
            r.diagnostics = {};  // a view into the controller: copied below instead
            ControlResult full = r;
            return full;
          },
          py::arg("pose"), py::arg("previous") = py::make_tuple(0.0, 0.0),
          py::arg("obstacles") = py::none(), py::arg("step") = 0,
          "One control step: pose (x, y, yaw), the previous command (v, omega), the obstacles as "
          "an (M, 4) or (M, 5) array of x, y, vx, vy[, radius].")
      .def(
          "stats",
          [](const Controller& c) {
            const ControllerStats s = c.stats();
            py::dict steps, counters;
            for (std::size_t i = 0; i < kControlStatusCount; ++i) {
              steps[py::str(std::string(toString(static_cast<ControlStatus>(i))))] = s.steps[i];
            }
            for (const ControllerCounter& x : s.counters) {
              counters[py::str(std::string(x.name))] = x.value;
            }
            py::dict d;
            d["steps"] = steps;
            d["counters"] = counters;
            return d;
          },
          "Steps by status and the controller's own counters since reset().")
      .def("__repr__",
           [](const Controller& c) { return "Controller('" + std::string(c.name()) + "')"; });

  m.def("controller_names", &controllerNames, "Every registered controller, built-in first.");
  m.def(
      "make_controller",
      [](const std::string& name, const py::object& map, const py::object& limits,
         double robot_radius_m, double dt, std::uint64_t seed, double goal_tolerance_m,
         std::shared_ptr<ResidualMlp> model, const py::object& settings, py::kwargs params) {
        ControllerContext context{fieldOf(map), {}, robot_radius_m, dt, seed, goal_tolerance_m, {}};
        readParams(limits, context.limits, "limits");
        context.limits.validate();
        requireInRange(robot_radius_m, 1e-3, 100.0, "make_controller", "robot_radius_m");
        requireInRange(dt, 1e-4, 10.0, "make_controller", "dt");
        ControllerSettings s;
        readParams(settings, s, "settings");
        if (py::len(params) > 0) {
          GroupReader reader{name, params};
          s.describe(reader);
          if (!reader.found) {
            throw std::invalid_argument("make_controller: controller '" + name +
                                        "' has no parameter table, so it takes no keyword "
                                        "parameters");
          }
        }
        s.model = std::move(model);
        return std::shared_ptr<Controller>(makeController(name, context, s));
      },
      py::arg("name"), py::arg("map"), py::kw_only(), py::arg("limits") = py::none(),
      py::arg("robot_radius_m") = defaultContext().robot_radius_m,
      py::arg("dt") = defaultContext().dt, py::arg("seed") = 0,
      py::arg("goal_tolerance_m") = defaultContext().goal_tolerance_m, py::arg("model") = nullptr,
      py::arg("settings") = py::none(), py::keep_alive<0, 2>(),
      "Builds a controller by name for a robot on `map` (a PlanningMap or DistanceField). "
      "limits: a dict of the robot block's keys; settings: a dict of a scenario's controller "
      "block (one table per controller); the keyword parameters are the named controller's own "
      "table (controller_parameters(name)). Unknown keys raise ValueError.");
  m.def(
      "controller_parameters",
      [](const py::object& name) -> py::dict {
        const py::dict all = writeParams(ControllerSettings{});
        if (name.is_none()) return all;
        const std::string n = py::cast<std::string>(name);
        if (all.contains(n)) return py::reinterpret_borrow<py::dict>(all[py::str(n)]);
        for (const auto& known : controllerNames()) {
          if (known == n) return py::dict();  // a registered controller without a table
        }
        throw std::invalid_argument("unknown controller '" + n + "'");
      },
      py::arg("name") = py::none(),
      "The keys and defaults of one controller's table, or of every table (a scenario's "
      "controller block) when no name is given.");
  m.def(
      "register_controller",
      [](std::string name, py::function factory_function) {
        // The registry lives until the process exits, after the interpreter: it holds a
        // reference it never gives back, so no Python object is released without the GIL.
        PyObject* factory_ptr = factory_function.inc_ref().ptr();
        registerController(
            name,
            [name, factory_ptr](const ControllerContext& context,
                                const ControllerSettings&) -> std::unique_ptr<Controller> {
              py::gil_scoped_acquire gil;
              py::object object =
                  py::reinterpret_borrow<py::object>(factory_ptr)(contextDict(context));
              if (!py::isinstance<Controller>(object)) {
                throw std::invalid_argument("controller '" + name +
                                            "': the factory must return an ofnav.Controller, got " +
                                            shown(object));
              }
              auto target = py::cast<std::shared_ptr<Controller>>(object);
              return std::make_unique<PythonBackedController>(
                  name, std::move(object), std::move(target), context.limits, context.dt);
            });
      },
      py::arg("name"), py::arg("factory"),
      "Adds a controller to the factory: factory(context) returns a new Controller for one "
      "episode; context is a dict with field, limits, robot_radius_m, dt, seed and "
      "goal_tolerance_m. From then on 'PLANNER+name' runs in run_episode() and evaluate() "
      "(with the GIL held for each of its steps). Its commands are clamped to the robot's "
      "limits (eq. 8). Names cannot be registered twice.");
}

}  // namespace ofnav::python
