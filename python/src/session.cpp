// The stepping episode behind ofnav.NavEnv: the scenario's episode of one run seed, advanced by
// the caller's commands through the same EpisodeStepper runEpisode() uses, so a step of the
// environment is a step of `ofnav run`. An OFMPC instance runs beside it on every step, for the
// 15 policy features (control/features.hpp) and the base command of residual actions.
#include <algorithm>
#include <memory>
#include <optional>

#include "bindings.hpp"
#include "ofnav/control/features.hpp"
#include "ofnav/control/ofmpc.hpp"
#include "ofnav/eval/evaluation.hpp"
#include "ofnav/sim/episode.hpp"
#include "params.hpp"

namespace ofnav::python {

namespace {

class EpisodeSession {
 public:
  EpisodeSession(std::shared_ptr<const Scenario> scenario, std::uint64_t run_seed,
                 const std::string& planner)
      : scenario_(std::move(scenario)), run_seed_(run_seed) {
    InstanceResult drawn = scenario_->instantiate(run_seed);
    if (!drawn.ok()) {
      throw std::runtime_error("scenario '" + scenario_->spec().name + "', run seed " +
                               std::to_string(run_seed) + ": " +
                               std::string(toString(drawn.status)) + ": " + drawn.detail);
    }
    instance_ = std::move(drawn.instance);
    const EpisodeConfig& c = instance_.config;
    planner_ = makePlanner(planner, scenario_->map(), scenario_->plannerSettings());
    const ControllerSettings& settings = scenario_->spec().controller;
    base_ = std::make_unique<Ofmpc>(scenario_->map().distanceField(), c.limits, c.robot_radius_m,
                                    c.dt, settings.ofmpc);
    FeatureOptions features = settings.neural.features;
    features.validate();
    features_ = FeatureContext{c.limits, settings.ofmpc, c.robot_radius_m, c.dt, features};
    stepper_.emplace(scenario_->map(), *planner_, *base_, instance_.obstacles, instance_.config,
                     false, plannerOnMap(planner, scenario_->plannerSettings()));
    if (stepper_->running()) progress_.update(stepper_->reference(), position());
  }

  bool running() const { return stepper_->running(); }
  bool planned() const { return stepper_->metrics().plan_status == PlanStatus::Success; }

  /// The observation of the current step (computed once per step).
  py::dict observe() {
    requireRunning("observe");
    compute();
    py::dict d;
    py::array_t<float> f(kFeatureCount);
    for (int i = 0; i < kFeatureCount; ++i) f.mutable_at(i) = features_vector_(i);
    d["features"] = f;
    const ControlInput& in = stepper_->input();
    d["pose"] = py::make_tuple(in.pose.x, in.pose.y, in.pose.yaw);
    d["previous"] = py::make_tuple(in.previous.v, in.previous.omega);
    std::vector<ObstacleState> seen(in.obstacles.begin(), in.obstacles.end());
    d["obstacles"] = obstaclesToArray(seen);
    py::array_t<bool> present(static_cast<py::ssize_t>(seen.size()));
    for (std::size_t i = 0; i < seen.size(); ++i) present.mutable_at(i) = seen[i].present;
    d["present"] = present;
    d["base_command"] = py::make_tuple(base_result_.command.v, base_result_.command.omega);
    d["step"] = in.step;
    return d;
  }

  /// Applies (v, omega) within the robot's limits (eq. 8); returns the command applied.
  py::tuple stepCommand(double v, double omega) {
    requireRunning("step");
    compute();
    const UnicycleLimits& l = instance_.config.limits;
    const UnicycleCommand desired{std::clamp(v, l.v_min, l.v_max),
                                  std::clamp(omega, -l.omega_max, l.omega_max)};
    return apply(applyLimits(desired, stepper_->previous(), l, instance_.config.dt));
  }

