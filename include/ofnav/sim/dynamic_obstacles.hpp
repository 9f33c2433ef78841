// Dynamic obstacles: discs that move without reacting to the robot (paper §VIII: "linear or
// smooth random walks with speeds in 0.2-0.5 m/s").
//
// Each obstacle owns its motion model and its own random stream, so its motion depends only on
// the run seed and its index, never on what the robot does: every controller compared on a run
// seed meets exactly the same obstacles.
#pragma once

#include <memory>
#include <vector>

#include "ofnav/geometry/types.hpp"
#include "ofnav/map/distance_field.hpp"
#include "ofnav/random/rng.hpp"

namespace ofnav {

/// What the world (and, through perception, a controller) knows of an obstacle at one instant.
struct ObstacleState {
  Vec2 position{0.0, 0.0};  ///< [m]
  Vec2 velocity{0.0, 0.0};  ///< [m/s]
  double radius = 0.25;     ///< [m]
  bool present = true;      ///< false while a recorded track is absent
};

/// Constant-velocity prediction of an obstacle `t` seconds ahead (the model OFMPC assumes).
inline Vec2 predictConstantVelocity(const ObstacleState& o, double t) {
  return o.position + o.velocity * t;
}

/// One obstacle's motion. step() advances it by dt; state() is its state at the current time.
class ObstacleMotion {
 public:
  virtual ~ObstacleMotion() = default;
  virtual const ObstacleState& state() const = 0;
  virtual void step(double dt) = 0;
};

/// How moving discs bounce off the static world: they reflect off obstacles and map borders.
/// A step that would bring the disc within its radius of an obstacle (DistanceField::isClear,
/// exact) is replaced by the reflection that stays clear: the x component of the velocity
/// flipped, else the y component, else both (a head-on reversal).
class StaticWorld {
 public:
  explicit StaticWorld(const DistanceField& field) : field_(field) {}
  bool isClear(const Vec2& p, double radius) const { return field_.isClear(p, radius); }
  /// Moves `position` by velocity*dt, reflecting `velocity` as described above. When no
  /// reflection is clear either (a disc wedged in), it stays in place with its velocity reversed.
  void moveWithReflection(Vec2& position, Vec2& velocity, double radius, double dt) const;

 private:
  const DistanceField& field_;
};

/// `linear`: constant velocity, reflecting off static obstacles and the map border.
class LinearMotion final : public ObstacleMotion {
 public:
  LinearMotion(const StaticWorld& world, ObstacleState initial);
  const ObstacleState& state() const override { return state_; }
  void step(double dt) override;

 private:
  const StaticWorld& world_;
  ObstacleState state_;
};

struct RandomWalkParams {
  double speed_min = 0.2;  ///< [m/s] (paper §VIII)
  double speed_max = 0.5;  ///< [m/s] (paper §VIII)
  /// The heading turns at a rate that follows an Ornstein-Uhlenbeck process: mean 0, reversion
  /// rate turn_reversion [1/s], stationary standard deviation turn_rate_std [rad/s]. The path
  /// curves smoothly; with these defaults it keeps a turn for about 1 s.
  double turn_rate_std = 0.6;
  double turn_reversion = 1.0;
  /// The speed follows an OU process around the middle of its range, reflected at its ends.
  double speed_std = 0.08;       ///< stationary standard deviation [m/s]
  double speed_reversion = 0.5;  ///< [1/s]

  void validate() const;
};

/// `random_walk`: smooth random heading (OU turn rate) and speed kept in [speed_min, speed_max],
/// reflecting like `linear`.
class RandomWalkMotion final : public ObstacleMotion {
 public:
  RandomWalkMotion(const StaticWorld& world, ObstacleState initial, RandomWalkParams params,
                   Rng rng);
  const ObstacleState& state() const override { return state_; }
  void step(double dt) override;
  double turnRate() const { return turn_rate_; }

 private:
  const StaticWorld& world_;
  ObstacleState state_;
  RandomWalkParams params_;
  Rng rng_;
  double speed_ = 0.0;
  double heading_ = 0.0;
  double turn_rate_ = 0.0;
};

/// `waypoints`: back and forth along a polyline at constant speed (no reflection: the polyline
/// is the route).
class WaypointMotion final : public ObstacleMotion {
 public:
  /// Throws std::invalid_argument for fewer than two distinct points or a non-positive speed.
  WaypointMotion(std::vector<Vec2> waypoints, double speed, double radius,
                 double start_offset_m = 0.0);
  const ObstacleState& state() const override { return state_; }
  void step(double dt) override;

 private:
  void place();
  std::vector<Vec2> points_;
  std::vector<double> cumulative_;  ///< arc length at each vertex [m]
  double speed_;
  double s_ = 0.0;  ///< arc length travelled along the back-and-forth loop, in [0, 2L)
  ObstacleState state_;
};

}  // namespace ofnav
