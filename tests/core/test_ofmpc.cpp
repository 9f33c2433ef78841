// OFMPC (paper §IV): eq. (5) d_safe, eq. (6) t_ca, the eq. (7) speed law, the nominal pure
// pursuit, the stop overrides, and closed-loop scenes.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "ofnav/control/ofmpc.hpp"
#include "ofnav/map/distance_field.hpp"
#include "ofnav/world/dynamic_obstacles.hpp"

using ofnav::DistanceField;
using ofnav::ObstacleState;
using ofnav::OccupancyGrid;
using ofnav::Ofmpc;
using ofnav::OfmpcParams;
using ofnav::ReferencePath;
using ofnav::UnicycleCommand;
using ofnav::UnicycleLimits;
using ofnav::Vec2;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;
constexpr double kDt = 0.05;
constexpr double kRobotRadius = 0.12;
}  // namespace

TEST(OfmpcEquations, SafeDistanceIsEquationFive) {
  // r_r + r_o + v t_r + v^2 / (2 a_emg) = 0.12 + 0.25 + 0.8*0.2 + 0.64/2 = 0.85 m.
  EXPECT_NEAR(ofnav::safeDistance(0.12, 0.25, 0.8, OfmpcParams{}), 0.85, 1e-15);
  // At rest only the radii remain.
  EXPECT_NEAR(ofnav::safeDistance(0.12, 0.25, 0.0, OfmpcParams{}), 0.37, 1e-15);
}

TEST(OfmpcEquations, TimeToClosestApproachIsEquationSix) {
  // Head-on: relative position (5, 0), relative velocity (-2, 0): -(5*-2)/4 = 2.5 s.
  EXPECT_NEAR(ofnav::timeToClosestApproach({5, 0}, {-2, 0}), 2.5, 1e-15);
  // Crossing: (3, 4) and (0, -2): -(0 + 4*-2)/4 = 2 s (closest when it passes y = 0).
  EXPECT_NEAR(ofnav::timeToClosestApproach({3, 4}, {0, -2}), 2.0, 1e-15);
  // Receding and parallel motion never approach.
  EXPECT_EQ(ofnav::timeToClosestApproach({5, 0}, {1, 0}), kInf);
  EXPECT_EQ(ofnav::timeToClosestApproach({5, 0}, {0, 0}), kInf);
  EXPECT_EQ(ofnav::timeToClosestApproach({5, 0}, {1e-9, 0}), kInf);
}

TEST(OfmpcEquations, SpeedScaleIsPiecewiseBoundedAndMonotone) {
  const OfmpcParams p;  // delta 0.2, guard 0.5, alpha 0.5 at the risk edge, t_ca horizon 3 s
  EXPECT_EQ(ofnav::speedScale(-0.1, kInf, p), 0.0);
  EXPECT_EQ(ofnav::speedScale(0.0, kInf, p), 0.0);
  EXPECT_NEAR(ofnav::speedScale(0.1, kInf, p), 0.25, 1e-15);   // half the risk zone: 0.5 * 0.5
  EXPECT_NEAR(ofnav::speedScale(0.2, kInf, p), 0.5, 1e-15);    // the risk edge
  EXPECT_NEAR(ofnav::speedScale(0.45, kInf, p), 0.75, 1e-15);  // half the guard zone
  EXPECT_EQ(ofnav::speedScale(0.7, kInf, p), 1.0);             // beyond delta + guard
  EXPECT_EQ(ofnav::speedScale(0.7, 0.1, p), 1.0);              // a near t_ca far away is no risk
  // Time-aware: at the risk edge with t_ca = 1.5 s: 0.5 * (1.5 / 3) = 0.25; t_ca -> 0: 0.5 * 0.3.
  EXPECT_NEAR(ofnav::speedScale(0.2, 1.5, p), 0.25, 1e-15);
  EXPECT_NEAR(ofnav::speedScale(0.2, 0.0, p), 0.15, 1e-15);
  // Non-decreasing in both arguments, always in [0, 1].
  for (double c = -0.5; c <= 1.0; c += 0.01) {
    for (double t = 0.0; t <= 5.0; t += 0.05) {
      const double a = ofnav::speedScale(c, t, p);
      ASSERT_GE(a, 0.0);
      ASSERT_LE(a, 1.0);
      ASSERT_LE(a, ofnav::speedScale(c + 0.01, t, p) + 1e-15) << c << " " << t;
      ASSERT_LE(a, ofnav::speedScale(c, t + 0.05, p) + 1e-15) << c << " " << t;
    }
  }
}

