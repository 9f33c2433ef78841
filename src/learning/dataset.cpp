#include "ofnav/learning/dataset.hpp"

#include <cmath>
#include <stdexcept>

#include "ofnav/common/validation.hpp"

namespace ofnav {

void SampleWeights::validate() const {
  validateTable(*this, "weights");
}

float SampleWeights::weightOf(const OfmpcDiagnostics& diag, const ExpertLabel& label) const {
  double w = 1.0;
  if (diag.risk || diag.imminent || !label.found) w += critical;
  if (std::abs(label.beta - 1.0) > manoeuvre_beta ||
      std::abs(label.target_omega) > manoeuvre_omega_fraction) {
    w += manoeuvre;
  }
  return static_cast<float>(w);
}

LabellingController::LabellingController(const DistanceField& field, UnicycleLimits limits,
                                         double robot_radius, double dt, OfmpcParams ofmpc,
                                         NeuralOfmpcParams neural, ExpertParams expert,
                                         SampleWeights weights, Driver driver,
                                         std::shared_ptr<const ResidualMlp> model,
                                         std::vector<TrainingSample>& dataset)
    : ofmpc_(field, limits, robot_radius, dt, ofmpc),
      limits_(limits),
      neural_(neural),
      expert_(std::move(expert)),
      context_{field, limits, robot_radius, dt, ofmpc},
      weights_(weights),
      driver_(driver),
      dataset_(dataset) {
  neural_.validate();
  expert_.validate();
  weights_.validate();
  features_ = FeatureContext{limits, ofmpc, robot_radius, dt, neural_.features};
  if (driver_ == Driver::Policy) {
    if (!model)
      throw std::invalid_argument("labelling controller: the policy driver needs a model");
    if (model->feature_set != neural_.features.set)
      throw std::invalid_argument(
          "labelling controller: the model's feature set differs from "
          "the one the samples are labelled with");
    policy_ = std::make_unique<NeuralOfmpc>(field, limits, robot_radius, dt, ofmpc,
                                            std::move(model), neural);
  }
}

void LabellingController::doReset(const ReferencePath& path) {
  ofmpc_.reset(path);
  if (policy_) policy_->reset(path);
  path_ = path;
}

ControlResult LabellingController::doCompute(const ControlInput& input) {
  const ControlResult of = ofmpc_.compute(input);
  const UnicycleCommand u_of = of.command;
  const OfmpcDiagnostics& diag = ofmpc_.diagnostics();
  const ExpertLabel label = expertLabel(input, u_of, diag, path_, context_, expert_);
  TrainingSample s;
  s.features = computeFeatures(diag, input, path_, features_);
  s.target =
      Eigen::Vector2f(static_cast<float>(label.target_v), static_cast<float>(label.target_omega));
  s.weight = weights_.weightOf(diag, label);
  dataset_.push_back(s);
  if (driver_ == Driver::Policy) return policy_->compute(input);
  if (label.found) return {label.command, ControlStatus::Ok, {}};
  return of;
}

std::vector<ControllerCounter> LabellingController::counters() const {
  return policy_ ? policy_->stats().counters : std::vector<ControllerCounter>{};
}

}  // namespace ofnav
