// The escape layer (control/evasion.hpp) and ofnav-mpc (control/ofnav_mpc.hpp): hand-worked
// rollouts, the order of outcomes, and the controller's two promises: a standing robot with an
// obstacle on a collision course moves, and one with no threat is left to OFMPC.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "ofnav/control/evasion.hpp"
#include "ofnav/control/ofnav_mpc.hpp"
#include "ofnav/control/regulated_pure_pursuit.hpp"
#include "ofnav/map/distance_field.hpp"

namespace ofnav {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDt = 0.05;
constexpr double kRobotRadius = 0.12;

// An open 20 m x 4 m plane (no border walls) and a straight reference along y = 2.
struct Plane {
  OccupancyGrid grid{100, 20, 0.2};
  DistanceField field{grid, {UnknownCells::Occupied, false}};
  ReferencePath path{{{1.0, 2.0}, {19.0, 2.0}}};
  EvasionContext context() const {
    return {field, path, UnicycleLimits{}, kRobotRadius, kDt, 0.6, EvasionParams{}};
  }
  /// The horizon's prediction of one obstacle.
  ObstaclePrediction predict(const ObstacleState& o) const {
    ObstaclePrediction prediction;
    prediction.predict(std::span(&o, 1), field, kDt, horizonSteps(EvasionParams{}, kDt));
    return prediction;
  }
};

TEST(Evasion, AStandingRobotIsHitWhenTheObstacleArrives) {
  // Robot at rest at (5, 2); an obstacle (r = 0.25) at (6.5, 2) walks at it at 0.5 m/s.
  // Contact (gap < margin 0.05) when 1.5 - 0.5 t = 0.12 + 0.25 + 0.05 = 0.42: t = 2.16 s,
  // inside the 4 s horizon.
  Plane p;
  const ObstacleState o{{6.5, 2.0}, {-0.5, 0.0}, 0.25, true};
  const ManeuverOutcome stand = rollOut({Maneuver::Kind::Hold, 0.0, 0.0}, {5.0, 2.0, 0.0}, 4.0,
                                        {0.0, 0.0}, p.predict(o), p.context());
  EXPECT_TRUE(stand.static_clear);
  EXPECT_NEAR(stand.contact_s, 2.16, 1e-9);
  EXPECT_FALSE(stand.clear());
  // Walking away instead: never closer than its start, 1.5 - 0.37 = 1.13 m.
  const ObstacleState away{{6.5, 2.0}, {0.5, 0.0}, 0.25, true};
  const ManeuverOutcome wait = rollOut({Maneuver::Kind::Hold, 0.0, 0.0}, {5.0, 2.0, 0.0}, 4.0,
                                       {0.0, 0.0}, p.predict(away), p.context());
  EXPECT_TRUE(wait.clear());
  EXPECT_NEAR(wait.min_gap_m, 1.13, 1e-9);
  EXPECT_EQ(wait.progress_m, 0.0);
}

TEST(Evasion, ARolloutWithinTheMarginGoesOnToTheHit) {
  // The standing robot of the test above, the obstacle at 0.5 m/s from 1.5 m: within the
  // margin at t = 2.16 s (gap 0.05 m), touching (gap 0) when 1.5 - 0.5 t = 0.37: t = 2.26 s,
  // with the robot at rest.
  Plane p;
  const ObstacleState o{{6.5, 2.0}, {-0.5, 0.0}, 0.25, true};
  const ManeuverOutcome stand = rollOut({Maneuver::Kind::Hold, 0.0, 0.0}, {5.0, 2.0, 0.0}, 4.0,
                                        {0.0, 0.0}, p.predict(o), p.context());
  EXPECT_NEAR(stand.contact_s, 2.16, 1e-9);
  EXPECT_NEAR(stand.hit_s, 2.26, 1e-9);
  EXPECT_FALSE(stand.hit_moving);
  EXPECT_LT(stand.min_gap_m, 0.0);  // the gap is followed to the hit
  // Driving at it at 0.5 m/s, held 2 s: the closing speed is 1 m/s, so the gap of 1.13 m is
  // gone at t = 1.13 s, with the robot still at 0.5 m/s: hit moving.
  EvasionContext hold2 = p.context();
  hold2.params.hold_s = 2.0;
  const ManeuverOutcome drive = rollOut({Maneuver::Kind::Hold, 0.5, 0.0}, {5.0, 2.0, 0.0}, 4.0,
                                        {0.5, 0.0}, p.predict(o), hold2);
  EXPECT_NEAR(drive.hit_s, 1.13, 1e-9);
  EXPECT_TRUE(drive.hit_moving);
  // Passing 0.4 m beside the robot's centre (gap 0.03 m) comes within the margin, never touches.
  const ObstacleState beside{{6.5, 2.4}, {-0.5, 0.0}, 0.25, true};
  const ManeuverOutcome graze = rollOut({Maneuver::Kind::Hold, 0.0, 0.0}, {5.0, 2.0, 0.0}, 4.0,
                                        {0.0, 0.0}, p.predict(beside), p.context());
  EXPECT_LT(graze.contact_s, kInf);
  EXPECT_EQ(graze.hit_s, kInf);
  EXPECT_NEAR(graze.min_gap_m, 0.4 - 0.37, 1e-9);
}

TEST(Evasion, TheClosestApproachBetweenStepsIsExact) {
  // An obstacle crossing the standing robot's disc within one step: at 20 m/s from (4.7, 2.6)
  // going (+x) it passes y = 2.6, 0.6 m beside the robot centre, never touching (gap 0.23 m):
  // min_gap is exact however fast it goes.
  Plane p;
  const ObstacleState fast{{4.7, 2.6}, {20.0, 0.0}, 0.25, true};
  const ManeuverOutcome o = rollOut({Maneuver::Kind::Hold, 0.0, 0.0}, {5.0, 2.0, 0.0}, 4.0,
                                    {0.0, 0.0}, p.predict(fast), p.context());
  EXPECT_NEAR(o.min_gap_m, 0.6 - 0.37, 1e-9);
  EXPECT_TRUE(o.clear());
}

TEST(Evasion, APredictionTurnsOffAWallInsteadOfWalkingThroughIt) {
  // A 20 m x 4 m room with walls (the border counts as blocked, 0.2 m cells): a disc
  // (r = 0.25) at (5, 3.5) moving (+0.4, +0.4) m/s, 0.02 m a step. Constant velocity would take
  // it into the wall: the step that would end at y = 3.76 (0.24 m from the wall) is mirrored
  // at y = 3.74 (step 12, t = 0.6 s, x = 5.24) about the wall's normal (0, -1), so vy = -0.4
  // from there and y(3 s) = 3.74 - 0.4 * 2.4 = 2.78, while x = 5 + 0.4 * 3 = 6.2 is untouched.
  OccupancyGrid grid(100, 20, 0.2);
  DistanceField walled(grid, {UnknownCells::Occupied, true});
  const ObstacleState o{{5.0, 3.5}, {0.4, 0.4}, 0.25, true};
  ObstaclePrediction prediction;
  prediction.predict(std::span(&o, 1), walled, kDt, 60);
  // The wall splits the track. Its other ways off: x mirrored, (-0.4, +0.4), still walks into
  // the wall (not clear); y mirrored is the normal's own mirror; straight back, (-0.4, -0.4),
  // is a second track: at 3 s, (5.24 - 0.4 * 2.4, 3.74 - 0.4 * 2.4) = (4.28, 2.78).
  ASSERT_EQ(prediction.count(), 2);
  const Vec2 end = prediction.at(0, 60);
  EXPECT_NEAR(end.x(), 6.2, 1e-9);
  EXPECT_NEAR(end.y(), 2.78, 1e-9);
  EXPECT_NEAR(prediction.at(1, 60).x(), 4.28, 1e-9);
  EXPECT_NEAR(prediction.at(1, 60).y(), 2.78, 1e-9);
  for (int k = 0; k <= 12; ++k) EXPECT_EQ(prediction.at(1, k), prediction.at(0, k)) << k;
  EXPECT_DOUBLE_EQ(prediction.radius(1), 0.25);
  for (int i = 0; i < 2; ++i) {
    for (int k = 0; k <= 60; ++k) EXPECT_TRUE(walled.isClear(prediction.at(i, k), 0.25)) << k;
  }
  // Without walls the same disc flies straight, on one track: (5 + 1.2, 3.5 + 1.2).
  Plane p;
  const ObstaclePrediction open = p.predict(o);
  ASSERT_EQ(open.count(), 1);
  EXPECT_NEAR(open.at(0, 60).x(), 6.2, 1e-9);
  EXPECT_NEAR(open.at(0, 60).y(), 4.7, 1e-9);
}

TEST(Evasion, ADiscThatMeetsACornerMayLeaveItByEitherFace) {
  // A 2 x 2-cell block (0.2 m cells) covering [1.0, 1.4] x [1.0, 1.4] in an open 4 m x 4 m
  // plane. A disc (r = 0.25) at (0.55, 0.55) heads for its corner (1, 1) at (+0.4, +0.4) m/s,
  // 0.02 m a step. Its distance to the corner is sqrt(2) (1 - x) once both x < 1 and y < 1,
  // so it would touch it (distance < 0.25) when 1 - x < 0.1768: the step to x = 0.83
  // (1 - x = 0.17, step 14) is the first that is not clear, met at x = y = 0.81 (step 13).
  // The corner's normal is the diagonal (-1, -1) / sqrt(2): its mirror is straight back,
  // (-0.4, -0.4). The faces give two more tracks: x mirrored, (-0.4, +0.4), and y mirrored,
  // (+0.4, -0.4), each clear of the block (it moves away from the face it mirrors off). Three
  // tracks; at step 13 + 20 (1 s on), (0.81 -+ 0.4, 0.81 +- 0.4).
  OccupancyGrid grid(20, 20, 0.2);
  for (int r = 5; r <= 6; ++r) {
    for (int c = 5; c <= 6; ++c) grid.set(Cell{c, r}, CellState::Occupied);
  }
  DistanceField field(grid, {UnknownCells::Occupied, false});
  const ObstacleState o{{0.55, 0.55}, {0.4, 0.4}, 0.25, true};
  ObstaclePrediction prediction;
  prediction.predict(std::span(&o, 1), field, kDt, 40);
  ASSERT_EQ(prediction.count(), 3);
  EXPECT_NEAR(prediction.at(0, 33).x(), 0.41, 1e-9);  // straight back
  EXPECT_NEAR(prediction.at(0, 33).y(), 0.41, 1e-9);
  EXPECT_NEAR(prediction.at(1, 33).x(), 0.41, 1e-9);  // x mirrored
  EXPECT_NEAR(prediction.at(1, 33).y(), 1.21, 1e-9);
  EXPECT_NEAR(prediction.at(2, 33).x(), 1.21, 1e-9);  // y mirrored
  EXPECT_NEAR(prediction.at(2, 33).y(), 0.41, 1e-9);
}

/// One obstacle at 0.5 m/s whose heading is `heading`.
std::vector<ObstacleState> headingAt(double heading) {
  return {{{5.0, 2.0}, {0.5 * std::cos(heading), 0.5 * std::sin(heading)}, 0.25, true}};
}

TEST(TurnRateEstimator, AWindowOfSteadyTurningGivesItsRate) {
  // Heading 0.02 k rad at step k: 0.02 rad / 0.05 s = 0.4 rad/s. A 10-step window needs 10
  // heading changes, i.e. 11 headings; every change is the same, so its standard error is 0 and
  // nothing is shrunk.
  TurnRateEstimator e;
  for (int k = 0; k <= 9; ++k) {
    e.update(headingAt(0.02 * k), kDt, 10);
    EXPECT_EQ(e.rates()[0], 0.0) << k;  // the window is not full yet
  }
  e.update(headingAt(0.2), kDt, 10);
  EXPECT_NEAR(e.rates()[0], 0.4, 1e-9);
  // A jump of 2 rad in one step (a bounce off a wall) is no turn: the window starts again.
  e.update(headingAt(2.2), kDt, 10);
  EXPECT_EQ(e.rates()[0], 0.0);
  for (int k = 1; k <= 10; ++k) e.update(headingAt(2.2 - 0.02 * k), kDt, 10);
  EXPECT_NEAR(e.rates()[0], -0.4, 1e-9);
  // Absent, or too slow to have a heading: no rate, and the window starts again.
  std::vector<ObstacleState> gone = headingAt(0.0);
  gone[0].present = false;
  e.update(gone, kDt, 10);
  EXPECT_EQ(e.rates()[0], 0.0);
}

TEST(TurnRateEstimator, ATurnWithinTheNoiseOfTheHeadingsIsNotPredicted) {
  // The mean change is shrunk by one standard error. Changes alternating +0.05 / -0.03 rad:
  // mean 0.01 rad a step, sample std sqrt(10 * 0.04^2 / 9) = 0.04216, standard error
  // 0.04216 / sqrt(10) = 0.01333 > 0.01: the rate is 0. Alternating +0.05 / +0.01: mean 0.03,
  // deviations 0.02, standard error 0.00667, so (0.03 - 0.00667) / 0.05 = 0.4667 rad/s.
  TurnRateEstimator noisy, turning;
  double h1 = 0.0, h2 = 0.0;
  noisy.update(headingAt(h1), kDt, 10);
  turning.update(headingAt(h2), kDt, 10);
  for (int k = 0; k < 10; ++k) {
    h1 += k % 2 == 0 ? 0.05 : -0.03;
    h2 += k % 2 == 0 ? 0.05 : 0.01;
    noisy.update(headingAt(h1), kDt, 10);
    turning.update(headingAt(h2), kDt, 10);
  }
  EXPECT_EQ(noisy.rates()[0], 0.0);
  EXPECT_NEAR(turning.rates()[0], (0.03 - 0.02 * std::sqrt(10.0 / 9.0) / std::sqrt(10.0)) / kDt,
              1e-9);
}

TEST(Evasion, APerceivedTurnGoesOnAndFades) {
  // Heading 0, 1 m/s, turning at 0.5 rad/s, fade 2 s. Over step k the velocity has turned by
  // w fade (1 - q^(k+1)), q = exp(-dt / fade): between steps 40 and 41,
  // 0.5 * 2 * (1 - exp(-41 * 0.05 / 2)) = 0.6412 rad; in the long run it tends to
  // w fade = 1 rad. The speed is kept. Without a rate the track is straight.
  Plane p;
  const ObstacleState o{{2.0, 2.0}, {1.0, 0.0}, 0.25, true};
  const double rate = 0.5;
  ObstaclePrediction turning;
  turning.predict(std::span(&o, 1), p.field, kDt, 80, {}, {std::span(&rate, 1), 2.0});
  const Vec2 d = turning.at(0, 41) - turning.at(0, 40);
  EXPECT_NEAR(std::atan2(d.y(), d.x()), 0.5 * 2.0 * (1.0 - std::exp(-41 * kDt / 2.0)), 1e-6);
  EXPECT_NEAR(d.norm(), kDt, 1e-9);
  const ObstaclePrediction straight = p.predict(o);
  EXPECT_NEAR(straight.at(0, 80).y(), 2.0, 1e-12);
  EXPECT_GT(turning.at(0, 80).y(), 2.0 + 1.0);
  // A fade of 0 predicts no turn.
  ObstaclePrediction off;
  off.predict(std::span(&o, 1), p.field, kDt, 80, {}, {std::span(&rate, 1), 0.0});
  EXPECT_EQ(off.at(0, 80), straight.at(0, 80));
}

TEST(Evasion, OutcomesAreOrderedClearThenProgressThenLaterContact) {
  ManeuverOutcome clear_slow, clear_fast, hit_early, hit_late, wall;
  clear_slow.progress_m = 1.0;
  clear_fast.progress_m = 2.0;
  hit_early.contact_s = 0.5;
  hit_early.progress_m = 5.0;  // progress does not buy a contact
  hit_late.contact_s = 2.0;
  wall.static_clear = false;
  wall.contact_s = 2.5;
  EXPECT_TRUE(betterOutcome(clear_fast, clear_slow));
  EXPECT_TRUE(betterOutcome(clear_slow, hit_late));
  EXPECT_TRUE(betterOutcome(hit_late, hit_early));
  EXPECT_TRUE(betterOutcome(hit_early, wall));  // a wall is worse than a later obstacle
  EXPECT_FALSE(betterOutcome(clear_slow, clear_slow));
}

TEST(Evasion, AmongManeuversNoneOfWhichIsClearTheHitOnesComeLastAndTheMovingHitLastOfAll) {
  ManeuverOutcome graze, rest_early, rest_late, moving_late;
  graze.contact_s = 0.0;  // already within the margin, never touching
  rest_early.contact_s = 0.3;
  rest_early.hit_s = 0.5;
  rest_late.contact_s = 0.3;
  rest_late.hit_s = 1.5;
  moving_late.contact_s = 1.0;
  moving_late.hit_s = 3.0;
  moving_late.hit_moving = true;
  EXPECT_TRUE(betterOutcome(graze, rest_late));         // not hit before hit, whatever the margin
  EXPECT_TRUE(betterOutcome(rest_late, rest_early));    // then the later hit
  EXPECT_TRUE(betterOutcome(rest_early, moving_late));  // at rest before moving, even if sooner
  EXPECT_FALSE(betterOutcome(moving_late, rest_early));
}

TEST(Evasion, TheRemainderOfAManeuverIsWhatIsLeftToDrive) {
  // Hold (0.5, 0.1) for the 20 steps of hold_s, then (1.0, -0.2) for 20 more, then brake.
  Maneuver m{Maneuver::Kind::Hold, 0.5, 0.1, 0, true, 1.0, -0.2};
  const Maneuver a = remainderOf(m, 5, 20);  // 15 steps of the first target left
  EXPECT_EQ(a.hold_steps, 15);
  EXPECT_TRUE(a.second);
  EXPECT_DOUBLE_EQ(a.v, 0.5);
  const Maneuver b = remainderOf(m, 25, 20);  // 40 - 25 = 15 steps of the second left
  EXPECT_EQ(b.hold_steps, 15);
  EXPECT_FALSE(b.second);
  EXPECT_DOUBLE_EQ(b.v, 1.0);
  EXPECT_DOUBLE_EQ(b.omega, -0.2);
  const Maneuver c = remainderOf(m, 45, 20);  // both driven: only the brake is left
  EXPECT_DOUBLE_EQ(c.v, 0.0);
  EXPECT_DOUBLE_EQ(c.omega, 0.0);
  EXPECT_FALSE(c.second);
  // Driving the remainder from where 5 steps of m left the robot ends where m ends.
  Plane p;
  ObstaclePrediction none;
  none.predict({}, p.field, kDt, horizonSteps(EvasionParams{}, kDt));
  Pose2 x{5.0, 2.0, 0.0};
  UnicycleCommand u{0.5, 0.1};
  for (int k = 0; k < 5; ++k) x = integrateArc(x, u, kDt);
  const ManeuverOutcome whole = rollOut(m, {5.0, 2.0, 0.0}, 4.0, u, none, p.context());
  const ManeuverOutcome rest = rollOut(a, x, 4.0, u, none, p.context());
  EXPECT_EQ(rest.first.v, 0.5);
  EXPECT_EQ(whole.first.v, 0.5);
  EXPECT_TRUE(whole.clear());
  EXPECT_TRUE(rest.clear());
  // Both stand at the same place at the end (progress from the same s = 4): 0.5 m at 0.5 m/s,
  // 0.375 m accelerating to 1 m/s, 0.5 m at 1 m/s, 0.5 m braking = 1.875 m of arc, a little
  // less along the path for the turns.
  EXPECT_NEAR(whole.progress_m, 1.875, 0.03);
  EXPECT_NEAR(rest.progress_m, whole.progress_m, 1e-9);
}

TEST(Evasion, TheTwoSegmentSetIsEveryEscapeThenEveryHeldOne) {
  Plane p;
  std::array<Maneuver, kMaxManeuvers> m{};
  const int n = escapeManeuvers(p.context(), m);  // 2 pursuits + 15 held targets
  const std::vector<Maneuver> two = twoSegmentManeuvers(std::span<const Maneuver>(m.data(), n));
  ASSERT_EQ(two.size(), 17u * 15u);
  EXPECT_EQ(two[0].kind, Maneuver::Kind::FollowPath);
  EXPECT_TRUE(two[0].second);
  EXPECT_DOUBLE_EQ(two[0].v2, 0.0);
  EXPECT_DOUBLE_EQ(two[0].omega2, -UnicycleLimits{}.omega_max);
  EXPECT_DOUBLE_EQ(two.back().v2, 1.0);
  EXPECT_DOUBLE_EQ(two.back().omega2, UnicycleLimits{}.omega_max);
}

TEST(Evasion, TheEscapeSetCoversThePathAndTheLattice) {
  Plane p;
  std::array<Maneuver, kMaxManeuvers> m{};
  // Speeds {0, 0.5, 1} m/s: pursuit at 0.5 and 1, then 3 x 5 held targets = 17.
  const int n = escapeManeuvers(p.context(), m);
  ASSERT_EQ(n, 2 + 3 * 5);
  EXPECT_EQ(m[0].kind, Maneuver::Kind::FollowPath);
  EXPECT_DOUBLE_EQ(m[0].v, 0.5);
  EXPECT_DOUBLE_EQ(m[1].v, 1.0);
  EXPECT_EQ(m[2].kind, Maneuver::Kind::Hold);
  EXPECT_DOUBLE_EQ(m[2].omega, -UnicycleLimits{}.omega_max);
  EXPECT_DOUBLE_EQ(m[4].omega, 0.0);
  // A robot that can reverse (v_min = -0.3 m/s) adds one held row at v_min: 2 + 5 + 15 = 22,
  // the forward speeds unchanged (standing, 0 m/s, stays among them).
  EvasionContext reversing = p.context();
  reversing.limits.v_min = -0.3;
  ASSERT_EQ(escapeManeuvers(reversing, m), 22);
  EXPECT_DOUBLE_EQ(m[2].v, -0.3);
  EXPECT_DOUBLE_EQ(m[7].v, 0.0);
  EXPECT_DOUBLE_EQ(m[21].v, 1.0);
}

TEST(OfnavMpc, AStandingRobotOnACollisionCourseMoves) {
  // The robot stands at (5, 2) facing +y, 90 deg off the path (along +x), so RPP turns it in
  // place (v = 0). An obstacle (r = 0.25) comes at it from (3.8, 0.8) at (0.3, 0.3) m/s: the
  // centres are 1.2 sqrt(2) = 1.697 m apart and close at 0.424 m/s, so the gap falls below the
  // 0.05 m margin (distance 0.12 + 0.25 + 0.05 = 0.42 m) at (1.697 - 0.42) / 0.424 = 3.01 s,
  // inside the 4 s horizon. Standing there is predicted to be hit, so ofnav-mpc drives off.
  Plane p;
  OfnavMpc ctl(p.field, UnicycleLimits{}, kRobotRadius, kDt);
  ctl.reset(p.path);
  const ObstacleState o{{3.8, 0.8}, {0.3, 0.3}, 0.25, true};
  ControlInput in;
  in.pose = {5.0, 2.0, M_PI / 2};
  in.obstacles = std::span(&o, 1);
  const ControlResult r = ctl.compute(in);
  EXPECT_EQ(ctl.lastStep().tracker.v, 0.0) << "RPP itself turns in place here";
  EXPECT_TRUE(ctl.lastStep().threat);
  EXPECT_TRUE(ctl.lastStep().escaped);
  EXPECT_GT(r.command.v, 0.0);
  EXPECT_TRUE(ctl.lastStep().outcome.clear());
  EXPECT_EQ(ctl.stats().counter("evasion_escapes"), 1u);
}

TEST(OfnavMpc, AnObstacleFasterThanTheRobotIsOutrunWithTwoSegments) {
  // The robot stands at (5, 2) facing along the path (+x); an obstacle (r = 0.25) comes up
  // behind it from (3, 2) at 0.8 m/s. One segment cannot outrun it: accelerating at 1 m/s^2
  // for the 1 s hold (0.5 m), then braking (0.5 m) leaves the robot at x = 6 from t = 2 s,
  // and the obstacle is at 3 + 0.8 t = 6 - 0.42 (the 0.42 m of radii and margin) at
  // t = 3.225 s < 4 s: hit. Turning cannot help (20 deg/s moves it sideways by centimetres,
  // 0.42 m are needed). Two segments at 1 m/s, 1 s each: the robot covers 0.5 + 1 + 0.5 = 2 m
  // and stands at x = 7 from t = 3 s; the obstacle is at 3 + 3.2 = 6.2 at t = 4 s, 0.8 m
  // behind (gap 0.43 m): clear.
  Plane p;
  OfnavMpc ctl(p.field, UnicycleLimits{}, kRobotRadius, kDt);
  ctl.reset(p.path);
  ObstacleState o{{3.0, 2.0}, {0.8, 0.0}, 0.25, true};
  ControlInput in;
  in.pose = {5.0, 2.0, 0.0};
  in.obstacles = std::span(&o, 1);
  const ControlResult r = ctl.compute(in);
  EXPECT_TRUE(ctl.lastStep().threat);
  EXPECT_TRUE(ctl.lastStep().escaped);
  EXPECT_TRUE(ctl.lastStep().maneuver.second) << "a single segment is never clear here";
  EXPECT_TRUE(ctl.lastStep().outcome.clear());
  EXPECT_NEAR(r.command.v, 0.05, 1e-12);  // full acceleration, 1 m/s^2 for 0.05 s
  EXPECT_EQ(ctl.stats().counter("evasion_two_segment"), 1u);
  // The next steps drive the rest of the same plan while it stays clear.
  for (int k = 1; k <= 10; ++k) {
    in.previous = r.command;
    in.pose = integrateArc(in.pose, in.previous, kDt);
    o.position.x() += 0.8 * kDt;
    in.step = k;
    const ControlResult next = ctl.compute(in);
    in.previous = next.command;
    EXPECT_TRUE(ctl.lastStep().outcome.clear()) << "step " << k;
  }
  EXPECT_GE(ctl.stats().counter("evasion_two_segment"), 2u);
}

TEST(OfnavMpc, WithNoThreatItIsRpp) {
  // The same robot facing along the path, the obstacle walking away (and, second, none at
  // all): the command is RPP's own, bit for bit, and nothing is counted.
  Plane p;
  OfnavMpc ctl(p.field, UnicycleLimits{}, kRobotRadius, kDt);
  RegulatedPurePursuit ref(p.field, UnicycleLimits{}, kRobotRadius, kDt);
  ctl.reset(p.path);
  ref.reset(p.path);
  const ObstacleState away{{6.0, 3.0}, {0.35, 0.35}, 0.25, true};
  ControlInput in;
  in.pose = {5.0, 2.0, 0.0};
  in.obstacles = std::span(&away, 1);
  for (int k = 0; k < 40; ++k) {
    const ControlResult a = ctl.compute(in), b = ref.compute(in);
    ASSERT_EQ(a.command.v, b.command.v);
    ASSERT_EQ(a.command.omega, b.command.omega);
    ASSERT_EQ(a.status, b.status);
    in.previous = a.command;
    in.pose = integrateArc(in.pose, a.command, kDt);
    ++in.step;
  }
  EXPECT_EQ(ctl.stats().counter("evasion_threats"), 0u);
  // At the goal, with nothing around, the robot stands.
  ctl.reset(ReferencePath{{{5.0, 2.0}, {5.1, 2.0}}});
  ControlInput at_goal;
  at_goal.pose = {5.1, 2.0, 0.0};
  const ControlResult g = ctl.compute(at_goal);
  EXPECT_EQ(g.command.v, 0.0);
  EXPECT_EQ(g.status, ControlStatus::AtGoal);
  EXPECT_FALSE(ctl.lastStep().escaped);
}

}  // namespace
}  // namespace ofnav
