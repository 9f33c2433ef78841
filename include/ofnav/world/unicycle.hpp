// The robot: a unicycle with velocity and acceleration limits (paper §IV-A, §VIII, eq. 8).
//
// State (x, y, theta); command (v, omega). The pose is integrated exactly along the arc the
// constant command traces over a step, not with an Euler step, so a long simulation does not
// drift off the circle a constant command should follow.
#pragma once

#include "ofnav/common/parameters.hpp"
#include "ofnav/geometry/types.hpp"

namespace ofnav {

/// A velocity command: forward speed v [m/s] and turn rate omega [rad/s], counter-clockwise.
struct UnicycleCommand {
  double v = 0.0;
  double omega = 0.0;
  friend constexpr bool operator==(const UnicycleCommand&, const UnicycleCommand&) = default;
};

/// Limits of the paper's robot (§VIII) plus acceleration bounds it leaves open.
struct UnicycleLimits {
  double v_min = 0.0;                     ///< [m/s]; 0: the robot does not reverse
  double v_max = 1.0;                     ///< [m/s] (paper §VIII)
  double omega_max = 0.3490658503988659;  ///< [rad/s] = 20 deg/s (paper §VIII)
  /// |v_k - v_{k-1}| <= a_max * dt (eq. 8) [m/s^2]. The paper gives no value; 1 m/s^2 takes a
  /// small indoor robot from rest to v_max in 1 s and stops it from v_max in 0.5 m.
  double a_max = 1.0;
  /// |omega_k - omega_{k-1}| <= alpha_max * dt [rad/s^2]. Not in the paper; 1 rad/s^2 reaches
  /// omega_max in 0.35 s.
  double alpha_max = 1.0;

  /// The table of a scenario's `robot` block.
  template <class V>
  void describe(V& v) {
    v.number({"v_min", "m/s", -100.0, 0.0,
              "lowest speed: below 0 the robot may reverse (paper: 0, no reversing)"},
             v_min);
    v.number({"v_max", "m/s", 1e-3, 100.0, "top forward speed (paper: 1 m/s)"}, v_max);
    v.number({"omega_max", "rad/s", 1e-3, 100.0, "top turn rate (paper: 20 deg/s = 0.349 rad/s)"},
             omega_max);
    v.number({"a_max", "m/s^2", 1e-3, 1000.0, "speed change per step at most a_max dt (eq. 8)"}, a_max);
    v.number({"alpha_max", "rad/s^2", 1e-3, 1000.0, "turn-rate change per step at most alpha_max dt"},
             alpha_max);
  }
  /// Throws std::invalid_argument naming the field, the value and the allowed range.
  void validate() const;
};

/// Pose after moving for `dt` seconds with a constant command, exactly on the arc (a straight
/// line when omega = 0). Uses the chord form (v dt sinc(omega dt / 2) along the mean heading),
/// which stays accurate as omega -> 0.
Pose2 integrateArc(const Pose2& pose, const UnicycleCommand& command, double dt);

/// Positions along exact arcs at a fixed turn rate while the speed may change every step, as
/// repeated integrateArc calls would give (to rounding: |difference| < 1e-12 m over hundreds of
/// steps, tested) but without their per-step trigonometry: the chord direction is rotated by the
/// fixed turn each step. For the forward simulations in the safety checks and the features,
/// where a controller step runs dozens of them.
class FixedTurnRollout {
 public:
  FixedTurnRollout(const Pose2& start, double omega, double dt);
  /// Advances one step of dt at speed v; returns the new position.
  Vec2 step(double v);

 private:
  Vec2 position_;
  Vec2 direction_;  ///< unit chord direction of the next step (heading at its middle)
  double cos_turn_, sin_turn_;
  double chord_per_speed_;  ///< dt * sinc(omega dt / 2)
};

/// The command actually applied: `desired` clamped to [v_min, v_max] x [-omega_max, omega_max]
/// and then moved no further from `previous` than the acceleration limits allow in `dt` (eq. 8).
/// The acceleration limit wins over the box when both cannot hold (e.g. previous outside the
/// box after a limit change), so the command never jumps.
UnicycleCommand applyLimits(const UnicycleCommand& desired, const UnicycleCommand& previous,
                            const UnicycleLimits& limits, double dt);

}  // namespace ofnav
