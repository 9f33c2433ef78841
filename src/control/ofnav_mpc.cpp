#include "ofnav/control/ofnav_mpc.hpp"

#include <algorithm>
#include <cmath>

namespace ofnav {

OfnavMpc::OfnavMpc(const DistanceField& field, UnicycleLimits limits, double robot_radius,
                   double dt, RegulatedPurePursuitParams rpp, OfnavMpcParams params)
    : tracker_(field, limits, robot_radius, dt, rpp),
      field_(field),
      limits_(limits),
      robot_radius_(robot_radius),
      dt_(dt),
      params_(params),
      context_{field_, path_, limits_, robot_radius_, dt_, rpp.lookahead_dist, params_.evasion} {
  params_.validate();
  // Where a maneuver can take the robot: at most |v|max for hold_s, then its braking distance
  // (over-estimated as |v|max^2 / a_max), plus a step either side.
  // A two-segment escape holds its targets for twice hold_s.
  const double v_top = std::max(limits_.v_max, -limits_.v_min);
  const auto reach = [&](double held_s) {
    return v_top * (held_s + v_top / limits_.a_max + 2.0 * dt_) + robot_radius_ +
           params_.evasion.margin_m;
  };
  reach_m_ = reach(params_.evasion.hold_s);
  two_segment_reach_m_ = reach(2.0 * params_.evasion.hold_s);
  hold_steps_ = holdSteps(params_.evasion, dt_);
}

void OfnavMpc::doReset(const ReferencePath& path) {
  tracker_.reset(path);
  path_ = path;
  progress_.reset();
  counts_ = {};
  last_ = {};
  maneuver_count_ = escapeManeuvers(context_, maneuvers_);
  EvasionContext open = context_;
  open.params.speed_levels = params_.static_speed_levels;
  static_count_ = escapeManeuvers(open, static_maneuvers_);
  two_segment_ = twoSegmentManeuvers(
      std::span<const Maneuver>(maneuvers_.data(), static_cast<std::size_t>(maneuver_count_)));
  plan_.reset();
  plan_steps_ = 0;
  turns_.reset();
}

ControlResult OfnavMpc::doCompute(const ControlInput& input) {
  const ControlResult inner = tracker_.compute(input);
  last_ = {};
  last_.tracker = inner.command;
  progress_.update(path_, Vec2(input.pose.x, input.pose.y));
  const double s = progress_.s();
  ControlResult out = inner;
  bool keep_plan = false;  // a step that does not drive the two-segment plan drops it
  const EvasionParams& ep = params_.evasion;
  const TurnParams& tp = params_.turns;
  if (tp.turn_fade_s > 0.0) {
    turns_.update(input.obstacles, dt_,
                  std::max(1, static_cast<int>(std::lround(tp.turn_window_s / dt_))));
  }
  if (inner.status != ControlStatus::AtGoal) {
    const Vec2 here(input.pose.x, input.pose.y);
    const PredictionScope scope{here, reach_m_};
    const TurnPrediction turning{tp.turn_fade_s > 0.0 ? turns_.rates() : std::span<const double>{},
                                 tp.turn_fade_s};
    prediction_.predict(input.obstacles, field_, dt_, horizonSteps(ep, dt_), scope, turning);
    // The wider prediction is needed on few steps: its room is made now, so that the step that
    // first needs it does not allocate.
    wide_.reserve(input.obstacles.size(), horizonSteps(ep, dt_));
    const Maneuver keep{Maneuver::Kind::Hold, inner.command.v, inner.command.omega};
    ManeuverOutcome best = rollOut(keep, input.pose, s, input.previous, prediction_, context_);
    last_.outcome = best;
    if (!best.clear()) {
      last_.threat = true;
      ++counts_.threats;
      // With no obstacle in reach only the walls threaten, and rollouts are cheap: the finer
      // speed lattice finds the slow maneuver that still makes progress through a tight gap.
      const bool open = prediction_.count() == 0;
      const std::span<const Maneuver> escapes =
          open ? std::span<const Maneuver>(static_maneuvers_.data(),
                                           static_cast<std::size_t>(static_count_))
               : std::span<const Maneuver>(maneuvers_.data(),
                                           static_cast<std::size_t>(maneuver_count_));
      int chosen = bestManeuver(escapes, input.pose, s, input.previous, prediction_, context_,
                                best, outcomes_);
      std::optional<Maneuver> sent;
      if (chosen >= 0) sent = escapes[static_cast<std::size_t>(chosen)];
      if (!best.clear() && !open) {
        // No single escape is clear: drive on with the two-segment escape being driven while it
        // stays clear, else search the two-segment set (only here: it costs 15x the escapes),
        // against the obstacles that two holds can reach.
        wide_.predict(input.obstacles, field_, dt_, horizonSteps(ep, dt_),
                      {here, two_segment_reach_m_}, turning);
        bool driven = false;
        if (plan_) {
          const Maneuver rest = remainderOf(*plan_, plan_steps_, hold_steps_);
          const ManeuverOutcome o = rollOut(rest, input.pose, s, input.previous, wide_, context_);
          if (o.clear()) {
            best = o;
            sent = rest;
            driven = true;
          }
        }
        if (!driven) {
          plan_.reset();
          chosen = -1;
          const std::size_t per = two_segment_.size() / static_cast<std::size_t>(maneuver_count_);
          for (int i = 0; i < maneuver_count_; ++i) {
            // Escape i and its two-segment ones are the same through its first hold: where it
            // already comes within the margin (or a wall) there, no second segment is clear.
            if (outcomes_[static_cast<std::size_t>(i)].contact_s < hold_steps_ * dt_) continue;
            const std::span<const Maneuver> after_i(two_segment_.data() + i * per, per);
            const int c =
                bestManeuver(after_i, input.pose, s, input.previous, wide_, context_, best);
            if (c >= 0) chosen = i * static_cast<int>(per) + c;
          }
          if (chosen >= 0) {
            sent = two_segment_[static_cast<std::size_t>(chosen)];
            if (best.clear()) {
              plan_ = sent;
              plan_steps_ = 0;
            }
          }
        }
        if (plan_ && best.clear()) {
          ++plan_steps_;
          ++counts_.two_segment;
          keep_plan = true;
        }
      }
      if (!best.clear()) ++counts_.unescaped;
      if (sent) {
        ++counts_.escapes;
        last_.escaped = true;
        last_.outcome = best;
        last_.maneuver = *sent;
        out.command = best.first;
        out.status =
            best.first.v < input.previous.v - 1e-12 ? ControlStatus::Braking : ControlStatus::Ok;
      }
    }
  }
  if (!keep_plan) plan_.reset();
  values_ = {Diagnostic{"threat", last_.threat ? 1.0 : 0.0},
             Diagnostic{"escaped", last_.escaped ? 1.0 : 0.0},
             Diagnostic{"contact_s", last_.outcome.contact_s}};
  out.diagnostics = values_;
  return out;
}

std::vector<ControllerCounter> OfnavMpc::counters() const {
  return {{"evasion_threats", counts_.threats},
          {"evasion_escapes", counts_.escapes},
          {"evasion_unescaped", counts_.unescaped},
          {"evasion_two_segment", counts_.two_segment}};
}

}  // namespace ofnav