TEST(OfmpcEquations, ParamsAreValidated) {
  OfmpcParams p;
  p.long_horizon_steps = 2;  // shorter than the short horizon (3)
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = {};
  p.safe_margin_m = std::nan("");
  try {
    p.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("safe_margin_m"), std::string::npos) << e.what();
  }
}

namespace {

// An open 20 m x 4 m corridor (walls at the map border) and a straight reference along y = 2.
struct Corridor {
  OccupancyGrid grid{100, 20, 0.2};
  DistanceField field{grid};
  ReferencePath path{{{1.0, 2.0}, {19.0, 2.0}}};
};

}  // namespace

TEST(OfmpcNominal, PurePursuitGoesFullSpeedStraightAndTurnsInPlace) {
  Corridor c;
  Ofmpc ctl(c.field, UnicycleLimits{}, kRobotRadius, kDt);
  ctl.reset(c.path);
  // On the path, facing along it: full speed, no turn.
  UnicycleCommand u = ctl.nominal({1.0, 2.0, 0.0});
  EXPECT_NEAR(u.v, 1.0, 1e-12);
  EXPECT_NEAR(u.omega, 0.0, 1e-12);
  EXPECT_FALSE(ctl.diagnostics().turning_in_place);
  // Facing 90 deg away from the path direction: heading error -90 deg > 60 deg: turn in place,
  // clockwise, at most 20 deg/s.
  u = ctl.nominal({1.0, 2.0, kPi / 2});
  EXPECT_EQ(u.v, 0.0);
  EXPECT_NEAR(u.omega, -UnicycleLimits{}.omega_max, 1e-12);
  EXPECT_TRUE(ctl.diagnostics().turning_in_place);
  ctl.compute({{1.0, 2.0, kPi / 2}, {}, {}}).command;  // compute() reports the same
  EXPECT_TRUE(ctl.diagnostics().turning_in_place);
  // Slightly off heading (0.1 rad) the speed is capped so the pure-pursuit arc stays within
  // omega_max: curvature 2 sin(0.1) / L with L ~ 0.6 m gives v = 0.349 / 0.333 ~ 1.05 -> 1.0;
  // at 0.3 rad: curvature 0.985 -> v = 0.354 m/s.
  u = ctl.nominal({1.0, 2.0, -0.3});
  EXPECT_NEAR(u.v, UnicycleLimits{}.omega_max / (2.0 * std::sin(0.3) / 0.6), 1e-9);
  EXPECT_NEAR(u.omega, UnicycleLimits{}.omega_max, 1e-9);
  EXPECT_FALSE(ctl.diagnostics().turning_in_place);
}

TEST(OfmpcNominal, SlowsOnApproachToTheGoalAndStopsAtIt) {
  Corridor c;
  Ofmpc ctl(c.field, UnicycleLimits{}, kRobotRadius, kDt);
  ctl.reset(c.path);
  // 0.5 m before the goal: v <= sqrt(2 * 0.5 * (0.5 - 0.2)) = 0.548 m/s.
  // (The first call after reset() locates the robot on the whole path.)
  const UnicycleCommand u = ctl.nominal({18.5, 2.0, 0.0});
  EXPECT_NEAR(u.v, std::sqrt(0.3), 1e-12);
  EXPECT_EQ(ctl.nominal({18.9, 2.0, 0.0}).v, 0.0);  // within the 0.2 m goal tolerance
}

TEST(OfmpcOverrides, AnObstacleInTheWayForcesAStop) {
  // Moving at 0.8 m/s with a still obstacle 0.9 m ahead: after 3 steps (0.12 m) the separation
  // is 0.78 m, inside d_safe = 0.12 + 0.25 + 0.2 + 0.5 = 1.07 m (at v_nom = 1): imminent.
  Corridor c;
  Ofmpc ctl(c.field, UnicycleLimits{}, kRobotRadius, kDt);
  ctl.reset(c.path);
  const std::vector<ObstacleState> obstacles{{{5.9, 2.0}, {0.0, 0.0}, 0.25, true}};
  const UnicycleCommand u = ctl.compute({{5.0, 2.0, 0.0}, {0.8, 0.0}, obstacles}).command;
  EXPECT_TRUE(ctl.diagnostics().imminent);
  EXPECT_TRUE(ctl.diagnostics().risk);
  EXPECT_EQ(ctl.diagnostics().critical_obstacle, 0);
  EXPECT_NEAR(u.v, 0.8 - 1.0 * kDt, 1e-12);  // braking as hard as eq. (8) allows
  // Without the obstacle it keeps accelerating.
  const UnicycleCommand free = ctl.compute({{5.0, 2.0, 0.0}, {0.8, 0.0}, {}}).command;
  EXPECT_NEAR(free.v, 0.85, 1e-12);
  EXPECT_FALSE(ctl.diagnostics().imminent);
}

