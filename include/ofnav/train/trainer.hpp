// Training the Neural-OFMPC residual network with libtorch (paper §VI-B): a weighted Huber loss
// (eq. 17), Adam, mini-batches and an 80/20 train/validation split.
//
// This header does not include torch: only src/train/torch_trainer.cpp does, so one translation
// unit pays libtorch's compile time, and nothing in ofnav::core links it. The trained weights
// come back as a ResidualMlp, which the core evaluates with Eigen.
#pragma once

#include <cstdint>
#include <vector>

#include "ofnav/learning/dataset.hpp"
#include "ofnav/learning/learning_config.hpp"

namespace ofnav::train {

using ofnav::TrainerOptions;

struct EpochLoss {
  double train = 0.0;       ///< weighted Huber loss on the training split, after the epoch
  double validation = 0.0;  ///< the same on the validation split
};

/// Trains `model` on `data`. With `initialise`, the weights start from libtorch's default
/// initialisation under `seed` and the input standardisation is computed from the training
/// split (a feature with a standard deviation below 1e-3 keeps scale 1); otherwise training
/// continues from `model`'s weights and standardisation (the DAgger retrain). Deterministic
/// for a fixed seed (one thread). Returns the loss after each epoch.
std::vector<EpochLoss> trainResidualMlp(const std::vector<TrainingSample>& data,
                                        const TrainerOptions& options, bool initialise,
                                        ResidualMlp& model);

/// The weighted Huber loss of `model` on `data` (eq. 17), as the trainer computes it.
double weightedHuberLoss(const std::vector<TrainingSample>& data, const ResidualMlp& model,
                         double huber_delta);

/// libtorch's forward pass of `model` (for checking the Eigen inference against it).
Eigen::Vector2f torchForward(const ResidualMlp& model, const FeatureVector& features);

/// A `torch::pickle_save` state dict of the equivalent nn.Sequential(Linear(15, 64), ReLU,
/// Linear(64, 64), ReLU, Linear(64, 32), ReLU, Linear(32, 2), Tanh): keys "0.weight", "0.bias",
/// "2.weight", ... "6.bias", plus "feature_mean" and "feature_std". Python's torch.load reads it.
std::vector<char> torchStateDict(const ResidualMlp& model);

}  // namespace ofnav::train
