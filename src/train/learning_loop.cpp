#include "ofnav/train/learning_loop.hpp"

#include <algorithm>
#include <stdexcept>

#include "ofnav/common/validation.hpp"
#include "ofnav/planning/planner_factory.hpp"

namespace ofnav::train {

LearningResult runLearningLoop(const std::vector<const Scenario*>& scenarios,
                               const LearningConfig& config,
                               const std::function<void(const LearningEpisode&)>& progress) {
  config.validate();
  if (scenarios.empty()) throw std::invalid_argument("train: no training scenarios");
  LearningResult result;
  // What the model is trained on, recorded even if no retraining happens.
  result.model.feature_set = config.neural.features.set;
  result.model.training_seed = config.seed;
  std::vector<TrainingSample> dataset;
  std::shared_ptr<const ResidualMlp> policy;
  std::size_t successes = 0, collisions = 0;
  const std::uint64_t base = config.seed ^ kTrainingSeedDomain;
  for (int e = 0; e < config.episodes; ++e) {
    const Scenario& scenario = *scenarios[static_cast<std::size_t>(e) % scenarios.size()];
    LearningEpisode rec;
    rec.episode = e + 1;
    rec.scenario = scenario.spec().name;
    rec.run_seed = runSeed(base, static_cast<std::uint64_t>(e));
    InstanceResult drawn = scenario.instantiate(rec.run_seed);
    if (!drawn.ok()) {
      throw std::runtime_error("train: scenario '" + rec.scenario + "', run seed " +
                               std::to_string(rec.run_seed) + ": " + drawn.detail);
    }
    EpisodeInstance& inst = drawn.instance;
    inst.config.max_steps = std::min(inst.config.max_steps, config.max_steps);
    const Driver driver = e == 0 ? Driver::Expert : Driver::Policy;
    rec.driver = driver == Driver::Expert ? "expert" : "policy";
    ExpertParams expert = config.expert;
    expert.delta_omega_max = inst.config.limits.omega_max;
    const std::size_t before = dataset.size();
    LabellingController controller(scenario.map().distanceField(), inst.config.limits,
                                   inst.config.robot_radius_m, inst.config.dt,
                                   scenario.spec().controller.ofmpc, config.neural, expert,
                                   config.weights, driver, policy, dataset);
    auto planner = makePlanner(config.planner, scenario.map(), scenario.plannerSettings());
    // A scenario with the recovery on (sim/recovery.hpp) replans with the same planner.
    const EpisodeResult ep =
        runEpisode(scenario.map(), *planner, controller, inst.obstacles, inst.config, false,
                   plannerOnMap(config.planner, scenario.plannerSettings()));
    rec.outcome = ep.metrics.outcome;
    rec.steps = ep.metrics.steps;
    rec.samples = dataset.size() - before;
    rec.dataset_size = dataset.size();
    successes += rec.outcome == EpisodeOutcome::Success;
    collisions += rec.outcome == EpisodeOutcome::CollisionStatic ||
                  rec.outcome == EpisodeOutcome::CollisionDynamic;
    rec.cumulative_success_rate = static_cast<double>(successes) / (e + 1);
    rec.cumulative_collision_rate = static_cast<double>(collisions) / (e + 1);
    rec.shield_intervention_rate =
        ep.metrics.shield_checks > 0
            ? static_cast<double>(ep.metrics.shield_interventions) / ep.metrics.shield_checks
            : 0.0;

    // Retrain on the aggregated dataset (warm start after the first episode).
    if (dataset.size() >= 2) {
      TrainerOptions t = config.trainer;
      t.seed = config.seed + static_cast<std::uint64_t>(e);
      result.model.delta_omega_max = expert.delta_omega_max;
      result.last_training = trainResidualMlp(dataset, t, e == 0, result.model);
      rec.train_loss = result.last_training.back().train;
      rec.validation_loss = result.last_training.back().validation;
      result.model.training_seed = config.seed;  // the trainer wrote its per-episode seed
      policy = std::make_shared<const ResidualMlp>(result.model);
    }
    result.episodes.push_back(rec);
    if (progress) progress(rec);
  }
  return result;
}

}  // namespace ofnav::train
