#include "ofnav/control/residual_mlp.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace ofnav {

Eigen::Matrix<float, ResidualMlp::kOutputs, 1> ResidualMlp::forward(
    const FeatureVector& features) const {
  const FeatureVector x = (features - feature_mean).cwiseQuotient(feature_std);
  const Eigen::Matrix<float, kHidden1, 1> h1 = (w1 * x + b1).cwiseMax(0.0f);
  const Eigen::Matrix<float, kHidden2, 1> h2 = (w2 * h1 + b2).cwiseMax(0.0f);
  const Eigen::Matrix<float, kHidden3, 1> h3 = (w3 * h2 + b3).cwiseMax(0.0f);
  return (w4 * h3 + b4).array().tanh().matrix();
}

void ResidualMlp::validate() const {
  const auto finite = [](const auto& m) { return m.allFinite(); };
  if (!(finite(w1) && finite(b1) && finite(w2) && finite(b2) && finite(w3) && finite(b3) &&
        finite(w4) && finite(b4) && finite(feature_mean) && finite(feature_std))) {
    throw std::invalid_argument("residual MLP: non-finite weight or feature scaling");
  }
  if ((feature_std.array() <= 0.0f).any()) {
    throw std::invalid_argument("residual MLP: feature_std must be positive");
  }
  if (!(std::isfinite(delta_omega_max) && delta_omega_max >= 0.0 && delta_omega_max <= 100.0)) {
    throw std::invalid_argument("residual MLP: delta_omega_max must be in [0, 100] rad/s, got " +
                                std::to_string(delta_omega_max));
  }
}

ResidualMlp ResidualMlp::identity() {
  return ResidualMlp{};
}

}  // namespace ofnav
