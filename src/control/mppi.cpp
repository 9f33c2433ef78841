#include "ofnav/control/mppi.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "ofnav/common/validation.hpp"

namespace ofnav {

namespace {

constexpr const char* kGroup = "mppi";
constexpr float kTwoPi = 6.28318530717958647692f;

// Nav2's Savitzky-Golay smoother: quadratic, 9 points (4 before, 4 after).
constexpr std::array<float, 9> kSavitzkyGolay{-21.0f / 231, 14.0f / 231, 39.0f / 231,
                                              54.0f / 231,  59.0f / 231, 54.0f / 231,
                                              39.0f / 231,  14.0f / 231, -21.0f / 231};

// Smooths `seq` in place with the last four sent commands before it and its own last value
// repeated after it; the last entry stays as it is (as in Nav2). `scratch` is seq-sized.
void savitzkyGolay(Eigen::ArrayXf& seq, const std::array<float, 4>& history,
                   Eigen::ArrayXf& scratch) {
  const Eigen::Index n = seq.size();
  scratch = seq;
  const auto at = [&](Eigen::Index i) {  // the sequence extended by history and its last value
    if (i < 0) return history[static_cast<std::size_t>(4 + i)];
    return scratch(std::min(i, n - 1));
  };
  for (Eigen::Index i = 0; i + 1 < n; ++i) {
    float s = 0.0f;
    for (int k = -4; k <= 4; ++k) s += kSavitzkyGolay[static_cast<std::size_t>(k + 4)] * at(i + k);
    seq(i) = s;
  }
}

}  // namespace

void MppiParams::validate() const {
  validateTable(*this, kGroup);
  requireInRange(path_spacing_m, 1e-3, local_path_length_m, kGroup, "path_spacing_m");
}

Mppi::Mppi(const DistanceField& field, UnicycleLimits limits, double robot_radius, double dt,
           std::uint64_t seed, MppiParams params)
    : field_(field),
      limits_(limits),
      robot_radius_(robot_radius),
      dt_(dt),
      seed_(seed),
      params_(params),
      rng_(seed),
      clearance_(field) {
  limits_.validate();
  params_.validate();
  requireInRange(robot_radius, 0.0, 100.0, kGroup, "robot_radius");
  requireInRange(dt, 1e-6, 10.0, kGroup, "dt");
  if (std::abs(dt - params_.model_dt) > 1e-9) {
    throw std::invalid_argument("mppi: the control period dt = " + std::to_string(dt) +
                                " s differs from model_dt = " + std::to_string(params_.model_dt) +
                                " s; the warm start shifts the sequence by one model step");
  }
  // Everything is sized here: compute() does not allocate.
  const Eigen::Index batch = params_.batch_size;
  const Eigen::Index steps = params_.time_steps;
  seq_v_.setZero(steps);
  seq_w_.setZero(steps);
  smooth_v_.setZero(steps);
  smooth_w_.setZero(steps);
  noise_v_.setZero(batch, steps);
  noise_w_.setZero(batch, steps);
  control_v_.setZero(batch, steps);
  control_w_.setZero(batch, steps);
  uniform_a_.setZero(batch * steps);
  uniform_b_.setZero(batch * steps);
  traj_.resize(batch, steps);
  costs_.setZero(batch);
  weights_.setZero(batch);
  work_.resize(batch);
  const auto capacity =
      static_cast<Eigen::Index>(std::ceil(params_.local_path_length_m / params_.path_spacing_m)) +
      2;
  local_path_.x.setZero(capacity);
  local_path_.y.setZero(capacity);
  local_path_.arc.setZero(capacity);
  local_path_.valid.assign(static_cast<std::size_t>(capacity), 1);
}

void Mppi::resetSequence() {
  seq_v_.setZero();
  seq_w_.setZero();
}

void Mppi::doReset(const ReferencePath& path) {
  path_ = path;
  progress_.reset();
  last_ = {};
  resetSequence();
  history_v_.fill(0.0f);
  history_w_.fill(0.0f);
  rng_ = Rng(seed_);
}

void Mppi::sampleNoise() {
  // Two 24-bit uniforms in (0, 1) from each 64-bit draw, then Box-Muller on whole arrays: each
  // pair gives one v noise and one omega noise.
  const Eigen::Index n = uniform_a_.size();
  constexpr float kScale = 1.0f / 16777216.0f;  // 2^-24
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::uint64_t bits = rng_.next();
    uniform_a_(i) = (static_cast<float>(bits >> 40) + 0.5f) * kScale;
    uniform_b_(i) = (static_cast<float>((bits >> 16) & 0xFFFFFFu) + 0.5f) * kScale;
  }
  uniform_a_ = (-2.0f * uniform_a_.log()).sqrt();
  uniform_b_ *= kTwoPi;
  Eigen::Map<Eigen::ArrayXf> nv(noise_v_.data(), n), nw(noise_w_.data(), n);
  nv = uniform_a_ * uniform_b_.cos() * static_cast<float>(params_.vx_std);
  nw = uniform_a_ * uniform_b_.sin() * static_cast<float>(params_.wz_std);
}

