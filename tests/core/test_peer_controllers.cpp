// The peer baselines: Regulated Pure Pursuit (Nav2) and the Dynamic Window Approach (Fox et al.
// 1997), with hand-worked values. The shared checks (goal, limits, wall, determinism) are the
// conformance suite in tests/eval.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <utility>

#include "ofnav/control/dwa.hpp"
#include "ofnav/control/regulated_pure_pursuit.hpp"
#include "ofnav/world/unicycle.hpp"

namespace ofnav {
namespace {

constexpr double kDt = 0.05;
constexpr double kRadius = 0.12;

struct OpenPlane {
  OccupancyGrid grid{100, 60, 0.2};
  DistanceField field{grid, {UnknownCells::Occupied, false}};
};

TEST(RegulatedPurePursuit, LookaheadCurvatureAndCurvatureRegulation) {
  // Path along y = 6.3 from x = 2 to 18; robot at (5, 6) heading +x at v = 0.4 m/s.
  // Look-ahead: clamp(0.4 * 1.5 = 0.6, 0.3, 0.9) = 0.6 m. Progress: the projection x = 5, so
  // the carrot is (5.6, 6.3): (0.6, 0.3) in the robot frame. kappa = 2 * 0.3 / (0.36 + 0.09)
  // = 1.3333 1/m, radius 0.75 m < 0.9 m: v = 1.0 * 0.75 / 0.9 = 0.8333 m/s; omega = v * kappa
  // = 1.111 rad/s > 20 deg/s, so v = 0.349066 / 1.3333 = 0.261799 m/s (still >= the 0.25 m/s
  // floor). Then the acceleration limit from 0.4 m/s: 0.4 - 0.05 = 0.35 m/s at most down, so
  // v = max(0.261799, 0.35) = 0.35; omega: from 0, +0.05 rad/s.
  OpenPlane plane;
  RegulatedPurePursuit rpp(plane.field, UnicycleLimits{}, kRadius, kDt);
  rpp.reset(ReferencePath({{2.0, 6.3}, {18.0, 6.3}}));
  const UnicycleCommand u = rpp.compute({{5.0, 6.0, 0.0}, {0.4, 0.0}, {}}).command;
  EXPECT_NEAR(rpp.lastStep().lookahead_m, 0.6, 1e-12);
  EXPECT_NEAR(rpp.lastStep().carrot.x(), 5.6, 1e-9);
  EXPECT_NEAR(rpp.lastStep().curvature, 4.0 / 3.0, 1e-9);
  EXPECT_FALSE(rpp.lastStep().rotating_to_heading);
  EXPECT_NEAR(u.v, 0.35, 1e-12);
  EXPECT_NEAR(u.omega, 0.05, 1e-12);
  // Without the acceleration limits the regulated command itself shows.
  UnicycleLimits loose;
  loose.a_max = loose.alpha_max = 100.0;
  RegulatedPurePursuit free(plane.field, loose, kRadius, kDt);
  free.reset(ReferencePath({{2.0, 6.3}, {18.0, 6.3}}));
  const UnicycleCommand w = free.compute({{5.0, 6.0, 0.0}, {0.4, 0.0}, {}}).command;
  EXPECT_NEAR(w.v, 0.3490658503988659 / (4.0 / 3.0), 1e-9);
  EXPECT_NEAR(w.omega, 0.3490658503988659, 1e-9);
}

TEST(RegulatedPurePursuit, RotatesToHeadingWhenTheCarrotIsBehind) {
  // Robot heading -x, path toward +x: the carrot is at 180 deg > 0.785 rad, so it turns in place
  // at min(1.8, omega_max) (the acceleration limit gives 0.05 rad/s in the first step).
  OpenPlane plane;
  RegulatedPurePursuit rpp(plane.field, UnicycleLimits{}, kRadius, kDt);
  rpp.reset(ReferencePath({{5.0, 6.0}, {15.0, 6.0}}));
  const UnicycleCommand u = rpp.compute({{5.0, 6.0, 3.0}, {0.0, 0.0}, {}}).command;
  EXPECT_TRUE(rpp.lastStep().rotating_to_heading);
  EXPECT_EQ(u.v, 0.0);
  EXPECT_NEAR(std::abs(u.omega), 0.05, 1e-12);
}

TEST(RegulatedPurePursuit, StopsWhenTheProjectedCommandWouldCollide) {
  // An obstacle standing 0.6 m ahead on the path: at 0.5 m/s the 1 s projection reaches it
  // (contact at 0.12 + 0.25 = 0.37 m), so the robot brakes; without it the robot keeps going.
  OpenPlane plane;
  RegulatedPurePursuit rpp(plane.field, UnicycleLimits{}, kRadius, kDt);
  rpp.reset(ReferencePath({{2.0, 6.0}, {18.0, 6.0}}));
  const std::vector<ObstacleState> obs{{{5.6, 6.0}, {0.0, 0.0}, 0.25, true}};
  const UnicycleCommand u = rpp.compute({{5.0, 6.0, 0.0}, {0.5, 0.0}, obs}).command;
  EXPECT_TRUE(rpp.lastStep().collision_ahead);
  EXPECT_NEAR(u.v, 0.45, 1e-12);  // braking at a_max
  const UnicycleCommand free = rpp.compute({{5.0, 6.0, 0.0}, {0.5, 0.0}, {}}).command;
  EXPECT_FALSE(rpp.lastStep().collision_ahead);
  EXPECT_NEAR(free.v, 0.55, 1e-12);
}

TEST(RegulatedPurePursuit, SlowsNearStaticObstaclesInProportionToTheClearance) {
  // A wall of cells along y in [6.6, 6.8] m; the robot on a straight path along y = 6.2, facing
  // along it (curvature 0, so only the proximity heuristic acts). Exact distance to the wall
  // 0.4 m, clearance 0.4 - 0.12 = 0.28 m < cost_scaling_dist 0.6 m: v = 1.0 * gain 1.0 * 0.28 /
  // 0.6 = 0.46667 m/s (above the 0.25 m/s floor). The acceleration bounds are loosened so the
  // regulated speed shows; with the heuristic off the robot keeps desired_linear_vel.
  OccupancyGrid grid{100, 60, 0.2};
  for (int x = 0; x < 100; ++x) grid.set({x, 33}, CellState::Occupied);
  const DistanceField field(grid, {UnknownCells::Occupied, false});
  UnicycleLimits loose;
  loose.a_max = loose.alpha_max = 100.0;
  const ReferencePath path({{2.0, 6.2}, {18.0, 6.2}});
  const ControlInput in{{5.0, 6.2, 0.0}, {0.5, 0.0}, {}};
  RegulatedPurePursuit rpp(field, loose, kRadius, kDt);
  rpp.reset(path);
  EXPECT_NEAR(rpp.compute(in).command.v, 0.28 / 0.6, 1e-9);
  EXPECT_FALSE(rpp.lastStep().collision_ahead);
  RegulatedPurePursuitParams off;
  off.use_cost_regulated_linear_velocity_scaling = false;
  RegulatedPurePursuit plain(field, loose, kRadius, kDt, off);
  plain.reset(path);
  EXPECT_NEAR(plain.compute(in).command.v, 1.0, 1e-12);
}

TEST(RegulatedPurePursuit, SlowsOnTheApproachToTheGoalDownToItsFloor) {
  // Straight path ending at x = 18 on the open plane, the robot on it facing the end. The
  // approach scaling multiplies v by remaining / approach_velocity_scaling_dist (0.6 m), not
  // below min_approach_linear_velocity (set to 0.4 m/s here). 0.3 m left: 1.0 * 0.3 / 0.6 =
  // 0.5 m/s; 0.22 m left: 0.3667 -> the floor, 0.4 m/s; 1 m left: unscaled, 1.0 m/s.
  OpenPlane plane;
  UnicycleLimits loose;
  loose.a_max = loose.alpha_max = 100.0;
  RegulatedPurePursuitParams p;
  p.min_approach_linear_velocity = 0.4;
  const ReferencePath path({{2.0, 6.0}, {18.0, 6.0}});
  for (const auto& [x, expected] :
       {std::pair{17.7, 0.5}, std::pair{17.78, 0.4}, std::pair{17.0, 1.0}}) {
    SCOPED_TRACE(x);
    RegulatedPurePursuit rpp(plane.field, loose, kRadius, kDt, p);
    rpp.reset(path);
    EXPECT_NEAR(rpp.compute({{x, 6.0, 0.0}, {0.5, 0.0}, {}}).command.v, expected, 1e-9);
  }
}

TEST(RegulatedPurePursuit, InvalidParametersNameTheField) {
  OpenPlane plane;
  RegulatedPurePursuitParams p;
  p.max_lookahead_dist = 0.1;  // below min_lookahead_dist
  try {
    RegulatedPurePursuit rpp(plane.field, UnicycleLimits{}, kRadius, kDt, p);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rpp.max_lookahead_dist"), std::string::npos) << e.what();
  }
}

TEST(Dwa, SamplesOnlyTheDynamicWindow) {
  // From (v, omega) = (0.5, 0.1) the window is [0.45, 0.55] x [0.05, 0.15] (a_max = alpha_max =
  // 1, dt = 0.05): on an open plane the chosen command lies inside it, and all 400 samples are
  // admissible.
  OpenPlane plane;
  Dwa dwa(plane.field, UnicycleLimits{}, kRadius, kDt);
  dwa.reset(ReferencePath({{2.0, 6.0}, {18.0, 6.0}}));
  const UnicycleCommand u = dwa.compute({{5.0, 6.0, 0.0}, {0.5, 0.1}, {}}).command;
  EXPECT_EQ(dwa.lastStep().admissible, 400);
  EXPECT_GE(u.v, 0.45 - 1e-12);
  EXPECT_LE(u.v, 0.55 + 1e-12);
  EXPECT_GE(u.omega, 0.05 - 1e-12);
  EXPECT_LE(u.omega, 0.15 + 1e-12);
  // Heading +x on a path along +x with nothing around: speed up, and turn back toward the path
  // heading (the smallest omega of the window).
  EXPECT_NEAR(u.v, 0.55, 1e-12);
  EXPECT_NEAR(u.omega, 0.05, 1e-12);
}

TEST(Dwa, DiscardsSamplesThatCannotStopBeforeAnObstacle) {
  // A standing obstacle 0.9 m ahead: contact (within the 0.05 m margin) once the robot centre
  // is 0.12 + 0.25 + 0.05 = 0.42 m from it, i.e. after 0.48 m. From 1 m/s braking needs 0.5 m
  // (plus one period), so no sample of the window around 1 m/s is admissible on the straight
  // arcs, and the fallback brakes: v = 0.95.
  OpenPlane plane;
  Dwa dwa(plane.field, UnicycleLimits{}, kRadius, kDt);
  dwa.reset(ReferencePath({{2.0, 6.0}, {18.0, 6.0}}));
  const std::vector<ObstacleState> obs{{{5.9, 6.0}, {0.0, 0.0}, 0.25, true}};
  const UnicycleCommand u = dwa.compute({{5.0, 6.0, 0.0}, {1.0, 0.0}, obs}).command;
  EXPECT_LT(dwa.lastStep().admissible, 400);
  EXPECT_LE(u.v, 0.95 + 1e-12);
}

TEST(Dwa, DoesNotTurnBackRightAfterTheTurnFlipped) {
  // Path along y = 6; the window around (0.5, 0) spans omega in [-0.05, 0.05], sampled at
  // -0.05 + 0.1 j / 19. Heading +0.05 (left of the path): it turns right (omega < 0). Heading
  // -0.05: it turns left, a flip. Back at +0.05 (turned 0.1 < 0.2 rad, moved 0 < 0.05 m since
  // the flip) the samples turning right are skipped, so the smallest allowed is j = 10,
  // -0.05 + 0.1 * 10 / 19 = +0.00263 rad/s. Moved 0.06 m, the rule
  // lets go and it turns right again.
  OpenPlane plane;
  Dwa dwa(plane.field, UnicycleLimits{}, kRadius, kDt);
  dwa.reset(ReferencePath({{2.0, 6.0}, {18.0, 6.0}}));
  EXPECT_LT(dwa.compute({{5.0, 6.0, 0.05}, {0.5, 0.0}, {}}).command.omega, 0.0);
  EXPECT_GT(dwa.compute({{5.0, 6.0, -0.05}, {0.5, 0.0}, {}}).command.omega, 0.0);
  const UnicycleCommand held = dwa.compute({{5.0, 6.0, 0.05}, {0.5, 0.0}, {}}).command;
  EXPECT_TRUE(dwa.lastStep().turn_locked);
  EXPECT_NEAR(held.omega, -0.05 + 0.1 * 10 / 19.0, 1e-12);
  const UnicycleCommand free = dwa.compute({{5.06, 6.0, 0.05}, {0.5, 0.0}, {}}).command;
  EXPECT_FALSE(dwa.lastStep().turn_locked);
  EXPECT_LT(free.omega, 0.0);
}

// A wall of cells across x in [6.0, 6.2] m from y = 0 up to (not including) `top_m`.
struct WallAhead {
  OccupancyGrid grid{100, 60, 0.2};
  DistanceField field;
  explicit WallAhead(double top_m) : field(makeField(grid, top_m)) {}
  static DistanceField makeField(OccupancyGrid& grid, double top_m) {
    for (int y = 0; y * 0.2 < top_m - 1e-9; ++y) grid.set({30, y}, CellState::Occupied);
    return DistanceField(grid, {UnknownCells::Occupied, false});
  }
};

TEST(Dwa, TurnsOnTheSpotWhenItHasBrakedInsideTheMargin) {
  // Robot at rest 0.04 m from the wall (centre x = 6.0 - 0.12 - 0.04 = 5.84), facing it, the
  // path ahead through the wall (the heading term keeps aiming at it). Every sample that moves
  // closes the 0.04 m gap, so none is admissible; turning on the spot keeps the gap and is (the
  // contact margin is min(0.05, 0.04) here, not 0.05, or it too would be a first-step contact).
  // Step 5 turns at the window's edge from rest, alpha_max dt = 0.05 rad/s; the headings that
  // open the gap again are beyond 90 deg either way, so the tie goes to the path's side
  // (straight ahead: left).
  WallAhead scene(12.0);
  Dwa dwa(scene.field, UnicycleLimits{}, kRadius, kDt);
  dwa.reset(ReferencePath({{5.84, 6.0}, {10.0, 6.0}}));
  ASSERT_NEAR(scene.field.obstacleDistance({5.84, 6.0}) - kRadius, 0.04, 1e-9);
  const UnicycleCommand u = dwa.compute({{5.84, 6.0, 0.0}, {0.0, 0.0}, {}}).command;
  EXPECT_GT(dwa.lastStep().admissible, 0);
  EXPECT_EQ(dwa.lastStep().admissible_moving, 0);
  EXPECT_TRUE(dwa.lastStep().escaping);
  EXPECT_EQ(u.v, 0.0);
  EXPECT_NEAR(u.omega, 0.05, 1e-12);
  // Closed loop: it keeps turning the same way until it can drive, then drives, and never
  // touches the wall or closes the gap it started with.
  Pose2 pose{5.84, 6.0, 0.0};
  UnicycleCommand previous = u;
  bool moved = false;
  for (int k = 0; k < 400 && !moved; ++k) {
    pose = integrateArc(pose, previous, kDt);
    ASSERT_GE(scene.field.obstacleDistance({pose.x, pose.y}) - kRadius, 0.04 - 1e-9) << k;
    previous = dwa.compute({pose, previous, {}}).command;
    if (!dwa.lastStep().escaping) {
      moved = previous.v > 0.0;
    } else {
      EXPECT_GT(previous.omega, 0.0) << k;  // one direction while it lasts
    }
  }
  EXPECT_TRUE(moved);
}

TEST(Dwa, TheEscapeNeverReverses) {
  // A robot allowed to reverse (v_min = -0.5) in a slot of a 0.05 m grid: walls at x >= 6.0
  // and x < 5.70, centre 5.85, so 0.03 m ahead and behind, both inside the margin. Forward
  // closes the one gap and reversing the other, so nothing that moves is admissible. The
  // window from rest reaches v = -0.05; 21 v samples put one at v = 0 exactly, so turning on
  // the spot is admissible and the escape turns with v = 0. With 20 (none at 0) nothing is
  // admissible, and the brake must stop, not reverse, too.
  OccupancyGrid grid(400, 240, 0.05);
  for (int y = 0; y < 240; ++y) {
    for (int x = 0; x < 400; ++x) {
      if (x >= 120 || x < 114) grid.set({x, y}, CellState::Occupied);
    }
  }
  const DistanceField field(grid, {UnknownCells::Occupied, false});
  ASSERT_NEAR(field.obstacleDistance({5.85, 6.0}) - kRadius, 0.03, 1e-9);
  UnicycleLimits reverse;
  reverse.v_min = -0.5;
  DwaParams params;
  params.v_samples = 21;
  Dwa dwa(field, reverse, kRadius, kDt, params);
  dwa.reset(ReferencePath({{5.85, 6.0}, {5.85, 9.0}}));
  const UnicycleCommand u = dwa.compute({{5.85, 6.0, 0.0}, {0.0, 0.0}, {}}).command;
  EXPECT_GT(dwa.lastStep().admissible, 0);
  EXPECT_EQ(dwa.lastStep().admissible_moving, 0);
  EXPECT_TRUE(dwa.lastStep().escaping);
  EXPECT_EQ(u.v, 0.0);
  EXPECT_NEAR(std::abs(u.omega), 0.05, 1e-12);
  Dwa coarse(field, reverse, kRadius, kDt);
  coarse.reset(ReferencePath({{5.85, 6.0}, {5.85, 9.0}}));
  EXPECT_EQ(coarse.compute({{5.85, 6.0, 0.0}, {0.0, 0.0}, {}}).command.v, 0.0);
  EXPECT_EQ(coarse.lastStep().admissible, 0);
}

TEST(Dwa, AnEscapeWhileTheTurnIsLockedTurnsTheLockedWay) {
  // The oscillation rule's reset distance and angle set out of reach, so the lock lasts. Two
  // steps in the open (gap 0.76 m) flip the turn from right to left. Then, at rest at heading
  // -0.05 rad facing the wall 0.04 m away, a fresh escape turns right: the headings that open
  // the gap lie beyond 90 deg, reached at 18 steps of 5 deg turning right (-0.05 - 18 * 0.0873
  // = -1.62 rad) and at 19 turning left. The lock holds left: omega = +alpha_max dt = +0.05.
  WallAhead scene(12.0);
  DwaParams params;
  params.oscillation_reset_dist_m = 100.0;
  params.oscillation_reset_angle_rad = 3.14;
  const ReferencePath path({{2.0, 6.0}, {5.84, 6.0}, {10.0, 6.0}});
  Dwa dwa(scene.field, UnicycleLimits{}, kRadius, kDt, params);
  dwa.reset(path);
  EXPECT_LT(dwa.compute({{5.0, 6.0, 0.05}, {0.5, 0.0}, {}}).command.omega, 0.0);
  EXPECT_GT(dwa.compute({{5.0, 6.0, -0.05}, {0.5, 0.0}, {}}).command.omega, 0.0);
  const UnicycleCommand u = dwa.compute({{5.84, 6.0, -0.05}, {0.0, 0.0}, {}}).command;
  EXPECT_TRUE(dwa.lastStep().turn_locked);
  EXPECT_TRUE(dwa.lastStep().escaping);
  EXPECT_NEAR(u.omega, 0.05, 1e-12);
  Dwa fresh(scene.field, UnicycleLimits{}, kRadius, kDt, params);
  fresh.reset(path);
  EXPECT_NEAR(fresh.compute({{5.84, 6.0, -0.05}, {0.0, 0.0}, {}}).command.omega, -0.05, 1e-12);
  EXPECT_TRUE(fresh.lastStep().escaping);
  EXPECT_FALSE(fresh.lastStep().turn_locked);
}

TEST(Dwa, RecoversFromACornerItBrakedInto) {
  // The S1 failure in miniature: the wall ends at y = 7 and the path runs up beside it and round
  // its end to (9, 8). The robot has braked 0.04 m from the wall, facing it. Before the margin
  // was taken relative to the gap it has, no sample at all was admissible here and the robot
  // stood until the run timed out; now it turns, drives round the end and reaches the goal
  // without touching anything.
  WallAhead scene(7.0);
  Dwa dwa(scene.field, UnicycleLimits{}, kRadius, kDt);
  const ReferencePath path({{4.0, 6.0}, {5.6, 6.0}, {5.6, 8.0}, {9.0, 8.0}});
  dwa.reset(path);
  Pose2 pose{5.84, 6.0, 0.0};
  UnicycleCommand previous{};
  bool reached = false;
  for (int k = 0; k < 1200 && !reached; ++k) {  // 60 s
    previous = dwa.compute({pose, previous, {}}).command;
    pose = integrateArc(pose, previous, kDt);
    ASSERT_GE(scene.field.obstacleDistance({pose.x, pose.y}), kRadius) << k;
    reached = (Vec2(pose.x, pose.y) - path.goal()).norm() < 0.2;
  }
  EXPECT_TRUE(reached) << pose.x << ", " << pose.y;
}

}  // namespace
}  // namespace ofnav
