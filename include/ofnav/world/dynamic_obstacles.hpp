// Dynamic obstacles: discs moving on their own models (paper §VIII: "linear or smooth random
// walks with speeds in 0.2-0.5 m/s"), optionally reacting to the robot on contact.
//
// Each obstacle owns its motion model and its own random stream. With the default reaction
// (none) its motion depends only on the run seed and its index, never on what the robot does:
// every controller compared on a run seed meets exactly the same obstacles. A reacting obstacle
// (ObstacleReaction::Reflect or Yield) starts from the same state on the same run seed, and its
// random stream is the same, but where it goes then depends on where the robot was.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "ofnav/common/parameters.hpp"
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

/// The robot as the obstacles see it when they move: its disc after its own move of the step.
struct RobotDisc {
  Vec2 center{0.0, 0.0};  ///< [m]
  double radius = 0.12;   ///< [m]
};

/// How an obstacle responds to the robot (scenario field `reaction`). The paper says only that
/// obstacles move "linearly or on smooth random walks"; whether they can walk into a robot that
/// stands still it does not say, but every failure it reports is a timeout, never a collision
/// (Tables I-II). ofnav's default is the literal reading, obstacles that do not react; the
/// other two are the common alternatives in crowd-navigation benchmarks (CrowdNav's visible
/// robot, pedsim agents that keep clear of it). docs/simulation.md compares them.
enum class ObstacleReaction : std::uint8_t {
  None,     ///< the robot is invisible: a disc that reaches it hits it (the default)
  Reflect,  ///< the robot disc is one more wall: a step into contact with it is reflected
  /// A step into contact with the robot is not taken: the disc waits (v = 0) for it. A step
  /// that a wall reflects is still checked against the robot like Reflect's, so a reflection
  /// never carries a yielding disc into the robot; wedged between the two, it stands (v = 0).
  Yield,
};
std::string_view toString(ObstacleReaction reaction);
/// `reaction` itself; std::invalid_argument when it is not one of the enumerators (a value
/// cast from an integer).
ObstacleReaction checkedReaction(ObstacleReaction reaction);
std::optional<ObstacleReaction> obstacleReactionFromString(std::string_view name);

/// One obstacle's motion. step() advances it by dt; state() is its state at the current time.
/// The episode passes the robot's disc; models that do not react ignore it.
class ObstacleMotion {
 public:
  virtual ~ObstacleMotion() = default;
  virtual const ObstacleState& state() const = 0;
  /// Advances by dt with no robot in the world.
  void step(double dt) { advance(dt, nullptr); }
  /// Advances by dt in a world where the robot occupies `robot`.
  void step(double dt, const RobotDisc& robot) { advance(dt, &robot); }

 private:
  virtual void advance(double dt, const RobotDisc* robot) = 0;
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
  /// A non-null `robot` counts as one more obstacle: a step that ends in contact with it and
  /// closer to it than the disc started is blocked (a step that moves away is allowed, so a disc
  /// the robot has driven into is not trapped).
  void moveWithReflection(Vec2& position, Vec2& velocity, double radius, double dt,
                          const RobotDisc* robot = nullptr) const;

 private:
  const DistanceField& field_;
};

/// True when a disc of `radius` moving from `from` to `to` runs into the robot: it ends in
/// contact (centre distance − r_r − r_o < 0, the episode's collision test) and closer than it
/// started.
bool stepRunsIntoRobot(const Vec2& from, const Vec2& to, double radius, const RobotDisc& robot);

/// `linear`: constant velocity, reflecting off static obstacles and the map border (and, with
/// ObstacleReaction::Reflect, off the robot).
class LinearMotion final : public ObstacleMotion {
 public:
  LinearMotion(const StaticWorld& world, ObstacleState initial,
               ObstacleReaction reaction = ObstacleReaction::None);
  const ObstacleState& state() const override { return state_; }

 private:
  void advance(double dt, const RobotDisc* robot) override;
  const StaticWorld& world_;
  ObstacleState state_;
  Vec2 velocity_;  ///< the velocity it moves with; state_.velocity is 0 while it yields
  ObstacleReaction reaction_;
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

  /// The table of a group's `random_walk` block; the speed range is the group's `speed_mps`.
  template <class V>
  void describe(V& v) {
    v.number({"turn_rate_std", "rad/s", 0.0, 10.0, "stationary std of the OU turn rate"},
             turn_rate_std);
    v.number({"turn_reversion", "1/s", 1e-3, 100.0, "reversion rate of the turn rate to 0"},
             turn_reversion);
    v.number({"speed_std", "m/s", 0.0, 10.0, "stationary std of the OU speed"}, speed_std);
    v.number({"speed_reversion", "1/s", 1e-3, 100.0,
              "reversion rate of the speed to the middle of its range"},
             speed_reversion);
  }
  /// Throws std::invalid_argument naming the field, the value and the allowed range.
  void validate() const;
};

/// `random_walk`: smooth random heading (OU turn rate) and speed kept in [speed_min, speed_max],
/// reflecting like `linear`.
class RandomWalkMotion final : public ObstacleMotion {
 public:
  RandomWalkMotion(const StaticWorld& world, ObstacleState initial, RandomWalkParams params,
                   Rng rng, ObstacleReaction reaction = ObstacleReaction::None);
  const ObstacleState& state() const override { return state_; }
  double turnRate() const { return turn_rate_; }

 private:
  /// The heading and speed processes run on while the walker yields, so it turns away in time.
  void advance(double dt, const RobotDisc* robot) override;
  const StaticWorld& world_;
  ObstacleReaction reaction_;
  ObstacleState state_;
  RandomWalkParams params_;
  Rng rng_;
  double speed_ = 0.0;
  double heading_ = 0.0;
  double turn_rate_ = 0.0;
};

/// `waypoints`: back and forth along a polyline at constant speed (no reflection: the polyline
/// is the route, and the robot does not change it).
class WaypointMotion final : public ObstacleMotion {
 public:
  /// Throws std::invalid_argument for fewer than two distinct points or a non-positive speed.
  WaypointMotion(std::vector<Vec2> waypoints, double speed, double radius,
                 double start_offset_m = 0.0);
  const ObstacleState& state() const override { return state_; }

 private:
  void advance(double dt, const RobotDisc* robot) override;
  void place();
  std::vector<Vec2> points_;
  std::vector<double> cumulative_;  ///< arc length at each vertex [m]
  double speed_;
  double s_ = 0.0;  ///< arc length travelled along the back-and-forth loop, in [0, 2L)
  ObstacleState state_;
};

}  // namespace ofnav