void Mppi::rollout(const Pose2& pose, const UnicycleCommand& previous) {
  const UnicycleLimits& l = limits_;
  const auto dt = static_cast<float>(params_.model_dt);
  const auto dv = static_cast<float>(l.a_max * params_.model_dt);
  const auto dw = static_cast<float>(l.alpha_max * params_.model_dt);
  const auto v_min = static_cast<float>(l.v_min), v_max = static_cast<float>(l.v_max);
  const auto u_min = static_cast<float>(std::min(params_.vx_min, l.v_min));
  const auto w_max = static_cast<float>(l.omega_max);
  mppi::Trajectories& tr = traj_;
  for (Eigen::Index t = 0; t < tr.steps(); ++t) {
    // The noised controls, bounded.
    control_v_.col(t) = (noise_v_.col(t) + seq_v_(t)).max(u_min).min(v_max);
    control_w_.col(t) = (noise_w_.col(t) + seq_w_(t)).max(-w_max).min(w_max);
    // The applied velocities follow them within the acceleration limits (eq. 8) and the
    // robot's velocity limits. Positions move along the mid-step heading: the chord of the arc.
    const bool first = t == 0;
    const Eigen::Index p = first ? 0 : t - 1;
    if (first) {
      const auto v0 = static_cast<float>(previous.v), w0 = static_cast<float>(previous.omega);
      tr.vx.col(0) = (v0 + (control_v_.col(0) - v0).max(-dv).min(dv)).max(v_min);
      tr.wz.col(0) = w0 + (control_w_.col(0) - w0).max(-dw).min(dw);
      tr.yaw.col(0) = static_cast<float>(pose.yaw) + 0.5f * dt * tr.wz.col(0);
      tr.x.col(0) = static_cast<float>(pose.x) + dt * tr.vx.col(0) * tr.yaw.col(0).cos();
      tr.y.col(0) = static_cast<float>(pose.y) + dt * tr.vx.col(0) * tr.yaw.col(0).sin();
    } else {
      tr.vx.col(t) =
          (tr.vx.col(p) + (control_v_.col(t) - tr.vx.col(p)).max(-dv).min(dv)).max(v_min);
      tr.wz.col(t) = tr.wz.col(p) + (control_w_.col(t) - tr.wz.col(p)).max(-dw).min(dw);
      tr.yaw.col(t) = tr.yaw.col(p) + 0.5f * dt * tr.wz.col(t);
      tr.x.col(t) = tr.x.col(p) + dt * tr.vx.col(t) * tr.yaw.col(t).cos();
      tr.y.col(t) = tr.y.col(p) + dt * tr.vx.col(t) * tr.yaw.col(t).sin();
    }
    tr.yaw.col(t) += 0.5f * dt * tr.wz.col(t);
  }
}

