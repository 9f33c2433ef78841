// Dynamic obstacle motion models: constant velocity with reflection, smooth random walk,
// waypoint shuttles, and the constant-velocity prediction OFMPC uses.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "ofnav/map/distance_field.hpp"
#include "ofnav/random/rng.hpp"
#include "ofnav/world/dynamic_obstacles.hpp"

using ofnav::DistanceField;
using ofnav::ObstacleState;
using ofnav::OccupancyGrid;
using ofnav::StaticWorld;
using ofnav::Vec2;

TEST(ConstantVelocity, PredictsAlongTheVelocity) {
  // (1, 2) + 2 s * (0.3, -0.4) = (1.6, 1.2).
  const ObstacleState o{{1.0, 2.0}, {0.3, -0.4}, 0.2, true};
  const Vec2 p = ofnav::predictConstantVelocity(o, 2.0);
  EXPECT_NEAR(p.x(), 1.6, 1e-15);
  EXPECT_NEAR(p.y(), 1.2, 1e-15);
}

TEST(LinearMotion, MovesStraightInTheOpen) {
  const OccupancyGrid g(100, 100, 0.2);  // 20 m square, walls only at the border
  const DistanceField f(g);
  const StaticWorld world(f);
  ofnav::LinearMotion m(world, {{5.0, 5.0}, {0.3, 0.4}, 0.25, true});
  for (int i = 0; i < 100; ++i) m.step(0.05);
  // 100 * 0.05 s = 5 s: (5 + 1.5, 5 + 2).
  EXPECT_NEAR(m.state().position.x(), 6.5, 1e-12);
  EXPECT_NEAR(m.state().position.y(), 7.0, 1e-12);
}

TEST(LinearMotion, ReflectsOffTheBorderAndStaysClear) {
  // A 2 m square room (border = wall). A disc of r = 0.2 m at (1, 1) moving +x at 0.5 m/s can
  // go up to x = 2 - 0.2 = 1.8 m; the step that would cross it flips vx instead.
  const OccupancyGrid g(10, 10, 0.2);
  const DistanceField f(g);
  const StaticWorld world(f);
  ofnav::LinearMotion m(world, {{1.0, 1.0}, {0.5, 0.0}, 0.2, true});
  bool reflected = false;
  for (int i = 0; i < 200; ++i) {
    m.step(0.1);
    const auto& s = m.state();
    ASSERT_LE(s.position.x(), 1.8 + 1e-12);
    ASSERT_GE(s.position.x(), 0.2 - 1e-12);
    ASSERT_GE(f.obstacleDistance(s.position), 0.2 - 1e-12);
    ASSERT_NEAR(s.velocity.norm(), 0.5, 1e-12);  // reflections keep the speed
    reflected = reflected || s.velocity.x() < 0;
  }
  EXPECT_TRUE(reflected);
}

TEST(LinearMotion, ReflectsOffAStaticObstacleAtAnAngle) {
  // A vertical wall at x in [2, 2.2] in a 4 m room; a disc heading (+0.3, +0.4) bounces off it
  // with vx flipped and vy unchanged.
  OccupancyGrid g(20, 20, 0.2);
  for (int r = 0; r < 20; ++r) g.set({10, r}, ofnav::CellState::Occupied);
  const DistanceField f(g);
  const StaticWorld world(f);
  ofnav::LinearMotion m(world, {{1.0, 0.8}, {0.3, 0.4}, 0.2, true});
  for (int i = 0; i < 60; ++i) {
    m.step(0.05);
    ASSERT_GE(f.obstacleDistance(m.state().position), 0.2 - 1e-12);
    ASSERT_LT(m.state().position.x(), 2.0);
  }
  EXPECT_NEAR(m.state().velocity.x(), -0.3, 1e-12);
  EXPECT_NEAR(m.state().velocity.y(), 0.4, 1e-12);
}

TEST(RandomWalkMotion, SpeedStaysInRangeAndTheDiscStaysClear) {
  OccupancyGrid g(60, 40, 0.2);  // 12 m x 8 m with a block in the middle
  for (int r = 15; r < 25; ++r)
    for (int c = 25; c < 35; ++c) g.set({c, r}, ofnav::CellState::Occupied);
  const DistanceField f(g);
  const StaticWorld world(f);
  ofnav::RandomWalkMotion m(world, {{2.0, 2.0}, {0.0, 0.0}, 0.25, true}, {}, ofnav::Rng(3));
  Vec2 prev_v = m.state().velocity;
  int reflections = 0;
  const int steps = 20000;
  for (int i = 0; i < steps; ++i) {
    m.step(0.05);
    const auto& s = m.state();
    const double speed = s.velocity.norm();
    ASSERT_GE(speed, 0.2 - 1e-12);
    ASSERT_LE(speed, 0.5 + 1e-12);
    ASSERT_GE(f.obstacleDistance(s.position), 0.25 - 1e-12) << "step " << i;
    // Smooth: between reflections the heading turns by exactly turn rate * dt each step.
    const double turn = std::atan2(prev_v.x() * s.velocity.y() - prev_v.y() * s.velocity.x(),
                                   prev_v.dot(s.velocity));
    if (std::abs(turn - m.turnRate() * 0.05) > 1e-9) ++reflections;
    prev_v = s.velocity;
  }
  // Reflections happen (the room is small) but are a small share of the steps.
  EXPECT_GT(reflections, 0);
  EXPECT_LT(reflections, steps / 20);
}