TEST(OfmpcOverrides, TheCriticalObstacleHasTheSmallestPredictedClearanceNotTheSmallestGapNow) {
  // The robot at (5, 2) heading +x at 1 m/s on the corridor's path (v_nom = 1): over the long
  // horizon (10 steps) it moves 0.5 m. Three obstacles of the same radius (so the same d_safe,
  // and clearance order = d_min order):
  //  0: standing at (12, 2): d_min = 12 - 5.5 = 6.5 m;
  //  1: nearest now, at (5, 3.2), leaving at 0.5 m/s along +y: d_now = 1.2 m, growing, so d_min
  //     is its step-1 gap sqrt(0.05^2 + 1.225^2) = 1.22602 m;
  //  2: at (6.9, 2), head-on at 0.5 m/s along -x: d_now = 1.9 m, but at step 10 the robot is at
  //     5.5 and it is at 6.65: d_min = 1.15 m, the smallest. It is the critical obstacle.
  Corridor c;
  Ofmpc ctl(c.field, UnicycleLimits{}, kRobotRadius, kDt);
  ctl.reset(c.path);
  const std::vector<ObstacleState> obstacles{{{12.0, 2.0}, {0.0, 0.0}, 0.25, true},
                                             {{5.0, 3.2}, {0.0, 0.5}, 0.25, true},
                                             {{6.9, 2.0}, {-0.5, 0.0}, 0.25, true}};
  ctl.compute({{5.0, 2.0, 0.0}, {1.0, 0.0}, obstacles}).command;
  EXPECT_EQ(ctl.diagnostics().critical_obstacle, 2);
  EXPECT_NEAR(ctl.diagnostics().d_min, 1.15, 1e-9);
  // Without obstacle 2 the leaving one is the most critical.
  const std::vector<ObstacleState> first_two{obstacles[0], obstacles[1]};
  ctl.compute({{5.0, 2.0, 0.0}, {1.0, 0.0}, first_two}).command;
  EXPECT_EQ(ctl.diagnostics().critical_obstacle, 1);
  EXPECT_NEAR(ctl.diagnostics().d_min, std::hypot(0.05, 1.225), 1e-9);
}

TEST(OfmpcOverrides, AWallAheadBlocksTheCorridor) {
  // A wall across the corridor at x = 6; the robot at x = 5.8 would touch it within 3 steps.
  OccupancyGrid g(100, 20, 0.2);
  for (int r = 0; r < 20; ++r) g.set({30, r}, ofnav::CellState::Occupied);
  const DistanceField f(g);
  Ofmpc ctl(f, UnicycleLimits{}, kRobotRadius, kDt);
  ctl.reset(ReferencePath({{1.0, 2.0}, {19.0, 2.0}}));
  const UnicycleCommand u = ctl.compute({{5.8, 2.0, 0.0}, {0.5, 0.0}, {}}).command;
  EXPECT_TRUE(ctl.diagnostics().blocked);
  EXPECT_NEAR(u.v, 0.45, 1e-12);  // braking at a_max
}

