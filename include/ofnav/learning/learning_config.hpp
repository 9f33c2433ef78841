// The parameters of Neural-OFMPC training (paper §VI): the learning loop, the expert, the
// sample weights and the optimiser. Plain validated structs in the core, so configuration files
// can be read without libtorch; the training itself is in ofnav::train.
#pragma once

#include <cstdint>
#include <string>

#include "ofnav/common/limits.hpp"
#include "ofnav/control/neural_ofmpc.hpp"
#include "ofnav/learning/dataset.hpp"
#include "ofnav/learning/hybrid_expert.hpp"

namespace ofnav {

struct TrainerOptions {
  int epochs = 20;                   ///< paper §VI-B
  int batch_size = 64;               ///< paper §VI-B
  double learning_rate = 1e-3;       ///< Adam (paper §VI-B)
  double validation_fraction = 0.2;  ///< 80/20 split (paper §VI-B)
  double huber_delta = 0.2;          ///< eq. (17); the targets lie in [-1, 1]
  /// Weight initialisation and shuffling; the learning loop sets it per episode from the
  /// configuration's seed, so it is not in the table.
  std::uint64_t seed = 1;

  /// The table of a training configuration's `trainer` block.
  template <class V>
  void describe(V& v) {
    v.integer({"epochs", "", 1, 100000, "passes over the dataset per retraining"}, epochs);
    v.integer({"batch_size", "", 1, 1 << 20, "samples per Adam step"}, batch_size);
    v.number({"learning_rate", "", 1e-8, 10.0, "Adam's step size"}, learning_rate);
    v.number({"validation_fraction", "", 0.0, 0.9, "share of the dataset held out"},
             validation_fraction);
    v.number({"huber_delta", "", 1e-6, 100.0, "Huber loss threshold (eq. 17)"}, huber_delta);
  }
  /// Throws std::invalid_argument naming the field, the value and the allowed range.
  void validate() const;
};

/// The learning loop (train/learning_loop.hpp).
struct LearningConfig {
  int episodes = 50;  ///< paper §VI-B
  std::uint64_t seed = 1;
  std::string planner = "improved-astar";
  /// Step limit of a learning episode (the scenarios' own limit applies if lower): a policy that
  /// stalls early in training would otherwise fill the dataset with 12,000 near-identical
  /// states and the 5-minute budget with their retraining.
  int max_steps = 3000;
  ExpertParams expert{};
  SampleWeights weights{};
  TrainerOptions trainer{};
  NeuralOfmpcParams neural{};

  /// The planners a learning episode may plan with.
  static inline const ParamChoice<std::string> kPlanners[] = {
      {"astar", "astar"}, {"sdm-astar", "sdm-astar"}, {"improved-astar", "improved-astar"}};

  /// The table of a training configuration (its `scenarios` list is the file's, not here).
  template <class V>
  void describe(V& v) {
    v.integer({"episodes", "", 1.0, 100000.0, "learning episodes (paper: 50)"}, episodes);
    v.integer({"max_steps", "steps", 1.0, kMaxEpisodeSteps,
               "step limit of a learning episode (the scenario's own applies if lower)"},
              max_steps);
    v.seed({"seed", "", 0, 0, "seeds the episodes, the expert and the trainer"}, seed);
    v.choice({"planner", "", 0, 0, "the global planner of the learning episodes"}, planner,
             std::span<const ParamChoice<std::string>>(kPlanners));
    v.group({"expert", "", 0, 0, "the hybrid expert (below)"}, expert);
    v.group({"weights", "", 0, 0, "the sample weights (below)"}, weights);
    v.group({"trainer", "", 0, 0, "the optimiser (below)"}, trainer);
    v.group({"neural", "", 0, 0, "the controller's table, as controller.neural-ofmpc"}, neural);
  }

  void validate() const;
};

}  // namespace ofnav