TEST(RandomWalkMotion, TurnRateHasTheConfiguredSpread) {
  // Over 40,000 steps of 0.05 s (2,000 s, about 2,000 correlation times of 1 s) the sample
  // standard deviation of the OU turn rate is within 10 % of its stationary value 0.6 rad/s.
  const OccupancyGrid g(500, 500, 0.2);  // 100 m square, so reflections are rare
  const DistanceField f(g);
  const StaticWorld world(f);
  ofnav::RandomWalkMotion m(world, {{50.0, 50.0}, {0.3, 0.0}, 0.25, true}, {}, ofnav::Rng(11));
  double sum = 0.0, sum2 = 0.0;
  const int n = 40000;
  for (int i = 0; i < n; ++i) {
    m.step(0.05);
    sum += m.turnRate();
    sum2 += m.turnRate() * m.turnRate();
  }
  const double mean = sum / n;
  const double std = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(std, 0.6, 0.06);
  EXPECT_NEAR(mean, 0.0, 0.06);
}

TEST(RandomWalkMotion, SameSeedSameMotionOtherSeedOther) {
  const OccupancyGrid g(100, 100, 0.2);
  const DistanceField f(g);
  const StaticWorld world(f);
  auto run = [&](std::uint64_t seed) {
    ofnav::RandomWalkMotion m(world, {{10.0, 10.0}, {0.0, 0.0}, 0.25, true}, {}, ofnav::Rng(seed));
    for (int i = 0; i < 500; ++i) m.step(0.05);
    return m.state().position;
  };
  EXPECT_EQ(run(5), run(5));
  EXPECT_NE(run(5), run(6));
}

TEST(RandomWalkMotion, ParamsAreValidated) {
  ofnav::RandomWalkParams p;
  p.speed_max = 0.1;  // below speed_min 0.2
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = {};
  p.turn_reversion = 0.0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
}

TEST(WaypointMotion, ShuttlesBackAndForth) {
  // (0,0) -> (2,0) -> (2,1): length 3 m, at 0.5 m/s.
  ofnav::WaypointMotion m({{0, 0}, {2, 0}, {2, 1}}, 0.5, 0.2);
  auto at = [&](double seconds) {
    ofnav::WaypointMotion w({{0, 0}, {2, 0}, {2, 1}}, 0.5, 0.2);
    for (int i = 0; i < static_cast<int>(std::lround(seconds / 0.1)); ++i) w.step(0.1);
    return w.state();
  };
  // 3 s: 1.5 m along the first segment.
  EXPECT_NEAR(at(3.0).position.x(), 1.5, 1e-9);
  EXPECT_NEAR(at(3.0).velocity.x(), 0.5, 1e-12);
  // 5 s: 2.5 m, i.e. 0.5 m up the second segment, moving +y.
  EXPECT_NEAR(at(5.0).position.x(), 2.0, 1e-9);
  EXPECT_NEAR(at(5.0).position.y(), 0.5, 1e-9);
  EXPECT_NEAR(at(5.0).velocity.y(), 0.5, 1e-12);
  // 7 s: 3.5 m = the far end (3 m) and 0.5 m back: (2, 0.5) moving -y.
  EXPECT_NEAR(at(7.0).position.y(), 0.5, 1e-9);
  EXPECT_NEAR(at(7.0).velocity.y(), -0.5, 1e-12);
  // 12 s: 6 m = there and back: the start again.
  EXPECT_NEAR(at(12.0).position.x(), 0.0, 1e-9);
  EXPECT_NEAR(at(12.0).position.y(), 0.0, 1e-9);
  EXPECT_THROW(ofnav::WaypointMotion({{1, 1}, {1, 1}}, 0.5, 0.2), std::invalid_argument);
  EXPECT_THROW(ofnav::WaypointMotion({{0, 0}, {1, 1}}, 0.0, 0.2), std::invalid_argument);
}

