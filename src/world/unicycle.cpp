#include "ofnav/world/unicycle.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "ofnav/common/validation.hpp"

namespace ofnav {

namespace {

// sin(x)/x, with its Taylor series near 0 where the quotient loses precision.
double sinc(double x) {
  if (std::abs(x) < 1e-4) return 1.0 - x * x / 6.0;
  return std::sin(x) / x;
}

}  // namespace

void UnicycleLimits::validate() const {
  validateTable(*this, "robot");
  requireInRange(v_min, -v_max, v_max, "robot", "v_min");
}

Pose2 integrateArc(const Pose2& pose, const UnicycleCommand& command, double dt) {
  const double turn = command.omega * dt;
  // The chord of the arc: length v dt sinc(turn/2), along the heading at the middle of the step.
  const double chord = command.v * dt * sinc(0.5 * turn);
  const double mid = pose.yaw + 0.5 * turn;
  return Pose2{pose.x + chord * std::cos(mid), pose.y + chord * std::sin(mid),
               wrapAngle(pose.yaw + turn)};
}

FixedTurnRollout::FixedTurnRollout(const Pose2& start, double omega, double dt)
    : position_(start.x, start.y) {
  const double turn = omega * dt;
  const double mid = start.yaw + 0.5 * turn;
  direction_ = Vec2(std::cos(mid), std::sin(mid));
  cos_turn_ = std::cos(turn);
  sin_turn_ = std::sin(turn);
  chord_per_speed_ = dt * sinc(0.5 * turn);
}

Vec2 FixedTurnRollout::step(double v) {
  position_ += (v * chord_per_speed_) * direction_;
  direction_ = Vec2(cos_turn_ * direction_.x() - sin_turn_ * direction_.y(),
                    sin_turn_ * direction_.x() + cos_turn_ * direction_.y());
  return position_;
}

UnicycleCommand applyLimits(const UnicycleCommand& desired, const UnicycleCommand& previous,
                            const UnicycleLimits& limits, double dt) {
  UnicycleCommand out;
  out.v = std::clamp(desired.v, limits.v_min, limits.v_max);
  out.omega = std::clamp(desired.omega, -limits.omega_max, limits.omega_max);
  // Eq. (8): |v_k - v_{k-1}| <= a_max dt, and the same for omega with alpha_max.
  const double dv = limits.a_max * dt;
  const double dw = limits.alpha_max * dt;
  out.v = std::clamp(out.v, previous.v - dv, previous.v + dv);
  out.omega = std::clamp(out.omega, previous.omega - dw, previous.omega + dw);
  return out;
}

}  // namespace ofnav
