// `ofnav-mpc`: ofnav's own controller. Regulated Pure Pursuit (Macenski et al. 2023) follows
// the path; an escape layer (control/evasion.hpp) makes sure the robot is never where an
// obstacle that does not react to it will walk.
//
// Each step:
//   1. RPP computes its command u.
//   2. Threat check: u held for evasion.hold_s, then a stop and a wait until evasion.horizon_s,
//      against the obstacles' predicted tracks (constant velocity, eq. 3, turned off walls) and
//      the distance field. Clear: u is sent, with RPP's status.
//   3. Otherwise the escapes (pure pursuit along the path at each speed, and a lattice of held
//      (v, omega) targets, each followed by a stop; on a finer speed lattice when no obstacle is
//      within reach, so that tight static gaps can be crept through) are rolled out the same
//      way, and the best is sent (evasion.hpp's betterOutcome: the clear one that gets furthest
//      along the path; else one that only comes within the margin; else one that is hit with
//      the robot at rest, as late as possible). u's own rollout competes too, so an escape is
//      taken only when it is better.
//   4. When obstacles are within reach and no single escape is clear: the rest of the
//      two-segment escape being driven, if it is still clear; else every escape followed by
//      every held one (a step aside, then on), and a clear one is kept and driven on.
// The paper's Neural-OFMPC answers danger by stopping; a stop that an obstacle then walks into
// is the failure this controller exists to avoid (docs/experiments/evasion.md has the
// measurements that chose RPP over OFMPC as the tracker).
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "ofnav/common/validation.hpp"
#include "ofnav/control/evasion.hpp"
#include "ofnav/control/regulated_pure_pursuit.hpp"

namespace ofnav {

struct OfnavMpcParams {
  EvasionParams evasion{};
  /// The escapes' target speeds when no obstacle is within reach (only walls threaten): steps
  /// of 0.125 v_max, slow enough to creep through a gap a few centimetres wider than the robot
  /// (docs/experiments/barn.md).
  int static_speed_levels = 9;
  TurnParams turns{};

  /// The parameter table: the escape layer's and the turn prediction's (the tracker's is
  /// controller.rpp.*).
  template <class V>
  void describe(V& v) {
    evasion.describe(v);
    v.integer({"static_speed_levels", "", 2, 11,
               "target speeds of the escapes when no obstacle is within reach"},
              static_speed_levels);
    turns.describe(v);
  }
  void validate() const {
    evasion.validate();
    requireInRange(static_speed_levels, 2, 11, "ofnav-mpc", "static_speed_levels");
    turns.validate();
  }
};

class OfnavMpc final : public Controller {
 public:
  /// `field` must outlive the controller. Throws std::invalid_argument on invalid parameters.
  OfnavMpc(const DistanceField& field, UnicycleLimits limits, double robot_radius, double dt,
           RegulatedPurePursuitParams rpp = {}, OfnavMpcParams params = {});

  std::string_view name() const override { return "ofnav-mpc"; }

  /// What the last step did, for tests and traces.
  struct StepInfo {
    UnicycleCommand tracker{};  ///< RPP's command
    bool threat = false;        ///< the tracker command's rollout was not clear
    bool escaped = false;       ///< an escape replaced the tracker's command
    ManeuverOutcome outcome{};  ///< of the command sent (RPP's when not escaped)
    Maneuver maneuver{};        ///< the escape sent (when escaped)
  };
  const StepInfo& lastStep() const { return last_; }

 private:
  void doReset(const ReferencePath& path) override;
  ControlResult doCompute(const ControlInput& input) override;
  std::vector<ControllerCounter> counters() const override;

  RegulatedPurePursuit tracker_;
  PathProgress progress_;
  const DistanceField& field_;
  ReferencePath path_{std::vector<Vec2>{Vec2(0, 0)}};
  UnicycleLimits limits_;
  double robot_radius_;
  double dt_;
  OfnavMpcParams params_;
  EvasionContext context_;  ///< refers to field_ and path_
  TurnRateEstimator turns_;
  ObstaclePrediction prediction_;
  ObstaclePrediction wide_;  ///< within two_segment_reach_m_, for the two-segment escapes
  double reach_m_ = 0.0;  ///< how far from the robot a maneuver can take it (PredictionScope)
  double two_segment_reach_m_ = 0.0;  ///< the same for a two-segment escape
  int hold_steps_ = 1;                ///< evasion.hold_s in control steps
  std::array<Maneuver, kMaxManeuvers> maneuvers_{};
  int maneuver_count_ = 0;
  std::array<Maneuver, kMaxManeuvers> static_maneuvers_{};  ///< with static_speed_levels
  int static_count_ = 0;
  std::array<ManeuverOutcome, kMaxManeuvers> outcomes_{};  ///< of this step's escapes
  std::vector<Maneuver> two_segment_;  ///< twoSegmentManeuvers of maneuvers_
  /// The two-segment escape being driven, and for how many steps; none when a step did not
  /// drive it.
  std::optional<Maneuver> plan_;
  int plan_steps_ = 0;
  struct Counts {
    std::size_t threats = 0;    ///< steps whose RPP command was not clear
    std::size_t escapes = 0;    ///< steps that sent an escape instead
    std::size_t unescaped = 0;  ///< threats with no clear maneuver at all
    std::size_t two_segment = 0;  ///< steps that sent a two-segment escape
  } counts_;
  StepInfo last_;
  std::array<Diagnostic, 3> values_{};
};

}  // namespace ofnav
