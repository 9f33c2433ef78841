// Escapes: what a robot can do over the next few seconds when standing still is not safe.
//
// Obstacles that do not react to the robot walk into a robot that stops in their way. A stop is
// only safe if nothing is predicted to reach the place where the robot comes to rest. So a
// plan is judged over a horizon long enough for an obstacle to get there (an obstacle at
// 0.5 m/s covers 2 m in 4 s), not over the 3 steps of OFMPC's imminent check (paper §IV-B).
//
// A maneuver holds a target for `hold_s` and then brakes to rest and stands until the horizon,
// each control step through the robot's limits (applyLimits, eq. 8) and exact arcs, as the
// episode executes it. The target is a fixed (v, omega), or pure pursuit along the reference
// path at speed v (go on past a crossing). A maneuver is clear when its disc stays
// `static_margin_m` off the static obstacles and `margin_m` off every obstacle's predicted track
// (ObstaclePrediction: constant velocity, eq. 3, turned off walls every way they may turn), the
// closest approach taken exactly between steps.
#pragma once

#include <limits>
#include <span>
#include <vector>

#include "ofnav/common/parameters.hpp"
#include "ofnav/control/reference_path.hpp"
#include "ofnav/map/distance_field.hpp"
#include "ofnav/world/dynamic_obstacles.hpp"
#include "ofnav/world/unicycle.hpp"

namespace ofnav {

struct EvasionParams {
  double horizon_s = 4.0;
  double hold_s = 1.0;
  double margin_m = 0.05;
  double static_margin_m = 0.02;
  int speed_levels = 3;  ///< target speeds evenly across [0, v_max] (and v_min when below 0)
  int turn_levels = 5;   ///< target turn rates evenly across [-omega_max, omega_max]

  template <class V>
  void describe(V& v) {
    v.number({"horizon_s", "s", 0.2, 30.0,
              "a plan, its stop included, must stay clear of the predicted obstacles this long"},
             horizon_s);
    v.number({"hold_s", "s", 0.05, 30.0, "an escape holds its target this long, then brakes"},
             hold_s);
    v.number({"margin_m", "m", 0.0, 2.0, "gap kept from every predicted obstacle disc"}, margin_m);
    v.number({"static_margin_m", "m", 0.0, 2.0, "gap kept from static obstacles"}, static_margin_m);
    v.integer({"speed_levels", "", 2, 11, "target speeds of the escapes"}, speed_levels);
    v.integer({"turn_levels", "", 1, 21, "target turn rates of the escapes (odd keeps 0)"},
              turn_levels);
  }
  /// Throws std::invalid_argument naming the field, the value and the allowed range.
  void validate() const;
};

/// How ofnav-mpc predicts perceived turns (TurnRateEstimator, TurnPrediction).
struct TurnParams {
  double turn_window_s = 0.5;  ///< obstacles' turn rates are estimated over this window
  double turn_fade_s = 2.0;    ///< a perceived turn fades as exp(-t / turn_fade_s); 0: ignored

