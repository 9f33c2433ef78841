#include "ofnav/world/dynamic_obstacles.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "ofnav/common/validation.hpp"

namespace ofnav {

namespace {

void requireRange(double value, double lo, double hi, const char* field) {
  requireInRange(value, lo, hi, "random_walk", field);
}

// Exact discretisation of an Ornstein-Uhlenbeck process x' = -k x dt + ... with stationary
// standard deviation sigma, over a step dt: x <- x e^{-k dt} + sigma sqrt(1 - e^{-2 k dt}) N.
double ouStep(double x, double mean, double sigma, double k, double dt, Rng& rng) {
  const double decay = std::exp(-k * dt);
  return mean + (x - mean) * decay + sigma * std::sqrt(1.0 - decay * decay) * rng.normal();
}

}  // namespace

std::string_view toString(ObstacleReaction reaction) {
  switch (reaction) {
    case ObstacleReaction::None:
      return "none";
    case ObstacleReaction::Reflect:
      return "reflect";
    case ObstacleReaction::Yield:
      return "yield";
  }
  return "none";
}

std::optional<ObstacleReaction> obstacleReactionFromString(std::string_view name) {
  for (const ObstacleReaction r :
       {ObstacleReaction::None, ObstacleReaction::Reflect, ObstacleReaction::Yield}) {
    if (toString(r) == name) return r;
  }
  return std::nullopt;
}

ObstacleReaction checkedReaction(ObstacleReaction reaction) {
  switch (reaction) {
    case ObstacleReaction::None:
    case ObstacleReaction::Reflect:
    case ObstacleReaction::Yield:
      return reaction;
  }
  // A value cast from an integer: toString would print it as "none" and the motion would treat
  // it as one of the others, so refuse it instead.
  throw std::invalid_argument("reaction: " + std::to_string(static_cast<int>(reaction)) +
                              " is not none, reflect or yield");
}

bool stepRunsIntoRobot(const Vec2& from, const Vec2& to, double radius, const RobotDisc& robot) {
  // Contact as the episode's collision check computes it, so the two can never disagree.
  const double after = (to - robot.center).norm();
  return after - robot.radius - radius < 0.0 && after < (from - robot.center).norm();
}

void StaticWorld::moveWithReflection(Vec2& position, Vec2& velocity, double radius, double dt,
                                     const RobotDisc* robot) const {
  const Vec2 candidates[4] = {velocity, Vec2(-velocity.x(), velocity.y()),
                              Vec2(velocity.x(), -velocity.y()), -velocity};
  for (const Vec2& v : candidates) {
    const Vec2 next = position + v * dt;
    if (isClear(next, radius) && !(robot && stepRunsIntoRobot(position, next, radius, *robot))) {
      position = next;
      velocity = v;
      return;
    }
  }
  velocity = -velocity;  // wedged: wait one step, facing back
}

namespace {

struct ReactingStep {
  Vec2 measured_velocity;  ///< what a perfect sensor reports after the step
  bool waited = false;     ///< a yielding disc stood instead of running into the robot
};

/// One step of a disc with `reaction` (ObstacleReaction): moves `position` and may turn
/// `velocity` (the velocity it moves with). The one place Linear and RandomWalk motions react.
ReactingStep reactingStep(const StaticWorld& world, ObstacleReaction reaction,
                          const RobotDisc* robot, Vec2& position, Vec2& velocity, double radius,
                          double dt) {
  const RobotDisc* seen = reaction == ObstacleReaction::None ? nullptr : robot;
  if (reaction == ObstacleReaction::Yield && seen &&
      stepRunsIntoRobot(position, position + velocity * dt, radius, *seen)) {
    return {Vec2(0.0, 0.0), true};  // standing: what a perfect sensor measures
  }
  const Vec2 before = position;
  world.moveWithReflection(position, velocity, radius, dt, seen);
  // A yielding disc wedged between a wall and the robot stands too.
  const bool stood = reaction == ObstacleReaction::Yield && position == before;
  return {stood ? Vec2(0.0, 0.0) : velocity, false};
}

}  // namespace

LinearMotion::LinearMotion(const StaticWorld& world, ObstacleState initial,
                           ObstacleReaction reaction)
    : world_(world),
      state_(initial),
      velocity_(initial.velocity),
      reaction_(checkedReaction(reaction)) {}

void LinearMotion::advance(double dt, const RobotDisc* robot) {
  state_.velocity =
      reactingStep(world_, reaction_, robot, state_.position, velocity_, state_.radius, dt)
          .measured_velocity;
}

void RandomWalkParams::validate() const {
  requireRange(speed_min, 0.0, 10.0, "speed_min");
  requireRange(speed_max, speed_min, 10.0, "speed_max");
  validateTable(*this, "random_walk");
}

RandomWalkMotion::RandomWalkMotion(const StaticWorld& world, ObstacleState initial,
                                   RandomWalkParams params, Rng rng, ObstacleReaction reaction)
    : world_(world),
      reaction_(checkedReaction(reaction)),
      state_(initial),
      params_(params),
      rng_(rng) {
  params_.validate();
  const double s = state_.velocity.norm();
  speed_ = std::clamp(s > 0.0 ? s : 0.5 * (params_.speed_min + params_.speed_max),
                      params_.speed_min, params_.speed_max);
  heading_ = s > 0.0 ? std::atan2(state_.velocity.y(), state_.velocity.x())
                     : rng_.uniform(-3.14159265358979323846, 3.14159265358979323846);
  state_.velocity = speed_ * Vec2(std::cos(heading_), std::sin(heading_));
}

void RandomWalkMotion::advance(double dt, const RobotDisc* robot) {
  turn_rate_ = ouStep(turn_rate_, 0.0, params_.turn_rate_std, params_.turn_reversion, dt, rng_);
  const double lo = params_.speed_min, hi = params_.speed_max;
  speed_ = ouStep(speed_, 0.5 * (lo + hi), params_.speed_std, params_.speed_reversion, dt, rng_);
  // Reflect at the ends of the range (repeatedly, for a large step), so the speed stays inside.
  for (int i = 0; i < 8 && (speed_ < lo || speed_ > hi); ++i) {
    speed_ = speed_ < lo ? 2 * lo - speed_ : 2 * hi - speed_;
  }
  speed_ = std::clamp(speed_, lo, hi);
  heading_ = wrapAngle(heading_ + turn_rate_ * dt);
  Vec2 v = speed_ * Vec2(std::cos(heading_), std::sin(heading_));
  const ReactingStep s =
      reactingStep(world_, reaction_, robot, state_.position, v, state_.radius, dt);
  // A reflection turns the heading with the velocity (a disc that waited keeps its heading).
  if (!s.waited) heading_ = std::atan2(v.y(), v.x());
  state_.velocity = s.measured_velocity;
}

WaypointMotion::WaypointMotion(std::vector<Vec2> waypoints, double speed, double radius,
                               double start_offset_m)
    : points_(std::move(waypoints)), speed_(speed) {
  if (!(std::isfinite(speed) && speed > 0.0)) {
    throw std::invalid_argument("waypoints: speed must be positive, got " + std::to_string(speed));
  }
  cumulative_.push_back(0.0);
  for (std::size_t i = 1; i < points_.size(); ++i) {
    cumulative_.push_back(cumulative_.back() + (points_[i] - points_[i - 1]).norm());
  }
  if (points_.size() < 2 || !(cumulative_.back() > 0.0) || !std::isfinite(cumulative_.back())) {
    throw std::invalid_argument("waypoints: need at least two distinct finite points");
  }
  state_.radius = radius;
  s_ = std::fmod(std::max(start_offset_m, 0.0), 2.0 * cumulative_.back());
  place();
}

void WaypointMotion::advance(double dt, const RobotDisc* /*robot*/) {
  s_ = std::fmod(s_ + speed_ * dt, 2.0 * cumulative_.back());
  place();
}

void WaypointMotion::place() {
  const double total = cumulative_.back();
  const bool back = s_ > total;
  const double along = back ? 2.0 * total - s_ : s_;
  // The segment containing `along`.
  const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), along);
  const std::size_t i = std::min<std::size_t>(
      std::max<std::ptrdiff_t>(it - cumulative_.begin(), 1) - 1, points_.size() - 2);
  const double seg = cumulative_[i + 1] - cumulative_[i];
  const double t = seg > 0.0 ? (along - cumulative_[i]) / seg : 0.0;
  state_.position = points_[i] + (points_[i + 1] - points_[i]) * t;
  const Vec2 dir = seg > 0.0 ? Vec2((points_[i + 1] - points_[i]) / seg) : Vec2(0.0, 0.0);
  state_.velocity = (back ? -speed_ : speed_) * dir;
}

}  // namespace ofnav