void Mppi::buildLocalPath(std::span<const ObstacleState> obstacles) {
  mppi::LocalPath& lp = local_path_;
  const double s0 = progress_.s();
  const double end = std::min(path_.length(), s0 + params_.local_path_length_m);
  const auto capacity = static_cast<int>(lp.x.size());
  lp.size = 0;
  for (int i = 0; i < capacity; ++i) {
    double s = s0 + i * params_.path_spacing_m;
    const bool last = s >= end - 1e-9;
    if (last) s = end;
    const Vec2 q = path_.pointAt(s);
    lp.x(i) = static_cast<float>(q.x());
    lp.y(i) = static_cast<float>(q.y());
    lp.arc(i) = static_cast<float>(s - s0);
    // Invalid where the robot disc would overlap an obstacle disc as it is now (Nav2: a plan
    // pose in collision in the current costmap).
    bool valid = true;
    for (const ObstacleState& o : obstacles) {
      if (o.present && (q - o.position).norm() < robot_radius_ + o.radius) valid = false;
    }
    lp.valid[static_cast<std::size_t>(i)] = valid ? 1 : 0;
    lp.size = i + 1;
    if (last) break;
  }
}

void Mppi::scoreBatch(const Pose2& pose, std::span<const ObstacleState> obstacles) {
  costs_.setZero();
  mppi::CriticData data{
      work_,        traj_,         local_path_,      field_,       clearance_,     obstacles,
      limits_,      robot_radius_, params_.model_dt, path_.goal(), goal_distance_, remaining_path_,
      std::nullopt, false};
  mppi::constraintCritic(params_.constraint, data, costs_);
  mppi::goalCritic(params_.goal, data, costs_);
  mppi::pathFollowCritic(params_.path_follow, data, costs_);
  mppi::pathAlignCritic(params_.path_align, data, costs_);
  mppi::pathAngleCritic(params_.path_angle, pose, data, costs_);
  mppi::obstaclesCritic(params_.obstacles, data, costs_);
  mppi::preferForwardCritic(params_.prefer_forward, data, costs_);
  last_.all_collide = data.fail;
}

bool Mppi::sequenceCollides(const Pose2& pose, std::span<const ObstacleState> obstacles) const {
  // The sequence is already within the limits (constrainSequence); roll it out on exact arcs in
  // double precision and test the robot disc exactly.
  const int steps = std::min(
      static_cast<int>(seq_v_.size()),
      static_cast<int>(std::ceil(params_.collision_lookahead_time_s / params_.model_dt - 1e-9)));
  Pose2 q = pose;
  for (int t = 0; t < steps; ++t) {
    q = integrateArc(q, {std::max<double>(seq_v_(t), limits_.v_min), seq_w_(t)}, params_.model_dt);
    const Vec2 c(q.x, q.y);
    if (!field_.isClear(c, robot_radius_)) return true;
    const double time = (t + 1) * params_.model_dt;
    for (const ObstacleState& o : obstacles) {
      if (o.present && (c - predictConstantVelocity(o, time)).norm() < robot_radius_ + o.radius) {
        return true;
      }
    }
  }
  return false;
}

void Mppi::constrainSequence(const UnicycleCommand& previous) {
  // The box of the controls, then the acceleration chain from the previous command. The chain
  // runs on the applied velocity (a v control below v_min is applied as v_min), so the
  // sequence may dip one acceleration step below it: a request to brake.
  const UnicycleLimits& l = limits_;
  const auto dv = static_cast<float>(l.a_max * params_.model_dt);
  const auto dw = static_cast<float>(l.alpha_max * params_.model_dt);
  const auto v_min = static_cast<float>(l.v_min);
  const auto u_min = static_cast<float>(std::min(params_.vx_min, l.v_min));
  auto v_last = static_cast<float>(previous.v), w_last = static_cast<float>(previous.omega);
  for (Eigen::Index t = 0; t < seq_v_.size(); ++t) {
    float v = std::clamp(seq_v_(t), u_min, static_cast<float>(l.v_max));
    float w =
        std::clamp(seq_w_(t), static_cast<float>(-l.omega_max), static_cast<float>(l.omega_max));
    v = v_last + std::clamp(v - v_last, -dv, dv);
    w = w_last + std::clamp(w - w_last, -dw, dw);
    seq_v_(t) = v;
    seq_w_(t) = w_last = w;
    v_last = std::max(v, v_min);
  }
}

