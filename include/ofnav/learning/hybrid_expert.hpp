// The hybrid expert that labels states for training Neural-OFMPC (paper §VI-A, eq. 15-16).
//
// Around OFMPC's command u_of = (v_of, omega_of) it builds the candidate set (eq. 15)
//   U_cand = {(alpha_i * v_of, omega_of + delta_omega_j)},
// clamps each to the command limits and applies the acceleration limits from the previous
// command, as the policy's own output would be. Each candidate is forward-simulated at constant
// command over `horizon_steps`, then braking to a stop (then, with `dwell_steps`, standing there),
// and discarded when it collides: ExpertScreening::Contact (default) requires contact_margin_m to
// every obstacle disc predicted at constant velocity and clearance from static obstacles; DSafe
// uses the shield's literal d >= d_safe instead. Among the survivors the lowest cost wins:
//   cost = w_tracking * lateral / lateral_scale        (distance to the path at the horizon)
//        + w_clearance * sum_o max(0, 1 - c_o / guard)  (c_o: min over the horizon of d - d_safe)
//        + w_smoothness * (|dv| / v_max + |domega| / omega_max)
//        - w_progress * ds / (v_max * horizon * dt)     (arc length gained along the path)
//        + 1e-9 * (|alpha - 1| + |delta_omega| / delta_omega_max)   (ties: the smallest residual)
// When no candidate passes (an obstacle is already closing in, so even stopping violates
// d >= d_safe), the label is the candidate with the largest predicted contact gap that the
// shield's evasion rule accepts (clear of static obstacles, no predicted contact, strictly
// better than u_of): this is where "accelerate or steer to avoid" is learned.
// ExpertScreening::Escape is the teacher of ofnav-mpc's escape layer (control/evasion.hpp):
// each candidate is held for evasion.hold_s, braked and stood until evasion.horizon_s (4 s, long
// enough to see an obstacle walk into the stop), against the wall-turned predictions. When none
// is clear, the best of the candidates and ofnav-mpc's escapes (betterOutcome) is the label; an
// escape is projected onto the policy's output range (beta = v / v_of, 1 when v_of = 0;
// delta_omega = omega - omega_of, clipped), which cannot express "go" while OFMPC stands.
// The label (eq. 16) is y* = (beta* - 1, delta_omega* / delta_omega_max), the network's output
// range: beta = alpha in [0, 2], delta_omega in [-delta_omega_max, delta_omega_max].
#pragma once

#include <span>
#include <vector>

#include "ofnav/control/evasion.hpp"
#include "ofnav/control/neural_ofmpc.hpp"

namespace ofnav {

/// How the expert discards unsafe candidates.
enum class ExpertScreening : std::uint8_t {
  /// Multi-step collision check (paper §VI-A): over the horizon and the braking tail the robot
  /// stays clear of static obstacles and at least contact_margin_m from every obstacle disc.
  Contact,
  /// The shield's literal check (d >= d_safe(v), eq. 13). Measured in
  /// docs/experiments/neural_ofmpc_study.md: it rewards stopping (d_safe grows with v), so its
  /// labels are as conservative as OFMPC.
  DSafe,
  /// ofnav-mpc's check (control/evasion.hpp): the candidate, its stop and a wait until
  /// evasion.horizon_s stay clear of the wall-turned predictions; otherwise its escapes.
  Escape,
};

inline constexpr ParamChoice<ExpertScreening> kExpertScreenings[] = {
    {"contact", ExpertScreening::Contact},
    {"dsafe", ExpertScreening::DSafe},
    {"escape", ExpertScreening::Escape}};

/// The expert's parameters. delta_omega_max (from the robot's omega_max) is set by the caller and
/// cap_at_nominal is not configurable, so they are not in the table.
struct ExpertParams {
  std::vector<double> alphas{0.0, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0};
  int omega_candidates = 11;  ///< delta_omega evenly across [-delta_omega_max, delta_omega_max]
  double delta_omega_max = 0.3490658503988659;  ///< [rad/s], = omega_max
  int horizon_steps = 20;  ///< forward-simulation horizon (docs/neural_ofmpc.md)
  ExpertScreening screening = ExpertScreening::Contact;
  double contact_margin_m = 0.1;  ///< Contact screening: required gap to obstacle discs [m]
  /// Steps the robot must be able to stand at the end of the braking tail without an obstacle
  /// (constant velocity) walking into it; 0 = not checked (docs/experiments/neural_ofmpc_study.md,
  /// "Dwell").
  /// Contact screening requires contact_margin_m while standing too; DSafe screening, which
  /// has no margin, requires no contact (standing gap > 0).
  int dwell_steps = 0;
  /// Candidates' v <= OFMPC's nominal (curvature-feasible) speed. Without it the first policies
  /// drove off their paths into walls (docs/neural_ofmpc.md).
  bool cap_at_nominal = true;
  double lateral_scale_m = 0.5;
  double w_tracking = 1.0;
  double w_clearance = 1.0;
  double w_smoothness = 0.1;
  double w_progress = 3.0;  ///< chosen on the training scenarios
                            ///< (docs/experiments/neural_ofmpc_study.md)
  /// Escape screening: ofnav-mpc's horizon, hold and escape lattice (controller.ofnav-mpc.*).
  EvasionParams evasion{};