TEST(OfmpcOverrides, AWallWithinTheBrakingDistanceBlocksTheCorridor) {
  // The wall at x = 6; the robot at x = 5.4 doing 0.8 m/s, so the short horizon (3 steps at
  // 0.85 m/s = 0.13 m, robot front at 5.65) sees nothing. The command 0.85 m/s then brakes by
  // 0.05 m/s per step: the tail covers 0.05 * (0.85 + 0.80 + ... + 0.05) = 0.05 * 7.65 = 0.3825
  // m, so the robot front would reach 5.4 + 0.3825 + 0.12 = 5.90 m. With a 0.1 m margin that is
  // within 6.0 - 0.1: blocked, and it brakes now.
  OccupancyGrid g(100, 20, 0.2);
  for (int r = 0; r < 20; ++r) g.set({30, r}, ofnav::CellState::Occupied);
  const DistanceField f(g);
  OfmpcParams p;
  p.static_stop_margin_m = 0.1;
  Ofmpc ctl(f, UnicycleLimits{}, kRobotRadius, kDt, p);
  ctl.reset(ReferencePath({{1.0, 2.0}, {19.0, 2.0}}));
  UnicycleCommand u = ctl.compute({{5.4, 2.0, 0.0}, {0.8, 0.0}, {}}).command;
  EXPECT_TRUE(ctl.diagnostics().blocked);
  EXPECT_NEAR(u.v, 0.75, 1e-12);
  // Without the margin the tail (front at 5.90) stays clear of the wall: it accelerates.
  Ofmpc no_margin(f, UnicycleLimits{}, kRobotRadius, kDt);
  no_margin.reset(ReferencePath({{1.0, 2.0}, {19.0, 2.0}}));
  u = no_margin.compute({{5.4, 2.0, 0.0}, {0.8, 0.0}, {}}).command;
  EXPECT_FALSE(no_margin.diagnostics().blocked);
  EXPECT_NEAR(u.v, 0.85, 1e-12);
  // The paper's check alone (braking_check off) does not see the wall even with the margin.
  p.braking_check = false;
  Ofmpc paper(f, UnicycleLimits{}, kRobotRadius, kDt, p);
  paper.reset(ReferencePath({{1.0, 2.0}, {19.0, 2.0}}));
  u = paper.compute({{5.4, 2.0, 0.0}, {0.8, 0.0}, {}}).command;
  EXPECT_FALSE(paper.diagnostics().blocked);
  EXPECT_NEAR(u.v, 0.85, 1e-12);
}

namespace {

// A robot at rest 0.1 m left of the corridor's reference (y = 2), already turning right at
// -0.3 rad/s, with a standing obstacle 0.001 m from contact beside it. Pure pursuit to the
// look-ahead point (about (5.6, 2.0)): heading error atan2(-0.1, 0.6) = -0.165 rad, curvature
// 2 sin(e) / 0.608 = -0.54 1/m, so v_nom = 0.349 / 0.54 = 0.65 m/s and omega_nom = -omega_max:
// a right turn of radius 1.85 m.
struct BesideScene {
  Corridor c;
  ofnav::Pose2 pose{5.0, 2.1, 0.0};
  UnicycleCommand previous{0.0, -0.3};
};

}  // namespace

TEST(OfmpcSpeedLaw, AnObstacleTheRobotTurnsAwayFromStillSlowsIt) {
  // The obstacle on the left, outside the turn: the nominal arc moves away from it at once (it
  // lies on the far side of the robot from the turn's centre), so its distance never falls
  // below 0.371 m. The paper's law still sees d_min = 0.373 m against d_safe(v_nom) = 0.37 +
  // 0.65 * 0.2 + 0.65^2 / 2 = 0.71 m: clearance < 0, alpha = 0, and the robot stays at rest.
  BesideScene s;
  const std::vector<ObstacleState> left{
      {{5.0, 2.1 + kRobotRadius + 0.25 + 0.001}, {0.0, 0.0}, 0.25, true}};
  Ofmpc ctl(s.c.field, UnicycleLimits{}, kRobotRadius, kDt);
  ctl.reset(s.c.path);
  EXPECT_EQ(ctl.compute({s.pose, s.previous, left}).command.v, 0.0);
  EXPECT_EQ(ctl.diagnostics().alpha, 0.0);
}

TEST(OfmpcOverrides, AnImminentStopTakesTheTurnRateTowardsZero) {
  // The robot at rest, a disc 0.001 m from it at a bearing of 45 deg to the left, centre
  // (5 + 0.371 cos 45, 2.1 + 0.371 sin 45) = (5.262, 2.362). The nominal arc (v ~0.65 m/s,
  // turning right) first moves 0.0325 m ahead: the distance falls to sqrt(0.230^2 + 0.262^2) =
  // 0.349 m, inside d_safe(0.65) = 0.71 m: step 4's imminent stop, which takes omega towards 0
  // by alpha_max dt = 0.05 rad/s, from -0.3 to -0.25, at rest or moving.
  BesideScene s;
  const double d = kRobotRadius + 0.25 + 0.001;
  const std::vector<ObstacleState> ahead_left{
      {{5.0 + d * std::cos(kPi / 4), 2.1 + d * std::sin(kPi / 4)}, {0.0, 0.0}, 0.25, true}};
  Ofmpc ctl(s.c.field, UnicycleLimits{}, kRobotRadius, kDt);
  ctl.reset(s.c.path);
  const UnicycleCommand u = ctl.compute({s.pose, s.previous, ahead_left}).command;
  EXPECT_TRUE(ctl.diagnostics().imminent);
  EXPECT_EQ(u.v, 0.0);
  EXPECT_NEAR(u.omega, -0.25, 1e-12);
  // Moving (0.1 m/s), it brakes by a_max dt with the same turn rate.
  const UnicycleCommand moving = ctl.compute({s.pose, {0.1, -0.3}, ahead_left}).command;
  EXPECT_NEAR(moving.v, 0.05, 1e-12);
  EXPECT_NEAR(moving.omega, -0.25, 1e-12);
}

