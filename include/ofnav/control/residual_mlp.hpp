// The Neural-OFMPC residual network (paper eq. 9-12): 15 -> 64 -> ReLU -> 64 -> ReLU -> 32 ->
// ReLU -> 2 -> Tanh, evaluated with fixed-size Eigen matrices (no allocation, no libtorch).
//
// Outputs o in (-1, 1)^2 map to the residual command (eq. 10-11):
//   beta_v = 1 + o_1                  (so v = beta_v * v_of lies in (0, 2 v_of))
//   delta_omega = o_2 * delta_omega_max
// Inputs are standardised first: x' = (x - feature_mean) / feature_std (per feature, from the
// training data).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "ofnav/control/features.hpp"

namespace ofnav {

struct ResidualMlp {
  static constexpr int kInputs = kFeatureCount, kHidden1 = 64, kHidden2 = 64, kHidden3 = 32,
                       kOutputs = 2;

  Eigen::Matrix<float, kHidden1, kInputs> w1 = Eigen::Matrix<float, kHidden1, kInputs>::Zero();
  Eigen::Matrix<float, kHidden1, 1> b1 = Eigen::Matrix<float, kHidden1, 1>::Zero();
  Eigen::Matrix<float, kHidden2, kHidden1> w2 = Eigen::Matrix<float, kHidden2, kHidden1>::Zero();
  Eigen::Matrix<float, kHidden2, 1> b2 = Eigen::Matrix<float, kHidden2, 1>::Zero();
  Eigen::Matrix<float, kHidden3, kHidden2> w3 = Eigen::Matrix<float, kHidden3, kHidden2>::Zero();
  Eigen::Matrix<float, kHidden3, 1> b3 = Eigen::Matrix<float, kHidden3, 1>::Zero();
  Eigen::Matrix<float, kOutputs, kHidden3> w4 = Eigen::Matrix<float, kOutputs, kHidden3>::Zero();
  Eigen::Matrix<float, kOutputs, 1> b4 = Eigen::Matrix<float, kOutputs, 1>::Zero();

  FeatureVector feature_mean = FeatureVector::Zero();
  FeatureVector feature_std = FeatureVector::Ones();  ///< > 0
  double delta_omega_max = 0.3490658503988659;        ///< [rad/s], default omega_max
  FeatureSet feature_set = FeatureSet::Lookahead;     ///< the features it was trained on

  // Provenance, kept in the model file.
  std::uint64_t training_seed = 0;
  std::string commit;  ///< the project commit the model was trained at
  /// The kernels and CPU it was trained on (train/kernels.hpp, kernelReport()); empty in files
  /// older than version 4.
  std::string training_kernels;

  /// The raw outputs o = tanh(...) in (-1, 1)^2 for a feature vector.
  Eigen::Matrix<float, kOutputs, 1> forward(const FeatureVector& features) const;

  /// Throws std::invalid_argument for non-finite weights or a non-positive feature_std.
  void validate() const;

  /// The network a zero output layer gives: beta_v = 1, delta_omega = 0 (pure OFMPC).
  static ResidualMlp identity();
};

}  // namespace ofnav