  template <class V>
  void describe(V& v) {
    v.number({"turn_window_s", "s", 0.05, 10.0,
              "obstacles' turn rates are estimated from their headings over this window"},
             turn_window_s);
    v.number({"turn_fade_s", "s", 0.0, 100.0,
              "a perceived turn is predicted to fade as exp(-t / turn_fade_s); 0: not predicted"},
             turn_fade_s);
  }
  /// Throws std::invalid_argument naming the field, the value and the allowed range.
  void validate() const;
};

/// What the robot does over the horizon: a target held for `hold_steps` control steps (0:
/// evasion.hold_s), optionally a second held target (v2, omega2) for evasion.hold_s more, then
/// a brake to rest and a wait until the horizon.
struct Maneuver {
  enum class Kind : unsigned char { Hold, FollowPath };
  Kind kind = Kind::Hold;
  double v = 0.0;       ///< target speed [m/s]
  double omega = 0.0;   ///< target turn rate [rad/s] (Hold)
  int hold_steps = 0;   ///< how long the first target is held [steps]; 0: evasion.hold_s
  bool second = false;  ///< a second target follows the first
  double v2 = 0.0;      ///< its speed [m/s]
  double omega2 = 0.0;  ///< its turn rate [rad/s]
};

/// What is left of `m` after `elapsed` of its steps have been driven (`hold` = evasion.hold_s
/// in steps): the rest of its first hold, else of its second, else the brake. Executing the
/// result from the robot's state then is executing the rest of `m`.
Maneuver remainderOf(const Maneuver& m, int elapsed, int hold);

/// Below this speed [m/s] the robot counts as at rest when it is hit (eval::kMovingSpeedMps).
inline constexpr double kAtRestSpeedMps = 0.05;

/// How a maneuver ends up against the predictions. A rollout that comes within the margin goes
/// on until an obstacle disc touches the robot's (or the horizon ends), so that maneuvers none
/// of which is clear are still told apart by whether, when and how they are hit.
struct ManeuverOutcome {
  bool static_clear = true;  ///< the disc stays static_margin_m off the static obstacles
  /// First time an obstacle disc is predicted within margin_m [s]; +inf: none in the horizon.
  double contact_s = std::numeric_limits<double>::infinity();
  /// First time an obstacle disc is predicted to touch the robot's (gap < 0) [s]; +inf: none.
  double hit_s = std::numeric_limits<double>::infinity();
  bool hit_moving = false;  ///< the robot moves faster than kAtRestSpeedMps at hit_s
  /// Smallest predicted gap (distance - r_r - r_o) up to the hit, the static contact or the
  /// horizon [m]; +inf without obstacles.
  double min_gap_m = std::numeric_limits<double>::infinity();
  double progress_m = 0.0;  ///< arc length gained along the path at the end [m]
  UnicycleCommand first{};  ///< the command of its first step
  bool clear() const {
    return static_clear && contact_s == std::numeric_limits<double>::infinity();
  }
};

/// Everything a rollout needs besides the maneuver and the state.
struct EvasionContext {
  const DistanceField& field;
  const ReferencePath& path;
  UnicycleLimits limits{};
  double robot_radius_m = 0.12;
  double dt = 0.05;
  double lookahead_m = 0.6;  ///< pure pursuit's look-ahead (FollowPath)
  EvasionParams params{};
};

/// Where the robot can be over the horizon: obstacles that cannot come within `reach_m` of
/// `center` are not predicted at all.
struct PredictionScope {
  Vec2 center{0.0, 0.0};
  double reach_m = std::numeric_limits<double>::infinity();
};

/// How perceived turns go on: obstacle i turns at rates[i] now, fading as exp(-t / fade_s)
/// (heading change rates[i] * fade_s * (1 - exp(-t / fade_s))). Empty rates: no turns.
struct TurnPrediction {
  std::span<const double> rates{};
  double fade_s = 1.0;
};

/// Each obstacle's turn rate, estimated from its perceived velocity over the last `window`
/// steps: the heading change over the window divided by its length. A step where the obstacle
/// is absent, slower than 0.05 m/s (no heading), or turns by more than 0.5 rad (a bounce off a
/// wall, or a new track) restarts the window; until a window is full the rate is 0.
/// Obstacles are matched by index from step to step.
class TurnRateEstimator {
 public:
  void reset();
  /// Allocates only when more obstacles are perceived than ever before.
  void update(std::span<const ObstacleState> obstacles, double dt, int window);
  std::span<const double> rates() const { return {rates_.data(), count_}; }

