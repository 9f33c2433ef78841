// Scenarios, episodes and the evaluation harness: the same C++ calls `ofnav run` and
// `ofnav eval` make, so the same run seed gives the same episode.
#include <chrono>
#include <limits>
#include <future>
#include <memory>
#include <stop_token>
#include <thread>

#include "bindings.hpp"
#include "ofnav/eval/evaluation.hpp"
#include "ofnav/eval/report.hpp"
#include "ofnav/io/scenario_loader.hpp"
#include "params.hpp"

namespace ofnav::python {

namespace {

/// Runs `work(stop)` on a worker thread with the GIL released, checking for Python signals
/// every 50 ms on the calling thread: Ctrl-C requests a stop, waits for the work to unwind,
/// and raises KeyboardInterrupt. Exceptions of the work propagate.
template <class R>
R runInterruptible(const std::function<R(std::stop_token)>& work) {
  std::stop_source stop;
  std::packaged_task<R(std::stop_token)> task(work);
  std::future<R> result = task.get_future();
  std::thread worker(std::move(task), stop.get_token());
  bool interrupted = false;
  {
    py::gil_scoped_release release;
    while (result.wait_for(std::chrono::milliseconds(50)) != std::future_status::ready) {
      py::gil_scoped_acquire gil;
      if (PyErr_CheckSignals() != 0) {
        interrupted = true;
        stop.request_stop();
        py::gil_scoped_release again;
        result.wait();
        break;
      }
    }
  }
  worker.join();
  if (interrupted) {
    try {
      result.get();
    } catch (const Cancelled&) {
    } catch (...) {
    }
    throw py::error_already_set();  // the KeyboardInterrupt PyErr_CheckSignals set
  }
  return result.get();
}

py::dict metricsDict(const EpisodeMetrics& m) {
  py::dict d;
  d["outcome"] = m.outcome;
  d["plan_status"] = m.plan_status;
  d["steps"] = m.steps;
  d["sim_time_s"] = m.sim_time_s;
  d["planning_time_s"] = m.planning_time_s;
  d["controller_time_s"] = m.controller_time_s;
  d["mean_speed_mps"] = m.mean_speed_mps;
  d["path_length_m"] = m.path_length_m;
  d["tracking_error_m"] = m.tracking_error_m;
  d["min_separation_m"] = m.min_separation_m;
  d["min_static_clearance_m"] = m.min_static_clearance_m;
  d["replans"] = m.replans;
  d["collision_speed_mps"] = m.collision_speed_mps;
  d["shield_checks"] = m.shield_checks;
  d["shield_interventions"] = m.shield_interventions;
  d["shield_evasions"] = m.shield_evasions;
  py::dict steps, counters;
  for (std::size_t i = 0; i < kControlStatusCount; ++i) {
    steps[py::str(std::string(toString(static_cast<ControlStatus>(i))))] = m.controller.steps[i];
  }
  for (const ControllerCounter& c : m.controller.counters) {
    counters[py::str(std::string(c.name))] = c.value;
  }
  d["controller"] = py::dict(py::arg("steps") = steps, py::arg("counters") = counters);
  return d;
}

/// One episode's result: metrics, paths and the trace as arrays.
struct PyEpisode {
  std::string scenario;
  std::string config;
  std::uint64_t run_seed = 0;
  Pose2 start{};
  Vec2 goal{0.0, 0.0};
  EpisodeResult result;
};

/// The trace as arrays: t (K,), pose (K, 3), command (K, 2), status (K,) ControlStatus codes,
/// obstacles (K, M, 5) x, y, vx, vy, radius and present (K, M).
py::dict traceArrays(const EpisodeResult& r) {
  const std::size_t k = r.trace.size();
  const std::size_t m = k ? r.trace.front().obstacles.size() : 0;
  py::array_t<double> t(static_cast<py::ssize_t>(k));
  py::array_t<double> pose({static_cast<py::ssize_t>(k), py::ssize_t{3}});
  py::array_t<double> command({static_cast<py::ssize_t>(k), py::ssize_t{2}});
  py::array_t<std::uint8_t> status(static_cast<py::ssize_t>(k));
  py::array_t<double> obstacles(
      {static_cast<py::ssize_t>(k), static_cast<py::ssize_t>(m), py::ssize_t{5}});
  py::array_t<bool> present({static_cast<py::ssize_t>(k), static_cast<py::ssize_t>(m)});
  auto tv = t.mutable_unchecked<1>();
  auto pv = pose.mutable_unchecked<2>();
  auto cv = command.mutable_unchecked<2>();
  auto sv = status.mutable_unchecked<1>();
  auto ov = obstacles.mutable_unchecked<3>();
  auto prv = present.mutable_unchecked<2>();
  for (std::size_t i = 0; i < k; ++i) {
    const TraceStep& s = r.trace[i];
    tv(i) = s.t;
    pv(i, 0) = s.pose.x;
    pv(i, 1) = s.pose.y;
    pv(i, 2) = s.pose.yaw;
    cv(i, 0) = s.command.v;
    cv(i, 1) = s.command.omega;
    sv(i) = static_cast<std::uint8_t>(s.status);
    if (s.obstacles.size() != m) {
      throw std::runtime_error("trace: the obstacle count changed from " + std::to_string(m) +
                               " to " + std::to_string(s.obstacles.size()) + " at step " +
                               std::to_string(i));
    }
    for (std::size_t j = 0; j < m; ++j) {
      const ObstacleState& o = s.obstacles[j];
      ov(i, j, 0) = o.position.x();
      ov(i, j, 1) = o.position.y();
      ov(i, j, 2) = o.velocity.x();
      ov(i, j, 3) = o.velocity.y();
      ov(i, j, 4) = o.radius;
      prv(i, j) = o.present;
    }
  }
  // The controller's own values a step, by name (its fixed order; NaN where a step has none).
  py::dict diagnostics;
  std::vector<std::string> names;
  for (const TraceStep& s : r.trace) {
    if (s.diagnostics.empty()) continue;
    for (const Diagnostic& x : s.diagnostics) names.emplace_back(x.name);
    break;
  }
  for (std::size_t n = 0; n < names.size(); ++n) {
    py::array_t<double> values(static_cast<py::ssize_t>(k));
    for (std::size_t i = 0; i < k; ++i) {
      const auto& ds = r.trace[i].diagnostics;
      values.mutable_at(i) = n < ds.size() && ds[n].name == names[n]
                                 ? ds[n].value
                                 : std::numeric_limits<double>::quiet_NaN();
    }
    diagnostics[py::str(names[n])] = values;
  }
  py::dict d;
  d["diagnostics"] = diagnostics;
  d["t"] = t;
  d["pose"] = pose;
  d["command"] = command;
  d["status"] = status;
  d["obstacles"] = obstacles;
  d["present"] = present;
  return d;
}

/// An evaluation's records as columns named as runs.csv names them.
py::dict recordColumns(const eval::EvaluationResult& r) {
  const std::size_t n = r.records.size();
  auto ints = [n] { return py::array_t<std::int64_t>(static_cast<py::ssize_t>(n)); };
  auto floats = [n] { return py::array_t<double>(static_cast<py::ssize_t>(n)); };
  py::array_t<std::int64_t> run = ints(), steps = ints(), shield_checks = ints(),
                            shield_interventions = ints(), replans = ints(), config = ints();
  py::array_t<std::uint64_t> run_seed(static_cast<py::ssize_t>(n));
  py::array_t<double> sim_time = floats(), speed = floats(), length = floats(),
                      tracking = floats(), separation = floats(), clearance = floats(),
                      collision_speed = floats(), sx = floats(), sy = floats(), syaw = floats(),
                      gx = floats(), gy = floats(), planning_time = floats(),
                      controller_time = floats(), optimal_time = floats();
  py::list outcome, plan_status, config_name, planner, controller;
  for (std::size_t i = 0; i < n; ++i) {
    const eval::RunRecord& rec = r.records[i];
    const EpisodeMetrics& m = rec.metrics;
    const eval::RunConfig& c = r.configs.at(rec.config);
    run.mutable_at(i) = static_cast<std::int64_t>(rec.run);
    run_seed.mutable_at(i) = rec.run_seed;
    config.mutable_at(i) = static_cast<std::int64_t>(rec.config);
    config_name.append(c.name);
    planner.append(c.planner);
    controller.append(c.controller);
    outcome.append(std::string(toString(m.outcome)));
    plan_status.append(std::string(toString(m.plan_status)));
    steps.mutable_at(i) = m.steps;
    sim_time.mutable_at(i) = m.sim_time_s;
    speed.mutable_at(i) = m.mean_speed_mps;
    length.mutable_at(i) = m.path_length_m;
    tracking.mutable_at(i) = m.tracking_error_m;
    separation.mutable_at(i) = m.min_separation_m;
    clearance.mutable_at(i) = m.min_static_clearance_m;
    collision_speed.mutable_at(i) = m.collision_speed_mps;
    shield_checks.mutable_at(i) = static_cast<std::int64_t>(m.shield_checks);
    shield_interventions.mutable_at(i) = static_cast<std::int64_t>(m.shield_interventions);
    sx.mutable_at(i) = rec.start.x;
    sy.mutable_at(i) = rec.start.y;
    syaw.mutable_at(i) = rec.start.yaw;
    gx.mutable_at(i) = rec.goal.x();
    gy.mutable_at(i) = rec.goal.y();
    replans.mutable_at(i) = m.replans;
    planning_time.mutable_at(i) = m.planning_time_s;
    controller_time.mutable_at(i) = m.controller_time_s;
    optimal_time.mutable_at(i) = rec.optimal_time_s;
  }
  py::dict d;
  d["run"] = run;
  d["run_seed"] = run_seed;
  d["config"] = config_name;
  d["planner"] = planner;
  d["controller"] = controller;
  d["outcome"] = outcome;
  d["plan_status"] = plan_status;
  d["steps"] = steps;
  d["sim_time_s"] = sim_time;
  d["mean_speed_mps"] = speed;
  d["path_length_m"] = length;
  d["tracking_error_m"] = tracking;
  d["min_separation_m"] = separation;
  d["min_static_clearance_m"] = clearance;
  d["collision_speed_mps"] = collision_speed;
  d["shield_checks"] = shield_checks;
  d["shield_interventions"] = shield_interventions;
  d["start_x"] = sx;
  d["start_y"] = sy;
  d["start_yaw"] = syaw;
  d["goal_x"] = gx;
  d["goal_y"] = gy;
  d["replans"] = replans;
  d["config_index"] = config;
  d["planning_time_s"] = planning_time;
  d["controller_time_s"] = controller_time;
  if (r.barn_score) d["optimal_time_s"] = optimal_time;
  return d;
}

py::dict summaryDict(const eval::ConfigSummary& s) {
  py::dict d;
  d["config"] = s.config.name;
  d["planner"] = s.config.planner;
  d["controller"] = s.config.controller;
  d["runs"] = s.runs;
  d["successes"] = s.successes;
  d["success_rate"] = s.success_rate;
  d["success_ci95"] = py::make_tuple(s.success_ci95.first, s.success_ci95.second);
  d["collision_rate"] = s.collision_rate;
  d["collision_static_rate"] = s.collision_static_rate;
  d["collision_dynamic_rate"] = s.collision_dynamic_rate;
  d["passive_collision_rate"] = s.passive_collision_rate;
  d["timeout_rate"] = s.timeout_rate;
  d["planning_failure_rate"] = s.planning_failure_rate;
  d["mean_steps"] = s.mean_steps;
  d["mean_time_to_goal_s"] = s.mean_time_to_goal_s;
  d["mean_planning_time_s"] = s.mean_planning_time_s;
  d["mean_controller_time_s"] = s.mean_controller_time_s;
  d["step_time_us_p50"] = s.step_time_us_p50;
  d["step_time_us_p99"] = s.step_time_us_p99;
  d["step_time_us_max"] = s.step_time_us_max;
  d["mean_speed_mps"] = s.mean_speed_mps;
  d["mean_tracking_error_m"] = s.mean_tracking_error_m;
  d["min_separation_m"] = s.min_separation_m;
  d["shield_intervention_rate"] = s.shield_intervention_rate;
  d["mean_replans"] = s.mean_replans;
  const eval::FailureClasses& f = s.failures;
  py::dict failures;
  failures["planning_failed"] = f.planning_failed;
  failures["unavoidable"] = f.oracle_known ? py::object(py::int_(f.unavoidable)) : py::none();
  failures["hit_standing"] = f.hit_standing;
  failures["hit_moving"] = f.hit_moving;
  failures["static_collision"] = f.static_collision;
  failures["timeout"] = f.timeout;
  d["failures"] = failures;
  return d;
}

std::vector<eval::RunConfig> runConfigs(const py::object& configs) {
  if (py::isinstance<py::str>(configs)) return eval::parseRunConfigs(py::cast<std::string>(configs));
  std::string joined;
  for (auto c : configs) {
    if (!py::isinstance<py::str>(c)) {
      throw std::invalid_argument("configs: expected 'PLANNER+CONTROLLER' strings, got " +
                                  shown(c));
    }
    joined += (joined.empty() ? "" : ",") + py::cast<std::string>(c);
  }
  return eval::parseRunConfigs(joined);
}

}  // namespace

void bindScenarios(py::module_& m) {
  py::enum_<EpisodeOutcome>(m, "EpisodeOutcome", "How an episode ended.")
      .value("SUCCESS", EpisodeOutcome::Success)
      .value("COLLISION_STATIC", EpisodeOutcome::CollisionStatic)
      .value("COLLISION_DYNAMIC", EpisodeOutcome::CollisionDynamic)
      .value("TIMEOUT", EpisodeOutcome::Timeout)
      .value("PLANNING_FAILED", EpisodeOutcome::PlanningFailed)
      .def_property_readonly("label", [](EpisodeOutcome o) { return std::string(toString(o)); },
                             "The name the CLI prints ('success', 'timeout', ...).");

  py::class_<EpisodeInstance, std::shared_ptr<EpisodeInstance>>(
      m, "EpisodeInstance", "One episode drawn from a scenario (Scenario.instantiate).")
      .def_property_readonly("run_seed", [](const EpisodeInstance& e) { return e.run_seed; })
      .def_property_readonly("start", [](const EpisodeInstance& e) { return e.config.start; })
      .def_property_readonly("goal", [](const EpisodeInstance& e) {
        return py::make_tuple(e.config.goal.x(), e.config.goal.y());
      })
      .def_property_readonly(
          "obstacles",
          [](const EpisodeInstance& e) {
            std::vector<ObstacleState> states;
            for (const auto& o : e.obstacles) states.push_back(o->state());
            return obstaclesToArray(states);
          },
          "(M, 5) float64: x, y, vx, vy, radius of each obstacle at t = 0.")
      .def_property_readonly("dt", [](const EpisodeInstance& e) { return e.config.dt; })
      .def_property_readonly("max_steps", [](const EpisodeInstance& e) { return e.config.max_steps; })
      .def_property_readonly("robot_radius_m",
                             [](const EpisodeInstance& e) { return e.config.robot_radius_m; })
      .def_property_readonly("limits",
                             [](const EpisodeInstance& e) { return writeParams(e.config.limits); })
      .def("__repr__", [](const EpisodeInstance& e) {
        return "EpisodeInstance(run_seed=" + std::to_string(e.run_seed) + ", " +
               std::to_string(e.obstacles.size()) + " obstacles)";
      });

  py::class_<Scenario, std::shared_ptr<Scenario>>(m, "Scenario",
                                                  "A scenario file, loaded (load_scenario).")
      .def_property_readonly("name", [](const Scenario& s) { return s.spec().name; })
      .def_property_readonly("description", [](const Scenario& s) { return s.spec().description; })
      .def_property_readonly("map", [](const Scenario& s) { return &s.map(); },
                             py::return_value_policy::reference_internal)
      .def_property_readonly("dt", [](const Scenario& s) { return s.spec().dt; })
      .def_property_readonly("max_steps", [](const Scenario& s) { return s.spec().max_steps; })
      .def_property_readonly("goal_tolerance_m",
                             [](const Scenario& s) { return s.spec().goal_tolerance_m; })
      .def_property_readonly("robot_radius_m",
                             [](const Scenario& s) { return s.spec().robot_radius_m; })
      .def_property_readonly("limits", [](const Scenario& s) { return writeParams(s.spec().limits); })
      .def_property_readonly(
          "controller_settings", [](const Scenario& s) { return writeParams(s.spec().controller); },
          "The scenario's controller block, resolved: every controller's table.")
      .def_property_readonly(
          "robot_independent_traffic",
          [](const Scenario& s) { return eval::robotIndependentTraffic(s); },
          "True when no obstacle reacts to the robot (the oracle needs that).")
      .def(
          "instantiate",
          [](const Scenario& s, std::uint64_t run_seed) {
            InstanceResult r = s.instantiate(run_seed);
            if (!r.ok()) {
              throw std::runtime_error("scenario '" + s.spec().name + "', run seed " +
                                       std::to_string(run_seed) + ": " +
                                       std::string(toString(r.status)) + ": " + r.detail);
            }
            return std::make_shared<EpisodeInstance>(std::move(r.instance));
          },
          py::arg("run_seed"), py::keep_alive<0, 1>(),
          "The episode of a run seed: start, goal and obstacles, the same for every "
          "configuration. Raises RuntimeError when the scenario cannot draw one.")
      .def("__repr__", [](const Scenario& s) {
        return "Scenario('" + s.spec().name + "', " + std::to_string(s.spec().obstacles.size()) +
               " obstacle groups)";
      });

  m.def(
      "load_scenario",
      [](const py::object& path) {
        const std::string file = py::cast<std::string>(py::str(py::module_::import("os").attr("fspath")(path)));
        py::gil_scoped_release release;
        return std::make_shared<Scenario>(io::loadScenario(file));
      },
      py::arg("path"), "Reads and validates a scenario file (docs/scenarios.md).");
  m.def("run_seed", &runSeed, py::arg("seed"), py::arg("index"),
        "The run seed of run `index` of an evaluation with base seed `seed`.");

  py::class_<PyEpisode>(m, "EpisodeResult", "One episode: its metrics, paths and trace.")
      .def_property_readonly("scenario", [](const PyEpisode& e) { return e.scenario; })
      .def_property_readonly("config", [](const PyEpisode& e) { return e.config; })
      .def_property_readonly("run_seed", [](const PyEpisode& e) { return e.run_seed; })
      .def_property_readonly("outcome", [](const PyEpisode& e) { return e.result.metrics.outcome; })
      .def_property_readonly("steps", [](const PyEpisode& e) { return e.result.metrics.steps; })
      .def_property_readonly("start", [](const PyEpisode& e) { return e.start; })
      .def_property_readonly("goal",
                             [](const PyEpisode& e) { return py::make_tuple(e.goal.x(), e.goal.y()); })
      .def_property_readonly(
          "metrics", [](const PyEpisode& e) { return metricsDict(e.result.metrics); },
          "What `ofnav run --json` prints, with outcome and plan_status as enums.")
      .def_property_readonly(
          "reference", [](const PyEpisode& e) { return pointsToArray(e.result.reference.waypoints); },
          "(N, 2): the planned path's waypoints.")
      .def_property_readonly(
          "reference_dense", [](const PyEpisode& e) { return pointsToArray(e.result.reference.dense); })
      .def_property_readonly(
          "replans",
          [](const PyEpisode& e) {
            py::list l;
            for (const ReplannedPath& p : e.result.replanned) {
              l.append(py::make_tuple(p.t, pointsToArray(p.path.waypoints)));
            }
            return l;
          },
          "The recovery's paths as (t, (N, 2) waypoints).")
      .def_property_readonly(
          "trace", [](const PyEpisode& e) { return traceArrays(e.result); },
          "Per step: t (K,), pose (K, 3), command (K, 2), status (K,) ControlStatus values, "
          "obstacles (K, M, 5) x, y, vx, vy, radius (true states), present (K, M), and "
          "diagnostics, the controller's own values by name ({name: (K,)}). Empty when run "
          "with trace=False.")
      .def_property_readonly("final_pose", [](const PyEpisode& e) { return e.result.final_pose; })
      .def_property_readonly("collided_obstacle",
                             [](const PyEpisode& e) { return e.result.collided_obstacle; })
      .def("__repr__", [](const PyEpisode& e) {
        return "EpisodeResult(config='" + e.config + "', run_seed=" + std::to_string(e.run_seed) +
               ", outcome=" + std::string(toString(e.result.metrics.outcome)) +
               ", steps=" + std::to_string(e.result.metrics.steps) + ")";
      });

  m.def(
      "_run_episode",
      [](std::shared_ptr<Scenario> scenario, std::uint64_t run_seed, const std::string& config,
         std::shared_ptr<ResidualMlp> model, bool trace) {
        const eval::RunConfig rc = eval::parseRunConfig(config);
        std::shared_ptr<const ResidualMlp> shared = model;
        PyEpisode out;
        out.scenario = scenario->spec().name;
        out.config = rc.name;
        out.run_seed = run_seed;
        out.result = runInterruptible<EpisodeResult>([&](std::stop_token stop) {
          return eval::runScenarioEpisode(*scenario, rc, run_seed, trace, shared, stop);
        });
        const InstanceResult drawn = scenario->instantiate(run_seed);
        out.start = drawn.instance.config.start;
        out.goal = drawn.instance.config.goal;
        return out;
      },
      py::arg("scenario"), py::arg("run_seed"), py::arg("config"), py::arg("model"),
      py::arg("trace"));

  py::class_<eval::EvaluationResult, std::shared_ptr<eval::EvaluationResult>>(
      m, "EvaluationResult", "Paired seeded runs of several configurations (evaluate).")
      .def_property_readonly("scenario", [](const eval::EvaluationResult& r) { return r.scenario; })
      .def_property_readonly("runs", [](const eval::EvaluationResult& r) { return r.runs; })
      .def_property_readonly("seed", [](const eval::EvaluationResult& r) { return r.seed; })
      .def_property_readonly("configs",
                             [](const eval::EvaluationResult& r) {
                               py::list l;
                               for (const auto& c : r.configs) l.append(c.name);
                               return l;
                             })
      .def_property_readonly("wall_time_s",
                             [](const eval::EvaluationResult& r) { return r.wall_time_s; })
      .def_property_readonly(
          "summaries",
          [](const eval::EvaluationResult& r) {
            py::list l;
            for (const auto& s : r.summaries) l.append(summaryDict(s));
            return l;
          },
          "One dict per configuration: summary.json's numbers and the failure classes.")
      .def(
          "columns", &recordColumns,
          "The records as columns, named as runs.csv names them (plus config_index and the "
          "timings): NumPy arrays for numbers, lists for text.")
      .def("runs_csv", [](const eval::EvaluationResult& r) { return eval::runsCsv(r); },
           "runs.csv as `ofnav eval --out` writes it.")
      .def("timings_csv", [](const eval::EvaluationResult& r) { return eval::timingsCsv(r); })
      .def("table_markdown", [](const eval::EvaluationResult& r) { return eval::tableMarkdown(r); },
           "The Table I analogue `ofnav eval` prints.")
      .def("summary_json", [](const eval::EvaluationResult& r) { return eval::summaryJson(r); })
      .def("__repr__", [](const eval::EvaluationResult& r) {
        return "EvaluationResult('" + r.scenario + "', " + std::to_string(r.runs) + " runs x " +
               std::to_string(r.configs.size()) + " configs)";
      });

  m.def(
      "_evaluate",
      [](std::shared_ptr<Scenario> scenario, const py::object& configs, std::size_t runs,
         std::uint64_t seed, int threads, std::shared_ptr<ResidualMlp> model, bool barn_score) {
        const std::vector<eval::RunConfig> rc = runConfigs(configs);
        if (runs == 0) throw std::invalid_argument("evaluate: runs must be at least 1, got 0");
        if (threads < 0 || threads > 1024) {
          throw std::invalid_argument("evaluate: threads must be in [0, 1024], got " +
                                      std::to_string(threads));
        }
        eval::EvaluationOptions options;
        options.runs = runs;
        options.seed = seed;
        options.threads = threads;
        options.model = model;
        options.barn_score = barn_score;
        return std::make_shared<eval::EvaluationResult>(
            runInterruptible<eval::EvaluationResult>([&](std::stop_token stop) {
              eval::EvaluationOptions o = options;
              o.stop = stop;
              return eval::evaluate(*scenario, rc, o);
            }));
      },
      py::arg("scenario"), py::arg("configs"), py::arg("runs"), py::arg("seed"),
      py::arg("threads"), py::arg("model"), py::arg("barn_score"));
  m.def(
      "_needs_model", [](const py::object& configs) { return eval::needsModel(runConfigs(configs)); },
      py::arg("configs"));
}

}  // namespace ofnav::python
