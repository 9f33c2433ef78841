// The hybrid expert that labels states for training Neural-OFMPC (paper §VI-A, eq. 15-16).
//
// Around OFMPC's command u_of = (v_of, omega_of) it builds the candidate set (eq. 15)
//   U_cand = {(alpha_i * v_base, omega_of + delta_omega_j)}
// (v_base = v_of, or OFMPC's pre-modulation nominal speed with ResidualBase::Nominal), clamps
// each to the command limits and applies the acceleration limits from the previous command, as
// the policy's own output would be. Each candidate is forward-simulated at constant command over
// `horizon_steps` and discarded unless the safety shield's check passes at every step (d >= d_safe
// to every predicted obstacle, clear of static obstacles, eq. 13-14), so every label is a
// command the shield accepts. Among the survivors the lowest cost wins:
//   cost = w_tracking * lateral / lateral_scale        (distance to the path at the horizon)
//        + w_clearance * sum_o max(0, 1 - c_o / guard)  (c_o: min over the horizon of d - d_safe)
//        + w_smoothness * (|dv| / v_max + |domega| / omega_max)
//        - w_progress * ds / (v_max * horizon * dt)     (arc length gained along the path)
// The label (eq. 16) is y* = (beta* - 1, delta_omega* / delta_omega_max), the network's output
// range: beta = alpha in [0, 2], delta_omega in [-delta_omega_max, delta_omega_max].
#pragma once

#include <span>
#include <vector>

#include "ofnav/control/neural_ofmpc.hpp"

namespace ofnav {

struct ExpertParams {
  std::vector<double> alphas{0.0, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0};
  int omega_candidates = 11;  ///< delta_omega evenly across [-delta_omega_max, delta_omega_max]
  double delta_omega_max = 0.3490658503988659;  ///< [rad/s], = omega_max
  int horizon_steps = 10;  ///< forward-simulation horizon (docs/neural_ofmpc.md)
  ResidualBase base = ResidualBase::Ofmpc;
  double lateral_scale_m = 0.5;
  double w_tracking = 1.0;
  double w_clearance = 1.0;
  double w_smoothness = 0.1;
  double w_progress = 1.0;

  void validate() const;
};

struct ExpertLabel {
  bool found = false;         ///< a safe candidate existed; otherwise the label follows OFMPC
  double beta = 1.0;          ///< alpha* (speed factor on v_base)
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
};

/// Labels one state. `diag` and `u_of` come from the Ofmpc that just ran on `input`; `path` is
/// the reference it tracks.
ExpertLabel expertLabel(const ControlInput& input, const UnicycleCommand& u_of,
                        const OfmpcDiagnostics& diag, const ReferencePath& path,
                        const ExpertContext& context, const ExpertParams& params);

}  // namespace ofnav
