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
};

TEST(Evasion, AStandingRobotIsHitWhenTheObstacleArrives) {
  // Robot at rest at (5, 2); an obstacle (r = 0.25) at (6.5, 2) walks at it at 0.5 m/s.
  // Contact (gap < margin 0.05) when 1.5 - 0.5 t = 0.12 + 0.25 + 0.05 = 0.42: t = 2.16 s,
  // inside the 3 s horizon.
  Plane p;
  const ObstacleState o{{6.5, 2.0}, {-0.5, 0.0}, 0.25, true};
  const ManeuverOutcome stand = rollOut({Maneuver::Kind::Hold, 0.0, 0.0}, {5.0, 2.0, 0.0}, 4.0,
                                        {0.0, 0.0}, std::span(&o, 1), p.context());
  EXPECT_TRUE(stand.static_clear);
  EXPECT_NEAR(stand.contact_s, 2.16, 1e-9);
  EXPECT_FALSE(stand.clear());
  // Walking away instead: never closer than its start, 1.5 - 0.37 = 1.13 m.
  const ObstacleState away{{6.5, 2.0}, {0.5, 0.0}, 0.25, true};
  const ManeuverOutcome wait = rollOut({Maneuver::Kind::Hold, 0.0, 0.0}, {5.0, 2.0, 0.0}, 4.0,
                                       {0.0, 0.0}, std::span(&away, 1), p.context());
  EXPECT_TRUE(wait.clear());
  EXPECT_NEAR(wait.min_gap_m, 1.13, 1e-9);
  EXPECT_EQ(wait.progress_m, 0.0);
}

TEST(Evasion, TheClosestApproachBetweenStepsIsExact) {
  // An obstacle crossing the standing robot's disc within one step: at 20 m/s from (4.7, 2.6)
  // going (+x) it passes y = 2.6, 0.6 m beside the robot centre, never touching (gap 0.23 m):
  // min_gap is exact however fast it goes.
  Plane p;
  const ObstacleState fast{{4.7, 2.6}, {20.0, 0.0}, 0.25, true};
  const ManeuverOutcome o = rollOut({Maneuver::Kind::Hold, 0.0, 0.0}, {5.0, 2.0, 0.0}, 4.0,
                                    {0.0, 0.0}, std::span(&fast, 1), p.context());
  EXPECT_NEAR(o.min_gap_m, 0.6 - 0.37, 1e-9);
  EXPECT_TRUE(o.clear());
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
}

TEST(OfnavMpc, AStandingRobotOnACollisionCourseMoves) {
  // The robot stands at (5, 2) facing along the path; an obstacle comes down at it from the
  // front left, (6, 3) at (-0.35, -0.35) m/s: it reaches the robot's place in about 2 s.
  // OFMPC stops for it (its clearance is below d_safe), and standing there is predicted to be
  // hit, so ofnav-mpc drives on along the path, past the obstacle's line.
  Plane p;
  OfnavMpc ctl(p.field, UnicycleLimits{}, kRobotRadius, kDt);
  ctl.reset(p.path);
  const ObstacleState o{{6.0, 3.0}, {-0.35, -0.35}, 0.25, true};
  ControlInput in;
  in.pose = {5.0, 2.0, 0.0};
  in.obstacles = std::span(&o, 1);
  const ControlResult r = ctl.compute(in);
  EXPECT_LE(ctl.lastStep().tracker.v, 1e-12) << "OFMPC itself should stand here";
  EXPECT_TRUE(ctl.lastStep().threat);
  EXPECT_TRUE(ctl.lastStep().escaped);
  EXPECT_GT(r.command.v, 0.0);
  EXPECT_TRUE(ctl.lastStep().outcome.clear());
  EXPECT_EQ(ctl.stats().counter("evasion_escapes"), 1u);
}

TEST(OfnavMpc, WithNoThreatItIsItsTracker) {
  // The same robot, the obstacle walking away (and, second, none at all): the command is the
  // tracker's own, bit for bit, and nothing is counted.
  Plane p;
  OfnavMpc ctl(p.field, UnicycleLimits{}, kRobotRadius, kDt);
  Ofmpc ref(p.field, UnicycleLimits{}, kRobotRadius, kDt, OfmpcParams{});
  OfnavMpcParams with_rpp;
  with_rpp.tracker = Tracker::Rpp;
  OfnavMpc ctl_rpp(p.field, UnicycleLimits{}, kRobotRadius, kDt, {}, {}, with_rpp);
  RegulatedPurePursuit ref_rpp(p.field, UnicycleLimits{}, kRobotRadius, kDt);
  ctl_rpp.reset(p.path);
  ref_rpp.reset(p.path);
  ctl.reset(p.path);
  ref.reset(p.path);
  const ObstacleState away{{6.0, 3.0}, {0.35, 0.35}, 0.25, true};
  ControlInput in;
  in.pose = {5.0, 2.0, 0.0};
  in.obstacles = std::span(&away, 1);
  ControlInput in_rpp = in;
  for (int k = 0; k < 40; ++k) {
    const ControlResult a = ctl.compute(in), b = ref.compute(in);
    ASSERT_EQ(a.command.v, b.command.v);
    ASSERT_EQ(a.command.omega, b.command.omega);
    ASSERT_EQ(a.status, b.status);
    const ControlResult c = ctl_rpp.compute(in_rpp), d = ref_rpp.compute(in_rpp);
    ASSERT_EQ(c.command.v, d.command.v);
    ASSERT_EQ(c.command.omega, d.command.omega);
    in_rpp.previous = c.command;
    in_rpp.pose = integrateArc(in_rpp.pose, c.command, kDt);
    ++in_rpp.step;
    in.previous = a.command;
    in.pose = integrateArc(in.pose, a.command, kDt);
    ++in.step;
  }
  EXPECT_EQ(ctl.stats().counter("evasion_threats"), 0u);
  EXPECT_EQ(ctl_rpp.stats().counter("evasion_threats"), 0u);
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
