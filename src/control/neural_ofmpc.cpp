#include "ofnav/control/neural_ofmpc.hpp"

#include <algorithm>
#include <stdexcept>

namespace ofnav {

void NeuralOfmpcParams::validate() const {
  shield.validate();
  features.validate();
}

NeuralOfmpc::NeuralOfmpc(const DistanceField& field, UnicycleLimits limits, double robot_radius,
                         double dt, OfmpcParams ofmpc, std::shared_ptr<const ResidualMlp> model,
                         NeuralOfmpcParams params)
    : ofmpc_(field, limits, robot_radius, dt, ofmpc),
      limits_(limits),
      dt_(dt),
      model_(std::move(model)),
      params_(params),
      shield_context_{field, limits, robot_radius, dt, ofmpc} {
  if (!model_) throw std::invalid_argument("neural-ofmpc: no model");
  model_->validate();
  // The model says which features it was trained on; it is fed exactly those.
  params_.features.set = model_->feature_set;
  params_.validate();
  features_ = FeatureContext{limits, ofmpc, robot_radius, dt, params_.features};
}

void NeuralOfmpc::doReset(const ReferencePath& path) {
  ofmpc_.reset(path);
  path_ = path;
  shield_counts_ = {};
  last_ = {};
}

std::vector<ControllerCounter> NeuralOfmpc::counters() const {
  return {{"shield_checks", shield_counts_.checks},
          {"shield_interventions", shield_counts_.interventions},
          {"shield_evasions", shield_counts_.evasions}};
}

ControlResult NeuralOfmpc::doCompute(const ControlInput& input) {
  const UnicycleCommand command = step(input);
  // The status of the command sent: the full brake, u_of (OFMPC's), or the residual's.
  ControlStatus status = ControlStatus::Ok;
  if (last_.emergency_brake) {
    status = ControlStatus::Braking;
  } else if (last_.shield_rejected || last_.ofmpc_status == ControlStatus::AtGoal) {
    status = last_.ofmpc_status;
  }
  values_ = {{{"v_of", last_.ofmpc.v},
              {"omega_of", last_.ofmpc.omega},
              {"shield_rejected", last_.shield_rejected ? 1.0 : 0.0},
              {"emergency_brake", last_.emergency_brake ? 1.0 : 0.0}}};
  return {command, status, values_};
}

UnicycleCommand NeuralOfmpc::step(const ControlInput& input) {
  const ControlResult of = ofmpc_.compute(input);
  const UnicycleCommand u_of = of.command;
  last_.ofmpc_status = of.status;
  const OfmpcDiagnostics& diag = ofmpc_.diagnostics();
  last_.ofmpc = u_of;
  last_.features = computeFeatures(diag, input, path_, features_);
  const auto o = model_->forward(last_.features);
  // Eq. (10)-(11): beta_v = 1 + o_1, delta_omega = o_2 * delta_omega_max.
  const double beta_v = 1.0 + static_cast<double>(o(0));
  const double delta_omega = static_cast<double>(o(1)) * model_->delta_omega_max;
  const UnicycleCommand desired{
      std::clamp(beta_v * u_of.v, limits_.v_min, limits_.v_max),
      std::clamp(u_of.omega + delta_omega, -limits_.omega_max, limits_.omega_max)};
  last_.residual = applyLimits(desired, input.previous, limits_, dt_);
  last_.shield_rejected = false;
  last_.emergency_brake = false;
  if (!params_.shield_enabled) return last_.residual;
  ++shield_counts_.checks;
  if (shieldAccepts(last_.residual, input.pose, input.obstacles, shield_context_, params_.shield)) {
    return last_.residual;
  }
  // The evasion rule (safety_shield.hpp): an obstacle is already closing in and the residual
  // keeps a strictly larger overall gap than u_of, clear of static obstacles.
  if (shieldAcceptsEvasion(last_.residual, u_of, input.pose, input.obstacles, shield_context_,
                           params_.shield)) {
    ++shield_counts_.evasions;
    return last_.residual;
  }
  ++shield_counts_.interventions;
  last_.shield_rejected = true;
  if (shieldAccepts(u_of, input.pose, input.obstacles, shield_context_, params_.shield)) {
    return u_of;
  }
  // u_of is not provably safe either: brake towards rest as hard as the limits allow, holding
  // omega_of (towards 0, not v_min: a robot that can reverse does not back away blind).
  last_.emergency_brake = true;
  return applyLimits({std::clamp(0.0, limits_.v_min, limits_.v_max), u_of.omega}, input.previous,
                     limits_, dt_);
}

}  // namespace ofnav
