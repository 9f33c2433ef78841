#include "ofnav/learning/hybrid_expert.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "ofnav/common/validation.hpp"

namespace ofnav {

void ExpertParams::validate() const {
  validateTable(*this, "expert");
  evasion.validate();
  requireInRange(delta_omega_max, 0.0, 100.0, "expert", "delta_omega_max");
}

ExpertLabel expertLabel(const ControlInput& input, const UnicycleCommand& u_of,
                        const OfmpcDiagnostics& diag, const ReferencePath& path,
                        const ExpertContext& ctx, const ExpertParams& p) {
  const UnicycleLimits& l = ctx.limits;
  const double v_cap =
      std::max(l.v_min, p.cap_at_nominal ? std::min(l.v_max, diag.nominal.v) : l.v_max);
  const ShieldContext shield{ctx.field, l, ctx.robot_radius_m, ctx.dt, ctx.ofmpc};
  ShieldParams sp;
  sp.horizon_steps = p.horizon_steps;
  sp.dwell_steps = p.dwell_steps;
  const double s0 = diag.progress_s;
  const double horizon_s = p.horizon_steps * ctx.dt;
  const double guard = std::max(ctx.ofmpc.guard_zone_m, 1e-6);

  // Escape screening: the wall-turned predictions over ofnav-mpc's horizon (allocates; the
  // expert runs only while training).
  const bool escape = p.screening == ExpertScreening::Escape;
  ObstaclePrediction prediction;
  const EvasionContext evasion{ctx.field,       path,     l, ctx.robot_radius_m, ctx.dt,
                               ctx.lookahead_m, p.evasion};
  if (escape)
    prediction.predict(input.obstacles, ctx.field, ctx.dt, horizonSteps(p.evasion, ctx.dt));
  const auto holdOutcome = [&](const UnicycleCommand& desired) {
    return rollOut(Maneuver{Maneuver::Kind::Hold, desired.v, desired.omega}, input.pose, s0,
                   input.previous, prediction, evasion);
  };
  // The best rolled-out candidate when none is clear (escape screening).
  ManeuverOutcome best_outcome;
  bool have_outcome = false;
  double best_alpha = 1.0;
  double best_dw = 0.0;

  ExpertLabel best;
  best.cost = std::numeric_limits<double>::infinity();
  // Candidate (alpha, j) of eq. (15): its turn residual and the command it executes.
  const auto deltaOmega = [&](int j) {
    return p.omega_candidates == 1
               ? 0.0
               : p.delta_omega_max * (-1.0 + 2.0 * j / (p.omega_candidates - 1));
  };
  const auto desiredOf = [&](double alpha, double dw) {
    return UnicycleCommand{std::clamp(alpha * u_of.v, l.v_min, v_cap),
                           std::clamp(u_of.omega + dw, -l.omega_max, l.omega_max)};
  };
  const auto candidate = [&](double alpha, double dw) {
    return applyLimits(desiredOf(alpha, dw), input.previous, l, ctx.dt);
  };
  for (double alpha : p.alphas) {
    for (int j = 0; j < p.omega_candidates; ++j) {
      const double dw = deltaOmega(j);
      const UnicycleCommand u = candidate(alpha, dw);
      if (escape) {
        const ManeuverOutcome o = holdOutcome(desiredOf(alpha, dw));
        if (!o.clear()) {
          if (!have_outcome || betterOutcome(o, best_outcome)) {
            best_outcome = o;
            have_outcome = true;
            best_alpha = alpha;
            best_dw = dw;
          }
          continue;
        }
      } else if (p.screening == ExpertScreening::DSafe) {
        if (!shieldAccepts(u, input.pose, input.obstacles, shield, sp)) continue;
        if (p.dwell_steps > 0 &&
            !(predictSeparation(u, input.pose, input.obstacles, shield, sp).standing_gap_m > 0.0)) {
          continue;
        }
      } else {
        const PredictedSeparation sep =
            predictSeparation(u, input.pose, input.obstacles, shield, sp);
        if (!sep.static_clear || !(sep.overallGap() >= p.contact_margin_m)) continue;
      }
      ++best.safe_candidates;
      // Roll out once more for the cost terms (cheap: horizon x obstacles).
      FixedTurnRollout rollout(input.pose, u.omega, ctx.dt);
      Vec2 position(input.pose.x, input.pose.y);
      double clearance_penalty = 0.0;
      std::vector<double> min_gap(input.obstacles.size(), std::numeric_limits<double>::infinity());
      for (int k = 1; k <= p.horizon_steps; ++k) {
        position = rollout.step(u.v);
        for (std::size_t i = 0; i < input.obstacles.size(); ++i) {
          const ObstacleState& o = input.obstacles[i];
          if (!o.present) continue;
          const double d = (position - predictConstantVelocity(o, k * ctx.dt)).norm() -
                           safeDistance(ctx.robot_radius_m, o.radius, u.v, ctx.ofmpc);
          min_gap[i] = std::min(min_gap[i], d);
        }
      }
      for (double g : min_gap) {
        if (std::isfinite(g)) clearance_penalty += std::max(0.0, 1.0 - g / guard);
      }
      const auto proj = path.project(position, s0 - 0.25, s0 + 2.0 + l.v_max * horizon_s);
      const double progress = (proj.s - s0) / std::max(l.v_max * horizon_s, 1e-9);
      const double smooth = std::abs(u.v - input.previous.v) / l.v_max +
                            std::abs(u.omega - input.previous.omega) / l.omega_max;
      // The last term only breaks ties (e.g. every alpha is the same command when v_of = 0):
      // the smallest residual wins, so a stopped OFMPC is labelled beta = 1, not beta = 0.
      const double cost = p.w_tracking * proj.distance / p.lateral_scale_m +
                          p.w_clearance * clearance_penalty + p.w_smoothness * smooth -
                          p.w_progress * progress +
                          1e-9 * (std::abs(alpha - 1.0) +
                                  (p.delta_omega_max > 0 ? std::abs(dw) / p.delta_omega_max : 0));
      if (cost < best.cost) {
        best.found = true;
        best.beta = alpha;
        best.delta_omega = dw;
        best.command = u;
        best.cost = cost;
      }
    }
  }
  if (!best.found && escape && have_outcome) {
    // No candidate is clear: the best of the candidates and the escapes. An escape is projected
    // onto the output range; a stopped OFMPC (v_of = 0) leaves only its turn to learn.
    std::array<Maneuver, kMaxManeuvers> escapes{};
    const int n = escapeManeuvers(evasion, escapes);
    const int chosen =
        bestManeuver(std::span<const Maneuver>(escapes.data(), static_cast<std::size_t>(n)),
                     input.pose, s0, input.previous, prediction, evasion, best_outcome);
    if (chosen >= 0) {
      const Maneuver& m = escapes[static_cast<std::size_t>(chosen)];
      const double v = m.kind == Maneuver::Kind::Hold ? m.v : best_outcome.first.v;
      const double w = m.kind == Maneuver::Kind::Hold ? m.omega : best_outcome.first.omega;
      best_alpha = u_of.v > 1e-9 ? std::clamp(v / u_of.v, 0.0, 2.0) : 1.0;
      best_dw = std::clamp(w - u_of.omega, -p.delta_omega_max, p.delta_omega_max);
      best.projected = true;
    }
    best.found = true;
    best.evasive = true;
    best.beta = best_alpha;
    best.delta_omega = best_dw;
    best.command = candidate(best_alpha, best_dw);
    best.cost = -best_outcome.min_gap_m;
  }
  if (!best.found) {
    // Nothing passes the literal check (an obstacle is already closing in): label the most
    // evasive candidate the shield's evasion rule accepts, i.e. the largest predicted contact
    // gap, clear of static obstacles, strictly better than OFMPC's own command.
    ShieldParams tail = sp;
    tail.allow_evasion = true;
    const double gap_of =
        predictSeparation(u_of, input.pose, input.obstacles, shield, tail).overallGap();
    double best_gap = gap_of + 1e-6;
    for (double alpha : p.alphas) {
      for (int j = 0; j < p.omega_candidates; ++j) {
        const double dw = deltaOmega(j);
        const UnicycleCommand u = candidate(alpha, dw);
        const PredictedSeparation s =
            predictSeparation(u, input.pose, input.obstacles, shield, tail);
        if (!s.static_clear || !(s.contact_gap_m > 0.0)) continue;
        if (s.overallGap() > best_gap + 1e-9) {
          best_gap = s.overallGap();
          best.found = true;
          best.evasive = true;
          best.beta = alpha;
          best.delta_omega = dw;
          best.command = u;
          best.cost = -s.overallGap();
        }
      }
    }
  }
  if (!best.found) {  // nothing safe: follow OFMPC (beta = 1, no turn residual)
    best.beta = 1.0;
    best.delta_omega = 0.0;
    best.command = u_of;
    best.cost = 0.0;
  }
  best.target_v = std::clamp(best.beta - 1.0, -1.0, 1.0);
  best.target_omega =
      p.delta_omega_max > 0.0 ? std::clamp(best.delta_omega / p.delta_omega_max, -1.0, 1.0) : 0.0;
  return best;
}

}  // namespace ofnav
