// Training data for Neural-OFMPC: (features, expert label, weight) triples, and the controller
// that collects them while it drives (the DAgger step of paper §VI-B).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "ofnav/common/parameters.hpp"
#include "ofnav/control/neural_ofmpc.hpp"
#include "ofnav/learning/hybrid_expert.hpp"

namespace ofnav {

struct TrainingSample {
  FeatureVector features = FeatureVector::Zero();
  Eigen::Vector2f target = Eigen::Vector2f::Zero();  ///< (beta - 1, delta_omega / max), eq. 16
  float weight = 1.0f;                               ///< w_k of the Huber loss (eq. 17)
};

/// The per-sample weights of eq. (17): collision-critical states and avoidance manoeuvres count
/// more. w = 1 + critical (when OFMPC predicts a risk or an imminent collision, or the expert
/// found no safe candidate) + manoeuvre (when the label departs from OFMPC: |beta - 1| >
/// manoeuvre_beta or |delta_omega| > manoeuvre_omega_fraction * delta_omega_max).
struct SampleWeights {
  double critical = 2.0;
  double manoeuvre = 1.0;
  double manoeuvre_beta = 0.25;
  double manoeuvre_omega_fraction = 0.25;

  template <class V>
  void describe(V& v) {
    v.number({"critical", "", 0.0, 1e3, "added to a collision-critical sample's weight"}, critical);
    v.number({"manoeuvre", "", 0.0, 1e3, "added to an avoidance manoeuvre's weight"}, manoeuvre);
    v.number({"manoeuvre_beta", "", 0.0, 2.0, "a label with |beta - 1| above this is a manoeuvre"},
             manoeuvre_beta);
    v.number({"manoeuvre_omega_fraction", "", 0.0, 1.0,
              "a label with |delta_omega| above this fraction of delta_omega_max is a manoeuvre"},
             manoeuvre_omega_fraction);
  }
  void validate() const;
  float weightOf(const OfmpcDiagnostics& diag, const ExpertLabel& label) const;
};

/// Who drives while the expert labels.
enum class Driver : std::uint8_t {
  Expert,  ///< the expert's own command (the first learning episode)
  Policy,  ///< the current shielded Neural-OFMPC policy (DAgger)
};

/// A controller that labels every state it sees with the hybrid expert and appends the sample
/// to `dataset`, while driving with the expert or with the current policy.
class LabellingController final : public Controller {
 public:
  /// `model` is required for Driver::Policy. `dataset` must outlive the controller.
  LabellingController(const DistanceField& field, UnicycleLimits limits, double robot_radius,
                      double dt, OfmpcParams ofmpc, NeuralOfmpcParams neural, ExpertParams expert,
                      SampleWeights weights, Driver driver,
                      std::shared_ptr<const ResidualMlp> model,
                      std::vector<TrainingSample>& dataset);

  std::string_view name() const override { return "labelling"; }

 private:
  void doReset(const ReferencePath& path) override;
  ControlResult doCompute(const ControlInput& input) override;
  std::vector<ControllerCounter> counters() const override;

  Ofmpc ofmpc_;
  std::unique_ptr<NeuralOfmpc> policy_;
  ReferencePath path_{std::vector<Vec2>{Vec2(0, 0)}};
  UnicycleLimits limits_;
  NeuralOfmpcParams neural_;
  ExpertParams expert_;
  ExpertContext context_;
  FeatureContext features_;
  SampleWeights weights_;
  Driver driver_;
  std::vector<TrainingSample>& dataset_;
};

}  // namespace ofnav
