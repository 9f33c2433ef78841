#include "ofnav/control/dwa.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "ofnav/common/validation.hpp"

namespace ofnav {

namespace {

constexpr const char* kGroup = "dwa";
constexpr double kPi = 3.14159265358979323846;

}  // namespace

void DwaParams::validate() const {
  validateTable(*this, kGroup);
  requireInRange(rollout_dt, 1e-3, horizon_s, kGroup, "rollout_dt");
}

Dwa::Dwa(const DistanceField& field, UnicycleLimits limits, double robot_radius, double dt,
         DwaParams params)
    : field_(field), limits_(limits), robot_radius_(robot_radius), dt_(dt), params_(params) {
  limits_.validate();
  params_.validate();
  requireInRange(robot_radius, 0.0, 100.0, kGroup, "robot_radius");
  requireInRange(dt, 1e-6, 10.0, kGroup, "dt");
  // Sized once: compute() does not allocate (obstacle_margin_ grows only past 64 obstacles,
  // once).
  candidates_.resize(static_cast<std::size_t>(params_.v_samples) *
                     static_cast<std::size_t>(params_.omega_samples));
  obstacle_margin_.reserve(64);
}

void Dwa::doReset(const ReferencePath& path) {
  path_ = path;
  progress_.reset();
  last_ = {};
  escape_turn_ = 0;
  turn_sign_ = 0;
  turn_flipped_ = false;
}

ControlResult Dwa::doCompute(const ControlInput& input) {
  const UnicycleCommand command = step(input);
  ControlStatus status = ControlStatus::Ok;
  if (last_.at_goal) {
    status = ControlStatus::AtGoal;
  } else if (last_.admissible == 0) {
    status = ControlStatus::NoValidCommand;  // braking along the current arc
  }
  values_ = {{{"admissible", static_cast<double>(last_.admissible)},
              {"admissible_moving", static_cast<double>(last_.admissible_moving)},
              {"score", last_.score},
              {"escaping", last_.escaping ? 1.0 : 0.0}}};
  return {command, status, values_};
}

UnicycleCommand Dwa::step(const ControlInput& input) {
  const Pose2& pose = input.pose;
  const Vec2 p(pose.x, pose.y);
  progress_.update(path_, p);
  const double progress_s = progress_.s();
  last_ = {};
  const UnicycleLimits& l = limits_;
  if ((path_.goal() - p).norm() < params_.goal_tolerance_m) {
    last_.at_goal = true;
    return applyLimits({0.0, 0.0}, input.previous, l, dt_);
  }
  const Window window = dynamicWindow(input.previous);
  const double static_margin = contactMargins(p, input);
  const bool turn_locked = turnLocked(p, pose.yaw);
  last_.turn_locked = turn_locked;
  rolloutSamples(input, window, static_margin, progress_s, turn_locked);
  // Nothing admissible: brake toward a stop as hard as the limits allow along the current arc
  // (the arc the previous step's admissibility was checked on). Toward 0, not v_min: a robot
  // allowed to reverse would otherwise back into whatever made every sample inadmissible.
  if (last_.admissible == 0) {
    return applyLimits({std::clamp(0.0, l.v_min, l.v_max), input.previous.omega}, input.previous, l,
                       dt_);
  }
  UnicycleCommand best = bestSample();
  // 5. Escape (ofnav's addition): the robot is at rest, every sample that moves is
  // inadmissible, and the scores keep it facing the wall it stopped at (the heading term aims
  // at the path ahead, often across a corner). Nothing in steps 1-4 can change that, so it
  // would stand until the run times out (docs/experiments/controller_studies.md). It turns on the
  // spot, at the edge of the window, toward the nearer heading from which the robot can drive
  // forward again, and keeps that direction until a moving sample wins (PythonRobotics'
  // dynamic_window_approach.py turns at full rate when stuck for the same reason; Nav2 leaves it to
  // its recovery behaviours). Turning on the spot keeps the disc where it is, so it is as safe as
  // standing: v = 0 exactly, also for a robot allowed to reverse (v_lo < 0 there, and every
  // reversing sample was just found inadmissible). While the oscillation rule holds the turn
  // direction, the escape turns that way too.
  constexpr double kAtRest = 1e-9;  // [m/s]
  if (std::abs(best.v) <= kAtRest && std::abs(input.previous.v) <= kAtRest &&
      last_.admissible_moving == 0 && l.omega_max > 0.0) {
    if (escape_turn_ == 0) {
      escape_turn_ = turn_locked ? turn_sign_ : escapeDirection(pose, static_margin, progress_s);
    }
    last_.escaping = true;
    best = {std::clamp(0.0, window.v_lo, window.v_hi),
            escape_turn_ > 0 ? window.w_hi : window.w_lo};
  } else if (std::abs(best.v) > kAtRest) {
    escape_turn_ = 0;
  }
  recordTurn(best, p, pose.yaw);
  // The window already respects the limits; applyLimits only removes rounding.
  return applyLimits(best, input.previous, l, dt_);
}

Dwa::Window Dwa::dynamicWindow(const UnicycleCommand& previous) const {
  // 1. The dynamic window (eq. 8's reachable set) within the command limits.
  const UnicycleLimits& l = limits_;
  const double v_lo = std::max(l.v_min, previous.v - l.a_max * dt_);
  const double v_hi = std::max(v_lo, std::min(l.v_max, previous.v + l.a_max * dt_));
  const double w_lo = std::max(-l.omega_max, previous.omega - l.alpha_max * dt_);
  const double w_hi = std::max(w_lo, std::min(l.omega_max, previous.omega + l.alpha_max * dt_));
  return {v_lo, v_hi, w_lo, w_hi};
}

double Dwa::contactMargins(const Vec2& p, const ControlInput& input) {
  // The margin the robot still has: once it is already inside safety_margin_m of something
  // (it brakes to a stop right at the contact it predicts, and obstacles move), a full margin
  // would call every sample, turning on the spot included, a contact in the first step, and
  // the robot would never move again (docs/experiments/controller_studies.md). Each contact test
  // uses the smaller of the margin and the gap the robot has now (less 1 nm for rounding): samples
  // that keep or widen that gap stay admissible, and none may close it. (With 0.1 mm instead, a
  // robot creeping at 3 mm/s along a wall ratcheted its gap down a tenth of a millimetre a step
  // until it touched.)
  const auto marginFor = [&](double gap_now) {
    return std::min(params_.safety_margin_m, std::max(0.0, gap_now - 1e-9));
  };
  obstacle_margin_.clear();  // capacity kept: no allocation once it has seen this many
  for (const ObstacleState& o : input.obstacles) {
    obstacle_margin_.push_back(marginFor((p - o.position).norm() - robot_radius_ - o.radius));
  }
  return marginFor(field_.obstacleDistanceBelow(p, robot_radius_ + params_.safety_margin_m + 1e-6) -
                   robot_radius_);
}

bool Dwa::turnLocked(const Vec2& p, double yaw) {
  // Oscillation (Nav2 DWB's OscillationCritic, on the turn rate): after the turn direction
  // flipped, flipping it back is not allowed until the robot has moved or turned enough.
  if (turn_flipped_ &&
      ((p - turn_anchor_).norm() >= params_.oscillation_reset_dist_m ||
       std::abs(wrapAngle(yaw - turn_anchor_yaw_)) >= params_.oscillation_reset_angle_rad)) {
    turn_flipped_ = false;
  }
  return turn_flipped_;
}

void Dwa::rolloutSamples(const ControlInput& input, const Window& window, double static_margin,
                         double progress_s, bool turn_locked) {
  const Pose2& pose = input.pose;
  const Vec2 p(pose.x, pose.y);
  const UnicycleLimits& l = limits_;
  const auto sample = [](double lo, double hi, int i, int n) {
    return n == 1 ? 0.5 * (lo + hi) : lo + (hi - lo) * i / (n - 1);
  };
  const int steps = static_cast<int>(std::ceil(params_.horizon_s / params_.rollout_dt - 1e-9));
  for (int i = 0; i < params_.v_samples; ++i) {
    const double v = sample(window.v_lo, window.v_hi, i, params_.v_samples);
    for (int j = 0; j < params_.omega_samples; ++j) {
      const double w = sample(window.w_lo, window.w_hi, j, params_.omega_samples);
      if (turn_locked && w * turn_sign_ < -1e-3) continue;  // oscillation: no turning back yet
      // 2. Roll out to the first contact (static: the exact isClear test; dynamic: the discs
      // predicted at constant velocity). The clearance term uses the field's cheap bilinear
      // clearance (scoring only; safety is the exact test).
      FixedTurnRollout rollout(pose, w, params_.rollout_dt);
      double clearance = std::numeric_limits<double>::infinity();
      Vec2 r = p;
      int contact_step = 0;  // 0: none within the horizon
      for (int k = 1; k <= steps; ++k) {
        r = rollout.step(v);
        bool contact = !field_.isClear(r, robot_radius_ + static_margin);
        double c = field_.clearanceAt(r) - robot_radius_;
        for (std::size_t i = 0; i < input.obstacles.size(); ++i) {
          const ObstacleState& o = input.obstacles[i];
          if (!o.present) continue;
          const double gap = (r - predictConstantVelocity(o, k * params_.rollout_dt)).norm() -
                             robot_radius_ - o.radius;
          contact = contact || gap <= obstacle_margin_[i];
          c = std::min(c, gap);
        }
        if (contact) {
          contact_step = k;
          break;
        }
        clearance = std::min(clearance, c);
      }
      // Admissible (Fox): the robot can still stop before the first contact along the arc,
      // v <= sqrt(2 a_max dist(v, omega)); a contact in the first step is never admissible.
      if (contact_step > 0) {
        // The discrete brake (v falls by a_max dt per control period) runs up to v dt farther
        // than v^2 / (2 a_max).
        const double dist = v * (contact_step - 1) * params_.rollout_dt - v * dt_;
        if (contact_step == 1 || dist <= 0.0 || v > std::sqrt(2.0 * l.a_max * dist)) continue;
      }
      clearance = std::max(clearance, 0.0);
      ++last_.admissible;
      if (v != 0.0) ++last_.admissible_moving;
      // 3. The score's terms, each in [0, 1] before the window normalisation of step 4.
      const int reached = contact_step > 0 ? contact_step : steps;
      const double yaw_end = pose.yaw + w * params_.rollout_dt * reached;
      const auto end_proj =
          path_.project(r, progress_s - PathProgress::kBehindM,
                        progress_s + PathProgress::kAheadM + v * params_.horizon_s);
      const Vec2 target = path_.pointAt(end_proj.s + params_.lookahead_m);
      const Vec2 to_target = target - r;
      const double heading_error =
          to_target.squaredNorm() > 1e-12
              ? std::abs(wrapAngle(std::atan2(to_target.y(), to_target.x()) - yaw_end))
              : 0.0;
      Candidate& cand = candidates_[static_cast<std::size_t>(last_.admissible - 1)];
      cand.command = {v, w};
      cand.terms = {1.0 - heading_error / kPi,
                    std::min(clearance, params_.clearance_cap_m) / params_.clearance_cap_m,
                    l.v_max > 0.0 ? v / l.v_max : 0.0,
                    1.0 - std::min(end_proj.distance, params_.path_scale_m) / params_.path_scale_m};
    }
  }
}

UnicycleCommand Dwa::bestSample() {
  // 4. Fox's normalisation: each term is rescaled to [0, 1] over the admissible samples, so a
  // term that barely varies inside the small window (the speed, at 0.05 m/s per step) still
  // counts.
  const auto n = static_cast<std::size_t>(last_.admissible);
  std::array<double, 4> lo, hi;
  lo.fill(std::numeric_limits<double>::infinity());
  hi.fill(-std::numeric_limits<double>::infinity());
  for (std::size_t c = 0; c < n; ++c) {
    for (std::size_t t = 0; t < 4; ++t) {
      lo[t] = std::min(lo[t], candidates_[c].terms[t]);
      hi[t] = std::max(hi[t], candidates_[c].terms[t]);
    }
  }
  const std::array<double, 4> weight{params_.w_heading, params_.w_clearance, params_.w_velocity,
                                     params_.w_path};
  double best_score = -std::numeric_limits<double>::infinity();
  UnicycleCommand best{};
  for (std::size_t c = 0; c < n; ++c) {
    double score = 0.0;
    for (std::size_t t = 0; t < 4; ++t) {
      const double range = hi[t] - lo[t];
      // A term equal over the window does not discriminate (and scores 0 for everyone).
      if (range > 1e-12) score += weight[t] * (candidates_[c].terms[t] - lo[t]) / range;
    }
    if (score > best_score) {  // strict: ties keep the first sample
      best_score = score;
      best = candidates_[c].command;
    }
  }
  last_.score = best_score;
  return best;
}

void Dwa::recordTurn(const UnicycleCommand& chosen, const Vec2& p, double yaw) {
  const int sign = chosen.omega > 1e-3 ? 1 : (chosen.omega < -1e-3 ? -1 : 0);
  if (sign == 0) return;
  if (turn_sign_ != 0 && sign != turn_sign_) {
    turn_flipped_ = true;
    turn_anchor_ = p;
    turn_anchor_yaw_ = yaw;
  }
  turn_sign_ = sign;
}

int Dwa::escapeDirection(const Pose2& pose, double static_margin, double progress_s) const {
  // The heading nearest the current one (5 deg steps, either way, up to 180 deg) from which a
  // short forward move, one cell, widens the robot's static gap or keeps it above the margin.
  const Vec2 p(pose.x, pose.y);
  const double gap_now = field_.obstacleDistance(p) - robot_radius_;
  const double probe = field_.resolution();
  const auto opens = [&](double yaw) {
    const Vec2 q = p + probe * Vec2(std::cos(yaw), std::sin(yaw));
    const double gap = field_.obstacleDistance(q) - robot_radius_;
    return gap > static_margin && (gap >= params_.safety_margin_m || gap > gap_now);
  };
  // Ties, and no opening at all, go to the side of the path ahead.
  const Vec2 target = path_.pointAt(progress_s + params_.lookahead_m) - p;
  const double toward = wrapAngle(std::atan2(target.y(), target.x()) - pose.yaw);
  const int preferred = toward >= 0.0 ? 1 : -1;
  constexpr double kStep = 5.0 * kPi / 180.0;
  for (int k = 1; k <= 36; ++k) {
    if (opens(pose.yaw + preferred * k * kStep)) return preferred;
    if (opens(pose.yaw - preferred * k * kStep)) return -preferred;
  }
  return preferred;
}

}  // namespace ofnav