 private:
  std::size_t count_ = 0;
  int window_ = 0;
  std::vector<double> heading_;  ///< last heading [rad]
  std::vector<int> filled_;      ///< heading changes in the window; -1: no heading yet
  std::vector<int> next_;        ///< the ring slot the next change goes to
  std::vector<double> ring_;     ///< per-step heading changes, window_ per obstacle
  std::vector<double> rates_;
};

/// Where each perceived obstacle may be at every control step of the horizon: constant velocity
/// (eq. 3's model), turning on as it is perceived to turn (TurnPrediction), except that a disc
/// whose path would enter a static obstacle is turned off it like a ball (its velocity mirrored
/// about the distance field's normal there), and stands if the mirrored step is blocked too.
/// Obstacles do not walk through racks; in aisles, a crosser heading for the shelf comes back.
/// Which way it comes back is uncertain, so the first wall an obstacle meets splits its track:
/// each other clear way off it (x mirrored, y mirrored, straight back; the faces of the grid's
/// cells) is a track of its own, the same as the first up to the wall. count() counts tracks:
/// a maneuver is clear when it is clear of every one.
class ObstaclePrediction {
 public:
  /// Predicts `steps` steps of `dt` ahead. Allocates only when there are more obstacles or
  /// steps than ever before.
  void predict(std::span<const ObstacleState> obstacles, const DistanceField& field, double dt,
               int steps, const PredictionScope& scope = {}, const TurnPrediction& turns = {});
  /// Room for `obstacles` obstacles (and their tracks) over `steps` steps, so that predict() then
  /// allocates nothing.
  void reserve(std::size_t obstacles, int steps);
  int count() const { return count_; }  ///< predicted tracks
  int steps() const { return steps_; }
  /// Position on track i at step k (k = 0: now), 0 <= k <= steps().
  const Vec2& at(int i, int k) const {
    return positions_[static_cast<std::size_t>(k) * static_cast<std::size_t>(count_) +
                      static_cast<std::size_t>(i)];
  }
  double radius(int i) const { return radius_[static_cast<std::size_t>(i)]; }
  /// The most tracks an obstacle's first wall adds besides its own (predict()).
  static constexpr int kMaxWallBranches = 3;

 private:
  int count_ = 0;
  int steps_ = 0;
  std::vector<Vec2> positions_;  ///< step-major: (steps + 1) x count
  std::vector<Vec2> scratch_;    ///< track-major
  std::vector<double> radius_;
};

/// Rolls `maneuver` out from `pose` (path progress `s`, command `previous`) against
/// `prediction` (which must cover the horizon). No allocation.
ManeuverOutcome rollOut(const Maneuver& maneuver, const Pose2& pose, double s,
                        const UnicycleCommand& previous, const ObstaclePrediction& prediction,
                        const EvasionContext& context);

/// Rolls out each of `maneuvers` in order and keeps the first that is better (betterOutcome)
/// than `best` and than every one before it: returns its index and leaves its outcome in `best`,
/// or returns -1 and leaves `best` as it was. Each outcome is also written to `outcomes` when
/// it is given (as long as `maneuvers`). No allocation.
int bestManeuver(std::span<const Maneuver> maneuvers, const Pose2& pose, double s,
                 const UnicycleCommand& previous, const ObstaclePrediction& prediction,
                 const EvasionContext& context, ManeuverOutcome& best,
                 std::span<ManeuverOutcome> outcomes = {});

/// The control steps of the horizon, and of hold_s.
int horizonSteps(const EvasionParams& params, double dt);
int holdSteps(const EvasionParams& params, double dt);

/// True when `a` is the better outcome: clear beats not clear; among clear ones, more progress
/// (then the larger gap). Among the others: static clearance; then not hit (only within the
/// margin) before hit; among hit ones, hit at rest before hit while moving, then the later hit;
/// then the later contact, then the larger gap.
bool betterOutcome(const ManeuverOutcome& a, const ManeuverOutcome& b);

/// Every escape of `escapes` followed by every held (Hold) one: the two-segment set, for when
/// no single escape is clear (a step aside, then on; a stop, then a turn away).
std::vector<Maneuver> twoSegmentManeuvers(std::span<const Maneuver> escapes);

/// The escape set: FollowPath at each target speed above 0, then Hold at every (speed, turn)
/// of the lattice (speeds evenly across [0, v_max], and v_min if the robot can reverse; turns
/// across [-omega_max, omega_max]). Its size is speed_levels - 1 + speed_levels * turn_levels,
/// plus turn_levels when v_min < 0 (at most 10 + 12 * 21).
inline constexpr int kMaxManeuvers = 10 + 12 * 21;
int escapeManeuvers(const EvasionContext& context, std::span<Maneuver, kMaxManeuvers> out);

}  // namespace ofnav
