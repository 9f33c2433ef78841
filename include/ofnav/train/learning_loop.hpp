// The iterative learning loop of Neural-OFMPC (paper §VI-B, Fig. 3), in the style of DAgger:
// in each learning episode a driver runs one episode of a training scenario while the hybrid
// expert labels every visited state; the samples join the dataset, and the network is
// retrained on all of it. The first episode is driven by the expert, the later ones by the
// current shielded policy.
//
// Training seeds never meet evaluation seeds: episode i uses the run seed
// runSeed(seed ^ kTrainingSeedDomain, i) of training scenarios (scenarios/train/), while
// evaluations use runSeed(seed, i) of the evaluation scenarios.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "ofnav/learning/dataset.hpp"
#include "ofnav/learning/learning_config.hpp"
#include "ofnav/scenario/scenario.hpp"
#include "ofnav/train/trainer.hpp"

namespace ofnav::train {

using ofnav::LearningConfig;

/// XORed into the training seed: "TRAINSED" in ASCII.
constexpr std::uint64_t kTrainingSeedDomain = 0x5452'4149'4e53'4544ULL;

/// One learning episode: what happened, and the state of the learning after it.
struct LearningEpisode {
  int episode = 0;  ///< 1-based
  std::string scenario;
  std::uint64_t run_seed = 0;
  std::string driver;  ///< "expert" or "policy"
  EpisodeOutcome outcome = EpisodeOutcome::Timeout;
  int steps = 0;
  std::size_t samples = 0;                 ///< added by this episode
  std::size_t dataset_size = 0;            ///< after it
  double cumulative_success_rate = 0.0;    ///< over episodes 1..this one
  double cumulative_collision_rate = 0.0;  ///< idem
  double shield_intervention_rate = 0.0;   ///< this episode (0 for the expert driver)
  double train_loss = 0.0;                 ///< after retraining
  double validation_loss = 0.0;            ///< after retraining
};

struct LearningResult {
  ResidualMlp model;
  std::vector<LearningEpisode> episodes;
  std::vector<EpochLoss> last_training;  ///< per-epoch losses of the final retrain
};

/// Runs the loop over `scenarios` (episode i uses scenarios[i % size]). `progress` (optional) is
/// called after each learning episode. Throws std::invalid_argument for an empty scenario list
/// or an invalid config, std::runtime_error if a scenario cannot produce an episode.
LearningResult runLearningLoop(const std::vector<const Scenario*>& scenarios,
                               const LearningConfig& config,
                               const std::function<void(const LearningEpisode&)>& progress = {});

}  // namespace ofnav::train