void Mppi::updateSequence(const UnicycleCommand& previous) {
  // The control-cost term of the information-theoretic update, on the bounded noise.
  const auto gamma_v = static_cast<float>(params_.gamma / (params_.vx_std * params_.vx_std));
  const auto gamma_w = static_cast<float>(params_.gamma / (params_.wz_std * params_.wz_std));
  for (Eigen::Index t = 0; t < seq_v_.size(); ++t) {
    costs_ += gamma_v * seq_v_(t) * (control_v_.col(t) - seq_v_(t)) +
              gamma_w * seq_w_(t) * (control_w_.col(t) - seq_w_(t));
  }
  last_.min_cost = costs_.minCoeff();
  weights_ =
      (-(costs_ - static_cast<float>(last_.min_cost)) / static_cast<float>(params_.temperature))
          .exp();
  weights_ /= weights_.sum();
  for (Eigen::Index t = 0; t < seq_v_.size(); ++t) {
    seq_v_(t) = (control_v_.col(t) * weights_).sum();
    seq_w_(t) = (control_w_.col(t) * weights_).sum();
  }
  if (params_.savitzky_golay && seq_v_.size() > 20) {
    savitzkyGolay(seq_v_, history_v_, smooth_v_);
    savitzkyGolay(seq_w_, history_w_, smooth_w_);
  }
  constrainSequence(previous);
}

UnicycleCommand Mppi::send(const UnicycleCommand& command) {
  // The Savitzky-Golay filter's history: the last four commands sent.
  history_v_ = {history_v_[1], history_v_[2], history_v_[3], static_cast<float>(command.v)};
  history_w_ = {history_w_[1], history_w_[2], history_w_[3], static_cast<float>(command.omega)};
  return command;
}

ControlResult Mppi::doCompute(const ControlInput& input) {
  const UnicycleCommand command = step(input);
  ControlStatus status = ControlStatus::Ok;
  if (last_.at_goal) {
    status = ControlStatus::AtGoal;
  } else if (last_.braking) {
    status = ControlStatus::NoValidCommand;  // no valid sequence after the retries
  }
  values_ = {{{"iterations", static_cast<double>(last_.iterations)},
              {"min_cost", last_.min_cost},
              {"all_collide", last_.all_collide ? 1.0 : 0.0},
              {"optimal_collides", last_.optimal_collides ? 1.0 : 0.0}}};
  return {command, status, values_};
}

UnicycleCommand Mppi::step(const ControlInput& input) {
  const Pose2& pose = input.pose;
  const Vec2 p(pose.x, pose.y);
  progress_.update(path_, p);
  last_ = {};
  goal_distance_ = (path_.goal() - p).norm();
  remaining_path_ = std::max(0.0, path_.length() - progress_.s());
  if (goal_distance_ < params_.goal_tolerance_m) {
    last_.at_goal = true;
    return applyLimits({0.0, 0.0}, input.previous, limits_, dt_);
  }
  buildLocalPath(input.obstacles);

  for (int attempt = 0; attempt <= params_.retry_attempt_limit; ++attempt) {
    for (int it = 0; it < params_.iteration_count; ++it) {
      sampleNoise();
      rollout(pose, input.previous);
      scoreBatch(pose, input.obstacles);
      updateSequence(input.previous);
      ++last_.iterations;
    }
    last_.optimal_collides = !last_.all_collide && params_.validate_optimal_trajectory &&
                             sequenceCollides(pose, input.obstacles);
    if (!last_.all_collide && !last_.optimal_collides) break;
    resetSequence();  // Nav2's fallback: start over from a zero sequence
  }
  if (last_.all_collide || last_.optimal_collides) {
    // No valid sequence: brake towards rest as hard as the limits allow along the current arc.
    last_.braking = true;
    resetSequence();
    return send(applyLimits({std::clamp(0.0, limits_.v_min, limits_.v_max), input.previous.omega},
                            input.previous, limits_, dt_));
  }

  const UnicycleCommand command =
      send(applyLimits({seq_v_(0), seq_w_(0)}, input.previous, limits_, dt_));
  // Warm start: the next cycle starts from this sequence shifted by one step (the last entry
  // repeated).
  const Eigen::Index n = seq_v_.size();
  for (Eigen::Index t = 0; t + 1 < n; ++t) {
    seq_v_(t) = seq_v_(t + 1);
    seq_w_(t) = seq_w_(t + 1);
  }
  return command;
}

}  // namespace ofnav
