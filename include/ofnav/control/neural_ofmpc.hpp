// Neural-OFMPC (paper §V): OFMPC plus a learned residual, behind a deterministic safety shield.
//
// Each step:
//   1. OFMPC computes u_of = (v_of, omega_of) (its nominal command, prediction, speed law,
//      overrides and limits).
//   2. The residual MLP maps the 15 features (control/features.hpp) to (beta_v, delta_omega)
//      (eq. 9-12); the command is v = clamp(beta_v * v_of), omega = clamp(omega_of +
//      delta_omega), then the acceleration limits (eq. 8).
//      The expert's labels never ask for more than OFMPC's nominal pure-pursuit speed v_nom
//      (ExpertParams::cap_at_nominal): v_nom is the fastest speed at which the path's curvature
//      is reachable with omega_max = 20 deg/s. The command itself is not capped there: with
//      the shipped model that cost success (docs/experiments/neural_ofmpc_study.md).
//   3. The shield (control/safety_shield.hpp, eq. 13-14) accepts the command, accepts it
//      under the evasion rule (an obstacle is closing in and the command keeps a strictly
//      larger overall gap than u_of; counted as an evasion), or replaces it by u_of. If u_of
//      fails the shield's braking check too (the policy was faster than OFMPC
//      would have been, so OFMPC's own deceleration may come too late), the fallback is a full
//      brake at a_max holding omega_of (ofnav's addition; documented in docs/neural_ofmpc.md).
//      Checks, interventions and evasions are counted (stats(): shield_checks,
//      shield_interventions, shield_evasions).
#pragma once

#include <array>
#include <memory>

#include "ofnav/control/features.hpp"
#include "ofnav/control/ofmpc.hpp"
#include "ofnav/control/residual_mlp.hpp"
#include "ofnav/control/safety_shield.hpp"

namespace ofnav {

struct NeuralOfmpcParams {
  bool shield_enabled = true;
  ShieldParams shield{};
  FeatureOptions features{};

  /// The parameter table (common/parameters.hpp).
  template <class V>
  void describe(V& v) {
    v.flag({"shield_enabled", "", 0, 1, "check learned commands with the safety shield (§V)"},
           shield_enabled);
    v.group({"shield", "", 0, 0, "the safety shield (eq. 13-14)"}, shield);
    v.group({"features", "", 0, 0, "the policy's feature scales: the model's own"}, features);
  }
  void validate() const;
};

class NeuralOfmpc final : public Controller {
 public:
  /// `field` must outlive the controller; `model` must not be null. Throws
  /// std::invalid_argument on invalid parameters.
  NeuralOfmpc(const DistanceField& field, UnicycleLimits limits, double robot_radius, double dt,
              OfmpcParams ofmpc, std::shared_ptr<const ResidualMlp> model,
              NeuralOfmpcParams params = {});

  std::string_view name() const override { return "neural-ofmpc"; }

  /// What the last step did, for tests and traces.
  struct StepInfo {
    UnicycleCommand ofmpc{};                         ///< u_of
    ControlStatus ofmpc_status = ControlStatus::Ok;  ///< OFMPC's status for u_of
    UnicycleCommand residual{};                      ///< the learned command before the shield
    FeatureVector features = FeatureVector::Zero();
    bool shield_rejected = false;
    bool emergency_brake = false;  ///< u_of failed the check too: full brake
  };
  const StepInfo& lastStep() const { return last_; }
  const Ofmpc& ofmpc() const { return ofmpc_; }

 private:
  void doReset(const ReferencePath& path) override;
  ControlResult doCompute(const ControlInput& input) override;
  /// The command of one step; doCompute() adds the status and the diagnostics.
  UnicycleCommand step(const ControlInput& input);
  std::vector<ControllerCounter> counters() const override;
  Ofmpc ofmpc_;
  ReferencePath path_{std::vector<Vec2>{Vec2(0, 0)}};
  UnicycleLimits limits_;
  double dt_;
  std::shared_ptr<const ResidualMlp> model_;
  NeuralOfmpcParams params_;
  ShieldContext shield_context_;
  FeatureContext features_;
  /// The shield's counts since reset(): commands checked, replaced, accepted as evasive.
  struct ShieldCounts {
    std::size_t checks = 0;
    std::size_t interventions = 0;
    std::size_t evasions = 0;
  } shield_counts_;
  StepInfo last_;
  std::array<Diagnostic, 4> values_{};  ///< doCompute()'s view of last_
};

}  // namespace ofnav