  /// The table of a training configuration's `expert` block.
  template <class V>
  void describe(V& v) {
    v.numbers({"alphas", "", 0.0, 2.0, "speed factors of the candidates (beta on v_of)"}, alphas);
    v.integer({"omega_candidates", "", 1, 1001,
               "turn offsets evenly across [-delta_omega_max, delta_omega_max]"},
              omega_candidates);
    v.integer({"horizon_steps", "steps", 1, 200, "forward-simulation horizon"}, horizon_steps);
    v.integer({"dwell_steps", "steps", 0, 1000,
               "steps the robot must be able to stand after braking; 0: not checked"},
              dwell_steps);
    v.choice({"screening", "", 0, 0, "how unsafe candidates are discarded"}, screening,
             std::span<const ParamChoice<ExpertScreening>>(kExpertScreenings));
    v.number({"contact_margin_m", "m", 0.0, 10.0, "contact screening: gap to obstacle discs"},
             contact_margin_m);
    v.number({"lateral_scale_m", "m", 1e-3, 100.0, "scale of the lateral tracking error"},
             lateral_scale_m);
    v.number({"w_tracking", "", 0.0, 1e6, "weight of path tracking"}, w_tracking);
    v.number({"w_clearance", "", 0.0, 1e6, "weight of obstacle clearance"}, w_clearance);
    v.number({"w_smoothness", "", 0.0, 1e6, "weight of command smoothness"}, w_smoothness);
    v.number({"w_progress", "", 0.0, 1e6, "weight of progress along the path"}, w_progress);
    v.group({"evasion", "", 0, 0, "escape screening: ofnav-mpc's escape layer"}, evasion);
  }
  /// Throws std::invalid_argument naming the field, the value and the allowed range.
  void validate() const;
};

struct ExpertLabel {
  bool found = false;         ///< a safe candidate existed; otherwise the label follows OFMPC
  bool evasive = false;       ///< none passed the literal check; the most evasive one was taken
  bool projected = false;     ///< escape screening: an escape, projected onto the output range
  double beta = 1.0;          ///< alpha* (speed factor on v_of)
  double delta_omega = 0;     ///< [rad/s]
  double target_v = 0.0;      ///< network target o_1 = beta - 1, in [-1, 1]
  double target_omega = 0.0;  ///< network target o_2 = delta_omega / delta_omega_max, in [-1, 1]
  UnicycleCommand command{};  ///< the winning command after the limits
  double cost = 0.0;
  int safe_candidates = 0;
};

struct ExpertContext {
  const DistanceField& field;
  UnicycleLimits limits{};
  double robot_radius_m = 0.12;
  double dt = 0.05;
  OfmpcParams ofmpc{};
  double lookahead_m = 0.6;  ///< escape screening: pure pursuit's look-ahead (RPP's default)
};

/// Labels one state. `diag` and `u_of` come from the Ofmpc that just ran on `input`; `path` is
/// the reference it tracks.
ExpertLabel expertLabel(const ControlInput& input, const UnicycleCommand& u_of,
                        const OfmpcDiagnostics& diag, const ReferencePath& path,
                        const ExpertContext& context, const ExpertParams& params);

}  // namespace ofnav