// --- Reacting to the robot (ObstacleReaction) ----------------------------------------------------

namespace {

// A disc of r = 0.25 m at (5, 5) heading +x at 0.5 m/s towards a robot (r = 0.12 m) standing at
// (6, 5) in an open 20 m room: contact at centre distance 0.37 m. At dt = 0.1 s each step is
// 0.05 m, so after 12 steps the gap is 1 - 0.6 = 0.40 m and the 13th step would make it 0.35.
constexpr double kStep = 0.1;
const ofnav::RobotDisc kRobot{{6.0, 5.0}, 0.12};

}  // namespace

TEST(ObstacleReaction, NoneWalksThroughAStandingRobot) {
  const OccupancyGrid g(100, 100, 0.2);
  const DistanceField f(g);
  const StaticWorld world(f);
  ofnav::LinearMotion m(world, {{5.0, 5.0}, {0.5, 0.0}, 0.25, true});
  for (int i = 0; i < 13; ++i) m.step(kStep, kRobot);
  EXPECT_NEAR(m.state().position.x(), 5.65, 1e-12);  // 13 * 0.05 = 0.65: overlapping
  EXPECT_LT((m.state().position - kRobot.center).norm(), 0.37);
}

TEST(ObstacleReaction, ReflectBouncesOffTheRobotLikeAWall) {
  const OccupancyGrid g(100, 100, 0.2);
  const DistanceField f(g);
  const StaticWorld world(f);
  ofnav::LinearMotion m(world, {{5.0, 5.0}, {0.5, 0.0}, 0.25, true},
                        ofnav::ObstacleReaction::Reflect);
  for (int i = 0; i < 13; ++i) m.step(kStep, kRobot);
  // The 13th step is reflected: from x = 5.60 back to 5.55 with vx flipped, vy unchanged.
  EXPECT_NEAR(m.state().position.x(), 5.55, 1e-12);
  EXPECT_NEAR(m.state().position.y(), 5.0, 1e-12);
  EXPECT_NEAR(m.state().velocity.x(), -0.5, 1e-12);
  // Without the robot it is a plain linear disc.
  m.step(kStep);
  EXPECT_NEAR(m.state().position.x(), 5.50, 1e-12);
}

TEST(ObstacleReaction, YieldWaitsStandingStillAndThenGoesOn) {
  const OccupancyGrid g(100, 100, 0.2);
  const DistanceField f(g);
  const StaticWorld world(f);
  ofnav::LinearMotion m(world, {{5.0, 5.0}, {0.5, 0.0}, 0.25, true},
                        ofnav::ObstacleReaction::Yield);
  for (int i = 0; i < 20; ++i) m.step(kStep, kRobot);
  // It stopped after 12 steps at x = 5.60 and reports v = 0 while it waits.
  EXPECT_NEAR(m.state().position.x(), 5.60, 1e-12);
  EXPECT_EQ(m.state().velocity, Vec2(0.0, 0.0));
  // The robot leaves: it goes on at its own velocity.
  m.step(kStep, ofnav::RobotDisc{{6.0, 8.0}, 0.12});
  EXPECT_NEAR(m.state().position.x(), 5.65, 1e-12);
  EXPECT_NEAR(m.state().velocity.x(), 0.5, 1e-12);
}

TEST(ObstacleReaction, AWallNeverReflectsAYieldingDiscIntoTheRobot) {
  // A 2 m room: a disc of r = 0.2 m at x = 1.78 heading +x at 0.5 m/s meets the wall (x <= 1.8)
  // on its next step (1.83), and its reflection (1.73) would end 0.31 m from a robot at x = 1.42
  // (contact 0.2 + 0.12 = 0.32 m; it starts 0.36 m away). Found in s2_yield, where walls sent
  // waiting walkers into robots standing by a rack: every reflection is checked against the
  // robot too, so the disc is wedged: it stays, turned back (its next step is -x), and reports
  // v = 0 as a waiting disc does; then it waits, since -x runs into the robot.
  const OccupancyGrid g(10, 10, 0.2);
  const DistanceField f(g);
  const StaticWorld world(f);
  const ofnav::RobotDisc robot{{1.42, 1.0}, 0.12};
  ofnav::LinearMotion m(world, {{1.78, 1.0}, {0.5, 0.0}, 0.2, true},
                        ofnav::ObstacleReaction::Yield);
  m.step(kStep, robot);
  EXPECT_NEAR(m.state().position.x(), 1.78, 1e-12);
  EXPECT_EQ(m.state().velocity, Vec2(0.0, 0.0));
  m.step(kStep, robot);
  EXPECT_NEAR(m.state().position.x(), 1.78, 1e-12);
  EXPECT_EQ(m.state().velocity, Vec2(0.0, 0.0));
  // The robot leaves: it goes on, turned back, at -x.
  m.step(kStep, ofnav::RobotDisc{{1.0, 1.8}, 0.12});
  EXPECT_NEAR(m.state().position.x(), 1.73, 1e-12);
  EXPECT_NEAR(m.state().velocity.x(), -0.5, 1e-12);
}