  /// Applies the residual (beta_v, delta_omega) to OFMPC's command as Neural-OFMPC does
  /// (eq. 9-12, no shield): v = clamp(beta_v v_of), omega = clamp(omega_of + delta_omega),
  /// then the acceleration limits.
  py::tuple stepResidual(double beta_v, double delta_omega) {
    requireRunning("step");
    compute();
    const UnicycleLimits& l = instance_.config.limits;
    const UnicycleCommand u_of = base_result_.command;
    const UnicycleCommand desired{std::clamp(beta_v * u_of.v, l.v_min, l.v_max),
                                  std::clamp(u_of.omega + delta_omega, -l.omega_max, l.omega_max)};
    return apply(applyLimits(desired, stepper_->previous(), l, instance_.config.dt));
  }

  EpisodeOutcome outcome() const { return stepper_->metrics().outcome; }
  int steps() const { return stepper_->metrics().steps; }
  double progress() const { return progress_.s(); }
  double pathLength() const { return planned() ? stepper_->reference().length() : 0.0; }
  std::uint64_t runSeed() const { return run_seed_; }
  const EpisodeConfig& config() const { return instance_.config; }
  py::array_t<double> reference() const {
    return planned() ? pointsToArray(stepper_->reference().points()) : pointsToArray({});
  }

 private:
  Vec2 position() const { return {stepper_->pose().x, stepper_->pose().y}; }
  void requireRunning(const char* what) const {
    if (!stepper_->running()) {
      throw std::runtime_error(std::string(what) +
                               ": the episode has ended; call reset() for a new one");
    }
  }
  void compute() {
    if (computed_) return;
    const ControlInput& in = stepper_->input();
    base_result_ = base_->compute(in);
    features_vector_ = computeFeatures(base_->diagnostics(), in, stepper_->reference(), features_);
    computed_ = true;
  }
  py::tuple apply(const UnicycleCommand& u) {
    const std::size_t replans = stepper_->replans();
    stepper_->advance({u, ControlStatus::Ok, {}}, 0.0);
    computed_ = false;
    // A new reference (the recovery replanned): progress starts again along it.
    if (stepper_->replans() != replans) progress_.reset();
    progress_.update(stepper_->reference(), position());
    return py::make_tuple(u.v, u.omega);
  }

  std::shared_ptr<const Scenario> scenario_;
  std::uint64_t run_seed_;
  EpisodeInstance instance_;
  std::unique_ptr<GlobalPlanner> planner_;
  std::unique_ptr<Ofmpc> base_;
  FeatureContext features_;
  std::optional<EpisodeStepper> stepper_;
  ControlResult base_result_{};
  FeatureVector features_vector_ = FeatureVector::Zero();
  PathProgress progress_;
  bool computed_ = false;
};

}  // namespace

void bindSession(py::module_& m) {
  py::class_<EpisodeSession>(m, "_EpisodeSession")
      .def(py::init<std::shared_ptr<const Scenario>, std::uint64_t, const std::string&>(),
           py::arg("scenario"), py::arg("run_seed"), py::arg("planner"), py::keep_alive<1, 2>())
      .def_property_readonly("running", &EpisodeSession::running)
      .def_property_readonly("planned", &EpisodeSession::planned)
      .def_property_readonly("outcome", &EpisodeSession::outcome)
      .def_property_readonly("steps", &EpisodeSession::steps)
      .def_property_readonly("progress", &EpisodeSession::progress)
      .def_property_readonly("path_length", &EpisodeSession::pathLength)
      .def_property_readonly("run_seed", &EpisodeSession::runSeed)
      .def_property_readonly("reference", &EpisodeSession::reference)
      .def_property_readonly("max_steps", [](const EpisodeSession& s) { return s.config().max_steps; })
      .def_property_readonly("dt", [](const EpisodeSession& s) { return s.config().dt; })
      .def_property_readonly("goal", [](const EpisodeSession& s) {
        return py::make_tuple(s.config().goal.x(), s.config().goal.y());
      })
      .def_property_readonly("limits",
                             [](const EpisodeSession& s) { return writeParams(s.config().limits); })
      .def("observe", &EpisodeSession::observe)
      .def("step_command", &EpisodeSession::stepCommand, py::arg("v"), py::arg("omega"))
      .def("step_residual", &EpisodeSession::stepResidual, py::arg("beta_v"),
           py::arg("delta_omega"));
}

}  // namespace ofnav::python
