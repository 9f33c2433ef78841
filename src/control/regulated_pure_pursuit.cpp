#include "ofnav/control/regulated_pure_pursuit.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ofnav/common/validation.hpp"
#include "ofnav/world/dynamic_obstacles.hpp"

namespace ofnav {

namespace {

constexpr const char* kGroup = "rpp";

}  // namespace

void RegulatedPurePursuitParams::validate() const {
  validateTable(*this, kGroup);
  requireInRange(max_lookahead_dist, min_lookahead_dist, 100.0, kGroup, "max_lookahead_dist");
}

RegulatedPurePursuit::RegulatedPurePursuit(const DistanceField& field, UnicycleLimits limits,
                                           double robot_radius, double dt,
                                           RegulatedPurePursuitParams params)
    : field_(field), limits_(limits), robot_radius_(robot_radius), dt_(dt), params_(params) {
  limits_.validate();
  params_.validate();
  requireInRange(robot_radius, 0.0, 100.0, kGroup, "robot_radius");
  requireInRange(dt, 1e-6, 10.0, kGroup, "dt");
}

void RegulatedPurePursuit::doReset(const ReferencePath& path) {
  path_ = path;
  progress_.reset();
  last_ = {};
}

bool RegulatedPurePursuit::collisionAhead(const ControlInput& input,
                                          const UnicycleCommand& u) const {
  // Nav2's isCollisionImminent: the command held for the allowed time, checked at every step
  // (Nav2 steps by one costmap cell; dt here is 0.05 s, 5 cm at 1 m/s, finer than a cell).
  const int steps =
      static_cast<int>(std::ceil(params_.max_allowed_time_to_collision_up_to_carrot / dt_ - 1e-9));
  FixedTurnRollout rollout(input.pose, u.omega, dt_);
  for (int k = 1; k <= steps; ++k) {
    const Vec2 r = rollout.step(u.v);
    if (!field_.isClear(r, robot_radius_)) return true;
    if (!params_.check_dynamic_obstacles) continue;
    for (const ObstacleState& o : input.obstacles) {
      if (!o.present) continue;
      const double contact = robot_radius_ + o.radius;
      if ((r - predictConstantVelocity(o, k * dt_)).squaredNorm() < contact * contact) return true;
    }
  }
  return false;
}

ControlResult RegulatedPurePursuit::doCompute(const ControlInput& input) {
  const UnicycleCommand command = step(input);
  ControlStatus status = ControlStatus::Ok;
  if (last_.at_goal) {
    status = ControlStatus::AtGoal;
  } else if (last_.collision_ahead) {
    status = ControlStatus::Braking;  // step 4
  }
  values_ = {{{"lookahead_m", last_.lookahead_m},
              {"curvature", last_.curvature},
              {"rotating_to_heading", last_.rotating_to_heading ? 1.0 : 0.0}}};
  return {command, status, values_};
}

UnicycleCommand RegulatedPurePursuit::step(const ControlInput& input) {
  const Pose2& pose = input.pose;
  const Vec2 p(pose.x, pose.y);
  progress_.update(path_, p);
  const double progress_s = progress_.s();
  last_ = {};
  const double d_goal = (path_.goal() - p).norm();
  if (d_goal < params_.goal_tolerance_m) {
    last_.at_goal = true;
    return applyLimits({0.0, 0.0}, input.previous, limits_, dt_);
  }

  // 1. Look-ahead and carrot.
  const double lookahead = params_.use_velocity_scaled_lookahead_dist
                               ? std::clamp(std::abs(input.previous.v) * params_.lookahead_time,
                                            params_.min_lookahead_dist, params_.max_lookahead_dist)
                               : params_.lookahead_dist;
  const Vec2 carrot = path_.pointAt(progress_s + lookahead);
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  const Vec2 d = carrot - p;
  const double x = c * d.x() + s * d.y(), y = -s * d.x() + c * d.y();
  const double l2 = x * x + y * y;
  const double curvature = l2 > 1e-12 ? 2.0 * y / l2 : 0.0;
  last_.lookahead_m = lookahead;
  last_.carrot = carrot;
  last_.curvature = curvature;

  UnicycleCommand desired;
  const double angle_to_carrot = std::atan2(y, x);
  if (params_.use_rotate_to_heading &&
      std::abs(angle_to_carrot) > params_.rotate_to_heading_min_angle) {
    // 2. Rotate to heading in place.
    last_.rotating_to_heading = true;
    const double w = std::min(params_.rotate_to_heading_angular_vel, limits_.omega_max);
    desired = {0.0, std::copysign(w, angle_to_carrot)};
  } else {
    // 3. Regulated linear velocity.
    double v = params_.desired_linear_vel;
    double curvature_v = v, cost_v = v;
    if (params_.use_regulated_linear_velocity_scaling && std::abs(curvature) > 1e-12) {
      const double radius = 1.0 / std::abs(curvature);
      if (radius < params_.regulated_linear_scaling_min_radius) {
        curvature_v = v * radius / params_.regulated_linear_scaling_min_radius;
      }
    }
    if (params_.use_cost_regulated_linear_velocity_scaling) {
      const double clearance =
          std::max(0.0, field_.obstacleDistanceBelow(p, robot_radius_ + params_.cost_scaling_dist) -
                            robot_radius_);
      if (clearance < params_.cost_scaling_dist) {
        cost_v = v * params_.cost_scaling_gain * clearance / params_.cost_scaling_dist;
      }
    }
    v = std::min(curvature_v, cost_v);
    if (params_.use_regulated_linear_velocity_scaling ||
        params_.use_cost_regulated_linear_velocity_scaling) {
      v = std::max(v, params_.regulated_linear_scaling_min_speed);
    }
    // Approach: remaining path length (Nav2 uses the distance along the transformed plan).
    const double remaining = std::max(0.0, path_.length() - progress_s);
    if (params_.approach_velocity_scaling_dist > 0.0 &&
        remaining < params_.approach_velocity_scaling_dist) {
      const double scaled = v * remaining / params_.approach_velocity_scaling_dist;
      v = std::min(v, std::max(scaled, params_.min_approach_linear_velocity));
    }
    v = std::clamp(v, limits_.v_min, limits_.v_max);
    // Keep the pursuit arc reachable at omega_max.
    if (std::abs(curvature) * v > limits_.omega_max) v = limits_.omega_max / std::abs(curvature);
    desired = {v, std::clamp(v * curvature, -limits_.omega_max, limits_.omega_max)};
  }
  UnicycleCommand u = applyLimits(desired, input.previous, limits_, dt_);
  // 4. Collision ahead: stop (as fast as the limits allow), keep turning as commanded.
  if (u.v > 0.0 && collisionAhead(input, u)) {
    last_.collision_ahead = true;
    u = applyLimits({0.0, desired.omega}, input.previous, limits_, dt_);
  }
  return u;
}

}  // namespace ofnav