TEST(ObstacleReaction, ADiscTheRobotDroveIntoMayStillMoveAway) {
  // The robot (6, 5) overlaps a disc at (5.8, 5) heading +x: the step ahead (5.85, closer) is
  // blocked, the reflection (5.75, farther) is taken.
  const OccupancyGrid g(100, 100, 0.2);
  const DistanceField f(g);
  const StaticWorld world(f);
  ofnav::LinearMotion m(world, {{5.8, 5.0}, {0.5, 0.0}, 0.25, true},
                        ofnav::ObstacleReaction::Reflect);
  m.step(kStep, kRobot);
  EXPECT_NEAR(m.state().position.x(), 5.75, 1e-12);
  EXPECT_NEAR(m.state().velocity.x(), -0.5, 1e-12);
}

TEST(ObstacleReaction, ReactingDiscsNeverWalkIntoAStandingRobotOverManySeeds) {
  // A 4 m room with a robot standing in the middle and two discs per seed, 3000 steps (150 s):
  // crowded enough that a non-reacting disc hits the robot in most seeds, which the reacting
  // ones must never do (their own steps keep the centre distance >= 0.37 m).
  const OccupancyGrid g(20, 20, 0.2);
  const DistanceField f(g);
  const StaticWorld world(f);
  const ofnav::RobotDisc robot{{2.0, 2.0}, 0.12};
  const double contact = 0.25 + 0.12;
  int hits_without_reaction = 0;
  for (const auto reaction : {ofnav::ObstacleReaction::None, ofnav::ObstacleReaction::Reflect,
                              ofnav::ObstacleReaction::Yield}) {
    for (std::uint64_t seed = 1; seed <= 30; ++seed) {
      ofnav::Rng rng(seed);
      const ObstacleState start{
          {rng.uniform(0.4, 1.2), rng.uniform(0.4, 3.6)}, {0.0, 0.0}, 0.25, true};
      std::vector<std::unique_ptr<ofnav::ObstacleMotion>> discs;
      discs.push_back(std::make_unique<ofnav::RandomWalkMotion>(
          world, start, ofnav::RandomWalkParams{}, rng.split(1), reaction));
      discs.push_back(std::make_unique<ofnav::LinearMotion>(
          world, ObstacleState{start.position, {0.3, rng.uniform(-0.4, 0.4)}, 0.25, true},
          reaction));
      for (auto& d : discs) {
        double closest = 1e9;
        for (int k = 0; k < 3000; ++k) {
          d->step(0.05, robot);
          closest = std::min(closest, (d->state().position - robot.center).norm());
        }
        if (reaction == ofnav::ObstacleReaction::None) {
          hits_without_reaction += closest < contact;
        } else {
          EXPECT_GE(closest, contact) << ofnav::toString(reaction) << ", seed " << seed;
        }
      }
    }
  }
  EXPECT_GE(hits_without_reaction, 30);  // of 60 discs: the room does make them meet
}

TEST(ObstacleReaction, MotionsRefuseAValueOutsideTheEnum) {
  const OccupancyGrid g(100, 100, 0.2);
  const DistanceField f(g);
  const StaticWorld world(f);
  const auto bad = static_cast<ofnav::ObstacleReaction>(3);
  EXPECT_THROW(ofnav::LinearMotion(world, {{5.0, 5.0}, {0.5, 0.0}, 0.25, true}, bad),
               std::invalid_argument);
  EXPECT_THROW(ofnav::RandomWalkMotion(world, {{5.0, 5.0}, {0.5, 0.0}, 0.25, true},
                                       ofnav::RandomWalkParams{}, ofnav::Rng(1), bad),
               std::invalid_argument);
  EXPECT_EQ(ofnav::checkedReaction(ofnav::ObstacleReaction::Yield), ofnav::ObstacleReaction::Yield);
}

TEST(ObstacleReaction, NamesRoundTrip) {
  for (const auto r : {ofnav::ObstacleReaction::None, ofnav::ObstacleReaction::Reflect,
                       ofnav::ObstacleReaction::Yield}) {
    EXPECT_EQ(ofnav::obstacleReactionFromString(ofnav::toString(r)), r);
  }
  EXPECT_FALSE(ofnav::obstacleReactionFromString("dodge").has_value());
}