namespace {

struct EpisodeResult {
  bool reached = false;
  double min_separation = kInf;    // centre distance minus both radii [m]
  double min_speed_moving = kInf;  // lowest commanded speed once under way
  int steps = 0;
};

// A minimal closed loop: OFMPC in the corridor, obstacles stepped by their motion model.
EpisodeResult runCorridor(std::vector<std::unique_ptr<ofnav::ObstacleMotion>>& obstacles,
                          const Corridor& c, int max_steps) {
  Ofmpc ctl(c.field, UnicycleLimits{}, kRobotRadius, kDt);
  ctl.reset(c.path);
  ofnav::Pose2 pose{1.0, 2.0, 0.0};
  UnicycleCommand prev{};
  EpisodeResult r;
  const UnicycleLimits lim;
  for (int k = 0; k < max_steps; ++k) {
    std::vector<ObstacleState> seen;
    for (const auto& o : obstacles) seen.push_back(o->state());
    const UnicycleCommand u = ctl.compute({pose, prev, seen}).command;
    EXPECT_LE(u.v, lim.v_max + 1e-12);
    EXPECT_GE(u.v, lim.v_min - 1e-12);
    EXPECT_LE(std::abs(u.omega), lim.omega_max + 1e-12);
    EXPECT_LE(std::abs(u.v - prev.v), lim.a_max * kDt + 1e-12);
    if (k > 40) r.min_speed_moving = std::min(r.min_speed_moving, u.v);
    pose = ofnav::integrateArc(pose, u, kDt);
    prev = u;
    for (auto& o : obstacles) o->step(kDt);
    for (const auto& o : obstacles) {
      const auto& s = o->state();
      r.min_separation = std::min(
          r.min_separation, (Vec2(pose.x, pose.y) - s.position).norm() - kRobotRadius - s.radius);
    }
    r.steps = k + 1;
    if ((Vec2(pose.x, pose.y) - c.path.goal()).norm() <= 0.25) {
      r.reached = true;
      break;
    }
  }
  return r;
}

}  // namespace

TEST(OfmpcScene, LetsACrossingObstaclePassThenReachesTheGoal) {
  // An open plane (no walls) and a straight reference along y = 2. An obstacle (r = 0.25 m)
  // crosses it at x = 6 from above at 0.4 m/s, timed to reach the path when the robot would:
  // at full speed the robot reaches x = 6 after about 5.5 s, the obstacle y = 2 after
  // (4.2 - 2) / 0.4 = 5.5 s. OFMPC slows or stops, lets it pass, and then arrives.
  Corridor c;
  c.field = DistanceField(c.grid, {ofnav::UnknownCells::Occupied, false});
  std::vector<std::unique_ptr<ofnav::ObstacleMotion>> obstacles;
  const ofnav::StaticWorld world(c.field);
  obstacles.push_back(std::make_unique<ofnav::LinearMotion>(
      world, ObstacleState{{6.0, 4.2}, {0.0, -0.4}, 0.25, true}));
  const EpisodeResult r = runCorridor(obstacles, c, 2000);
  EXPECT_TRUE(r.reached) << "steps " << r.steps;
  EXPECT_GT(r.min_separation, 0.0);    // never touched
  EXPECT_LT(r.min_speed_moving, 0.5);  // it did slow down for the obstacle
}

TEST(OfmpcScene, WithoutObstaclesItDrivesTheCorridorAtSpeed) {
  // 18 m at up to 1 m/s with a 1 s ramp and a goal approach: well under 30 s (600 steps).
  Corridor c;
  std::vector<std::unique_ptr<ofnav::ObstacleMotion>> none;
  const EpisodeResult r = runCorridor(none, c, 600);
  EXPECT_TRUE(r.reached);
  EXPECT_LT(r.steps, 500);
}
