// MPPI (control/mppi.hpp) and its critics (control/mppi_critics.hpp): each critic on a
// hand-made batch with the arithmetic in the comments, the fast clearance grid against the
// field, and the controller's determinism, validation and behaviour.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core_test_support.hpp"
#include "ofnav/control/mppi.hpp"

namespace ofnav {
namespace {

using mppi::CriticData;
using mppi::CriticWorkspace;
using mppi::LocalPath;
using mppi::Trajectories;

constexpr double kPi = 3.14159265358979323846;

/// Nothing blocked anywhere: the static field does not contribute.
struct EmptyWorld {
  OccupancyGrid grid{100, 100, 0.2, Pose2{-10.0, -10.0, 0.0}};
  DistanceField field{grid, {UnknownCells::Occupied, false}};
  mppi::ClearanceGrid clearance{field};
};

/// A straight local path along +x from the origin, every 0.05 m, `n` points.
LocalPath straightPath(int n) {
  LocalPath p;
  p.x.resize(n);
  p.y.setZero(n);
  p.arc.resize(n);
  for (int i = 0; i < n; ++i) p.x(i) = p.arc(i) = 0.05f * static_cast<float>(i);
  p.valid.assign(static_cast<std::size_t>(n), 1);
  p.size = n;
  return p;
}

/// `batch` trajectories of `steps` points, each standing at one point (x[b], y[b]) with yaw 0.
Trajectories standing(const std::vector<float>& x, const std::vector<float>& y, int steps) {
  Trajectories t;
  t.resize(static_cast<Eigen::Index>(x.size()), steps);
  for (std::size_t b = 0; b < x.size(); ++b) {
    t.x.row(static_cast<Eigen::Index>(b)).setConstant(x[b]);
    t.y.row(static_cast<Eigen::Index>(b)).setConstant(y[b]);
  }
  return t;
}

struct Fixture {
  EmptyWorld world;
  CriticWorkspace work;
  Fixture(Eigen::Index batch) { work.resize(batch); }
  CriticData data(const Trajectories& t, const LocalPath& p,
                  std::span<const ObstacleState> obstacles = {}) {
    return CriticData{work,
                      t,
                      p,
                      world.field,
                      world.clearance,
                      obstacles,
                      UnicycleLimits{},
                      0.12,
                      0.05,
                      Vec2(0.0, 0.0),
                      10.0,
                      10.0,
                      std::nullopt,
                      false};
  }
};

TEST(MppiClearanceGrid, MatchesTheFieldsBilinearClearanceInAndAroundTheMap) {
  Rng rng(11);
  OccupancyGrid g = test::randomGrid(rng, 40, 30, 0.2, 0.15);
  // The same cells with a shifted, rotated origin (ROS map_server allows a yaw).
  OccupancyGrid rotated(40, 30, 0.2, Pose2{1.5, -0.5, 0.4});
  std::copy(g.cells().begin(), g.cells().end(), rotated.cells().begin());
  for (const OccupancyGrid* grid : {&g, &rotated}) {
    for (bool border : {true, false}) {
      const DistanceField field(*grid, {UnknownCells::Occupied, border});
      const mppi::ClearanceGrid fast(field);
      for (int i = 0; i < 5000; ++i) {
        // Inside, on the rim and far outside the 8 m x 6 m map.
        const Vec2 p(rng.uniform(-3.0, 11.0), rng.uniform(-3.0, 10.0));
        ASSERT_NEAR(fast.at(static_cast<float>(p.x()), static_cast<float>(p.y())),
                    field.clearanceAt(p), 2e-5)
            << p.transpose() << " border " << border << " yaw " << grid->origin().yaw;
      }
    }
  }
}

TEST(MppiCritics, ConstraintPenalisesVelocitiesOutsideTheLimits) {
  Fixture f(2);
  Trajectories t = standing({0, 0}, {0, 0}, 2);
  t.vx << 1.2f, 0.5f, 0.9f, -0.1f;  // row-major fill: sample 0 = (1.2, 0.5), 1 = (0.9, -0.1)
  const LocalPath p = straightPath(3);
  CriticData d = f.data(t, p);
  Eigen::ArrayXf costs = Eigen::ArrayXf::Zero(2);
  mppi::constraintCritic({}, d, costs);
  // weight 4 * dt 0.05 * excess: sample 0 (1.2 - 1.0) -> 0.04; sample 1 (0 - -0.1) -> 0.02.
  EXPECT_NEAR(costs(0), 0.04f, 1e-6);
  EXPECT_NEAR(costs(1), 0.02f, 1e-6);
}

TEST(MppiCritics, GoalScoresTheMeanDistanceOnlyNearTheGoal) {
  Fixture f(2);
  Trajectories t = standing({0, 0}, {0, 0}, 2);
  t.x << 3.0f, 0.0f, 0.0f, 0.0f;
  t.y << 4.0f, 1.0f, 0.5f, 0.5f;
  const LocalPath p = straightPath(3);
  CriticData d = f.data(t, p);
  d.goal_distance_m = 1.0;  // < threshold 1.4
  Eigen::ArrayXf costs = Eigen::ArrayXf::Zero(2);
  mppi::goalCritic({}, d, costs);
  // Sample 0: distances 5 and 1, mean 3, weight 5 -> 15. Sample 1: 0.5 and 0.5 -> 2.5.
  EXPECT_NEAR(costs(0), 15.0f, 1e-5);
  EXPECT_NEAR(costs(1), 2.5f, 1e-5);
  costs.setZero();
  d.goal_distance_m = 1.5;
  mppi::goalCritic({}, d, costs);
  EXPECT_EQ(costs(0), 0.0f);
}

TEST(MppiCritics, PathFollowPullsTheEndsTowardAPointBeyondTheFurthestReached) {
  Fixture f(2);
  const Trajectories t = standing({0.5f, 0.2f}, {0.3f, 0.0f}, 3);
  const LocalPath p = straightPath(21);  // x = 0 .. 1 m
  CriticData d = f.data(t, p);
  // Nearest path points of the ends: x = 0.5 -> index 10, x = 0.2 -> 4; the furthest is 10.
  EXPECT_EQ(mppi::furthestReachedPathPoint(d), 10);
  Eigen::ArrayXf costs = Eigen::ArrayXf::Zero(2);
  mppi::pathFollowCritic({}, d, costs);
  // Target index 10 + 5 = 15, (0.75, 0). Sample 0: 5 * |(0.5, 0.3) - (0.75, 0)| = 5 * 0.390512;
  // sample 1: 5 * 0.55.
  EXPECT_NEAR(costs(0), 5.0 * std::sqrt(0.25 * 0.25 + 0.3 * 0.3), 1e-5);
  EXPECT_NEAR(costs(1), 2.75, 1e-5);
  // An invalid target (an obstacle on it) moves the target on to the next valid point.
  LocalPath blocked = p;
  blocked.valid[15] = blocked.valid[16] = 0;
  CriticData d2 = f.data(t, blocked);
  costs.setZero();
  mppi::pathFollowCritic({}, d2, costs);
  EXPECT_NEAR(costs(1), 5.0 * 0.65, 1e-5);  // index 17, x = 0.85
}

TEST(MppiCritics, PathAlignAveragesTheDistanceToThePathPointAtTheSameArcLength) {
  Fixture f(1);
  // 9 points along y = 0.1 at x = 0.125 t; compared every 4th: t = 4 (x 0.5) and t = 8 (x 1.0).
  Trajectories t = standing({0.0f}, {0.1f}, 9);
  for (int k = 0; k < 9; ++k) t.x(0, k) = 0.125f * static_cast<float>(k);
  const LocalPath p = straightPath(61);
  CriticData d = f.data(t, p);
  // The end (1.0, 0.1) is nearest path point 20 = offset_from_furthest: the critic is on.
  ASSERT_EQ(mppi::furthestReachedPathPoint(d), 20);
  Eigen::ArrayXf costs = Eigen::ArrayXf::Zero(1);
  mppi::pathAlignCritic({}, d, costs);
  // Integrated lengths 0.5 and 1.0 -> path points (0.5, 0) and (1.0, 0), 0.1 m away each:
  // mean 0.1, weight 14 -> 1.4.
  EXPECT_NEAR(costs(0), 1.4f, 1e-4);
  // Off before the batch reaches 20 points along the path.
  Trajectories shorter = t;
  shorter.x *= 0.5f;
  CriticData d2 = f.data(shorter, p);
  costs.setZero();
  mppi::pathAlignCritic({}, d2, costs);
  EXPECT_EQ(costs(0), 0.0f);
}

TEST(MppiCritics, PathAngleTurnsARobotThatFacesAwayFromThePath) {
  Fixture f(2);
  Trajectories t = standing({-0.1f, -0.1f}, {0.0f, 0.0f}, 2);
  t.yaw.row(0).setConstant(static_cast<float>(kPi));  // facing away
  t.yaw.row(1).setConstant(0.0f);                     // facing the target
  const LocalPath p = straightPath(21);
  CriticData d = f.data(t, p);
  Eigen::ArrayXf costs = Eigen::ArrayXf::Zero(2);
  // The robot at the origin faces -x; the target (furthest 0 + 4 = (0.2, 0)) lies pi off.
  mppi::pathAngleCritic({}, Pose2{0.0, 0.0, kPi}, d, costs);
  // Sample 0: |pi - 0| at both points, weight 2 -> 2 pi. Sample 1: 0.
  EXPECT_NEAR(costs(0), 2.0 * kPi, 1e-4);
  EXPECT_NEAR(costs(1), 0.0, 1e-6);
  // A robot already facing the target (within 1 rad) is left alone.
  costs.setZero();
  mppi::pathAngleCritic({}, Pose2{0.0, 0.0, 0.5}, d, costs);
  EXPECT_EQ(costs(0), 0.0f);
}

TEST(MppiCritics, ObstaclesScoreMarginRepulsionAndCollision) {
  Fixture f(3);
  // An obstacle disc (r 0.25) standing at (1, 0); robot r 0.12, so the gap is |p - (1,0)| - 0.37.
  const std::vector<ObstacleState> obs{{{1.0, 0.0}, {0.0, 0.0}, 0.25, true}};
  const Trajectories t = standing({0.5f, 0.6f, 0.9f}, {0, 0, 0}, 2);
  const LocalPath p = straightPath(3);
  CriticData d = f.data(t, p, obs);
  Eigen::ArrayXf costs = Eigen::ArrayXf::Zero(3);
  mppi::obstaclesCritic({}, d, costs);
  // Sample 0: gap 0.13 (> margin 0.1): repulsion (0.55 - 0.13) = 0.42 per point -> 0.84.
  // Sample 1: gap 0.03: critical 0.07 per point -> 0.14, repulsion 0.52 -> 1.04.
  // Sample 2: gap -0.27: collides at its first point (nothing scored after).
  // Repulsion minus the batch's least (0, sample 2), over 2 steps, weight 1.5:
  //   cost 0 = 20 * 0 + 1.5 * 0.84 / 2 = 0.63; cost 1 = 20 * 0.14 + 1.5 * 1.04 / 2 = 3.58;
  //   cost 2 = 20 * 10000 = 200000.
  EXPECT_NEAR(costs(0), 0.63f, 1e-4);
  EXPECT_NEAR(costs(1), 3.58f, 1e-4);
  EXPECT_NEAR(costs(2), 200000.0f, 1e-1);
  EXPECT_FALSE(d.fail);
  // Only colliding samples: the fail flag.
  const Trajectories all_hit = standing({0.9f, 1.0f}, {0, 0}, 2);
  Fixture f2(2);
  CriticData d2 = f2.data(all_hit, p, obs);
  Eigen::ArrayXf c2 = Eigen::ArrayXf::Zero(2);
  mppi::obstaclesCritic({}, d2, c2);
  EXPECT_TRUE(d2.fail);
}

TEST(MppiCritics, ObstaclesAtTheEdgeOfTheRepulsionZoneStillCount) {
  // The critic skips an obstacle beyond the repulsion zone of the batch's bounding box; one
  // just inside it for one sample must still count. Obstacle at (0.79, 0): sample 0 at the
  // origin has gap 0.79 - 0.37 = 0.42 < 0.55 - 0.12 = 0.43, so repulsion 0.55 - 0.42 = 0.13;
  // sample 1 at (0, -0.5) has gap 0.935 - 0.37 = 0.565: none. One step, weight 1.5:
  // cost 0 = 1.5 * (0.13 - 0) = 0.195. Far away (x = 5) the obstacle changes nothing.
  Fixture f(2);
  const Trajectories t = standing({0.0f, 0.0f}, {0.0f, -0.5f}, 1);
  const LocalPath p = straightPath(3);
  const std::vector<ObstacleState> edge{{{0.79, 0.0}, {0.0, 0.0}, 0.25, true}};
  CriticData d = f.data(t, p, edge);
  Eigen::ArrayXf costs = Eigen::ArrayXf::Zero(2);
  mppi::obstaclesCritic({}, d, costs);
  EXPECT_NEAR(costs(0), 0.195f, 1e-4);
  EXPECT_NEAR(costs(1), 0.0f, 1e-6);
  const std::vector<ObstacleState> far{{{5.0, 0.0}, {0.0, 0.0}, 0.25, true}};
  CriticData d2 = f.data(t, p, far);
  costs.setZero();
  mppi::obstaclesCritic({}, d2, costs);
  EXPECT_EQ(costs(0), 0.0f);
  EXPECT_EQ(costs(1), 0.0f);
}

TEST(MppiCritics, ObstaclesPredictTheDiscsAtEachPointsTime) {
  Fixture f(1);
  // The obstacle starts 2 m away and closes at 10 m/s: at the second point (t = 0.1 s) it is at
  // (1, 0), on top of the robot standing at (0.9, 0), a collision the current position misses.
  const std::vector<ObstacleState> obs{{{2.0, 0.0}, {-10.0, 0.0}, 0.25, true}};
  const Trajectories t = standing({0.9f}, {0.0f}, 3);
  const LocalPath p = straightPath(3);
  CriticData d = f.data(t, p, obs);
  Eigen::ArrayXf costs = Eigen::ArrayXf::Zero(1);
  mppi::obstaclesCritic({}, d, costs);
  EXPECT_TRUE(d.fail);
}

TEST(MppiCritics, StaticGapsNearWallsAreExact) {
  // A wall at x >= 2 m; a point 0.125 m from it: the robot (0.12) clears it by 5 mm, where
  // the bilinear clearance alone can be 7 cm off.
  OccupancyGrid g(40, 20, 0.2);
  for (int r = 0; r < 20; ++r) {
    for (int c = 10; c < 40; ++c) g.set({c, r}, CellState::Occupied);
  }
  const DistanceField field(g, {UnknownCells::Occupied, false});
  const mppi::ClearanceGrid clearance(field);
  CriticWorkspace work;
  work.resize(2);
  const Trajectories t = standing({1.875f, 1.885f}, {2.0f, 2.0f}, 1);
  const LocalPath p = straightPath(3);
  CriticData d{work, t,    p,          field, clearance, {},           UnicycleLimits{},
               0.12, 0.05, Vec2(0, 0), 10.0,  10.0,      std::nullopt, false};
  Eigen::ArrayXf costs = Eigen::ArrayXf::Zero(2);
  mppi::obstaclesCritic({}, d, costs);
  // Sample 0: gap 0.005 -> critical 0.095 * 20 = 1.9, repulsion 0.545 vs sample 1's none
  // (collides: gap -0.005) -> 1.5 * 0.545 / 1. Sample 1: 200000.
  EXPECT_NEAR(costs(0), 20.0f * 0.095f + 1.5f * 0.545f, 2e-3);
  EXPECT_NEAR(costs(1), 200000.0f, 1e-1);
}

TEST(MppiCritics, PreferForwardPenalisesReversingAndPowerRaisesTheWeightedCost) {
  Fixture f(1);
  Trajectories t = standing({0.0f}, {0.0f}, 2);
  t.vx << -0.2f, 0.3f;
  const LocalPath p = straightPath(3);
  CriticData d = f.data(t, p);
  Eigen::ArrayXf costs = Eigen::ArrayXf::Zero(1);
  mppi::preferForwardCritic({}, d, costs);
  EXPECT_NEAR(costs(0), 5.0f * 0.2f * 0.05f, 1e-6);  // weight 5 * |-0.2| * dt = 0.05
  costs.setZero();
  mppi::PreferForwardCriticParams squared;
  squared.power = 2;
  mppi::preferForwardCritic(squared, d, costs);
  EXPECT_NEAR(costs(0), 0.05f * 0.05f, 1e-7);  // (5 * 0.2 * 0.05)^2
}

TEST(MppiParams, InvalidValuesAreRejectedByName) {
  MppiParams p;
  p.batch_size = 0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mppi.batch_size"), std::string::npos) << e.what();
  }
  MppiParams q;
  q.path_align.trajectory_point_step = 0;
  EXPECT_THROW(q.validate(), std::invalid_argument);
  MppiParams r;
  r.temperature = std::nan("");
  EXPECT_THROW(r.validate(), std::invalid_argument);
  EmptyWorld w;
  // The warm start shifts by one model step, so the control period must equal model_dt.
  EXPECT_THROW(Mppi(w.field, UnicycleLimits{}, 0.12, 0.1, 1), std::invalid_argument);
}

struct Drive {
  std::vector<UnicycleCommand> commands;
  std::vector<Pose2> poses;
};

Drive drive(Mppi& m, const ReferencePath& path, Pose2 pose, int steps,
            std::vector<ObstacleState> obstacles = {}) {
  m.reset(path);
  Drive run;
  UnicycleCommand prev{};
  for (int k = 0; k < steps; ++k) {
    const UnicycleCommand u = m.compute({pose, prev, obstacles}).command;
    pose = integrateArc(pose, u, 0.05);
    for (ObstacleState& o : obstacles) o.position += o.velocity * 0.05;
    run.commands.push_back(u);
    run.poses.push_back(pose);
    prev = u;
  }
  return run;
}

MppiParams smallBatch() {
  MppiParams p;
  p.batch_size = 200;  // keeps the tests quick; the defaults are exercised by the harness
  return p;
}

TEST(Mppi, TheSeedDeterminesTheCommands) {
  EmptyWorld w;
  const ReferencePath path({{0.0, 0.0}, {6.0, 0.0}});
  Mppi a(w.field, UnicycleLimits{}, 0.12, 0.05, 7, smallBatch());
  Mppi b(w.field, UnicycleLimits{}, 0.12, 0.05, 7, smallBatch());
  Mppi c(w.field, UnicycleLimits{}, 0.12, 0.05, 8, smallBatch());
  const Drive ra = drive(a, path, {0.0, 0.0, 0.2}, 40);
  const Drive rb = drive(b, path, {0.0, 0.0, 0.2}, 40);
  const Drive rc = drive(c, path, {0.0, 0.0, 0.2}, 40);
  EXPECT_EQ(ra.commands, rb.commands);
  EXPECT_NE(ra.commands, rc.commands);
  // reset() restarts the noise stream: the same object repeats its run.
  EXPECT_EQ(drive(a, path, {0.0, 0.0, 0.2}, 40).commands, ra.commands);
}

TEST(Mppi, TracksAStraightPathAtSpeed) {
  EmptyWorld w;
  const ReferencePath path({{-8.0, 0.0}, {8.0, 0.0}});
  Mppi m(w.field, UnicycleLimits{}, 0.12, 0.05, 3, smallBatch());
  const Drive r = drive(m, path, {-8.0, 0.0, 0.0}, 400);
  double worst = 0.0;
  for (const Pose2& p : r.poses) worst = std::max(worst, std::abs(p.y));
  EXPECT_LT(worst, 0.1);
  // 20 s: Nav2's bounded noise keeps MPPI below v_max (the clipped samples average lower).
  EXPECT_GT(r.poses.back().x, 0.0);
}

TEST(Mppi, KeepsClearOfACrossingObstacle) {
  EmptyWorld w;
  const ReferencePath path({{-8.0, 0.0}, {8.0, 0.0}});
  Mppi m(w.field, UnicycleLimits{}, 0.12, 0.05, 5, smallBatch());
  // Crossing the path at x = -4 at t = 7.5 s, about when the robot gets there.
  std::vector<ObstacleState> obs{{{-4.0, 3.0}, {0.0, -0.4}, 0.25, true}};
  const Drive r = drive(m, path, {-8.0, 0.0, 0.0}, 400, obs);
  double closest = 1e9;
  for (std::size_t k = 0; k < r.poses.size(); ++k) {
    const Vec2 o = obs[0].position + obs[0].velocity * (0.05 * static_cast<double>(k + 1));
    closest = std::min(closest, (Vec2(r.poses[k].x, r.poses[k].y) - o).norm());
  }
  EXPECT_GT(closest, 0.37);           // the discs never touch (0.12 + 0.25)
  EXPECT_GT(r.poses.back().x, -3.0);  // and it got past the crossing
}

TEST(Mppi, BrakesWhenEveryTrajectoryCollides) {
  EmptyWorld w;
  const ReferencePath path({{0.0, 0.0}, {6.0, 0.0}});
  Mppi m(w.field, UnicycleLimits{}, 0.12, 0.05, 1, smallBatch());
  m.reset(path);
  // An obstacle disc overlapping the robot: every sample collides at its first point.
  const std::vector<ObstacleState> obs{{{0.2, 0.0}, {0.0, 0.0}, 0.25, true}};
  const UnicycleCommand u = m.compute({{0.0, 0.0, 0.0}, {0.5, 0.1}, obs}).command;
  EXPECT_TRUE(m.lastStep().braking);
  EXPECT_EQ(m.lastStep().iterations, 2);  // one retry
  EXPECT_NEAR(u.v, 0.45, 1e-12);          // 0.5 - a_max dt
  EXPECT_NEAR(u.omega, 0.1, 1e-12);
}

TEST(Mppi, StopsAtTheGoal) {
  EmptyWorld w;
  const ReferencePath path({{0.0, 0.0}, {1.0, 0.0}});
  Mppi m(w.field, UnicycleLimits{}, 0.12, 0.05, 1, smallBatch());
  m.reset(path);
  const UnicycleCommand u = m.compute({{0.9, 0.0, 0.0}, {0.0, 0.0}, {}}).command;
  EXPECT_EQ(u.v, 0.0);
  EXPECT_EQ(u.omega, 0.0);
}

}  // namespace
}  // namespace ofnav
