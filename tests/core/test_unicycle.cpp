// The unicycle: exact arc integration and the velocity/acceleration limits (eq. 8).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "ofnav/random/rng.hpp"
#include "ofnav/world/unicycle.hpp"

using ofnav::FixedTurnRollout;
using ofnav::integrateArc;
using ofnav::Pose2;
using ofnav::UnicycleCommand;
using ofnav::UnicycleLimits;
using ofnav::Vec2;

namespace {
constexpr double kPi = 3.14159265358979323846;
}

TEST(Unicycle, StraightLine) {
  // 0.5 m/s for 2 s along +x from (1, 2): (1 + 1, 2).
  const Pose2 p = integrateArc({1.0, 2.0, 0.0}, {0.5, 0.0}, 2.0);
  EXPECT_NEAR(p.x, 2.0, 1e-15);
  EXPECT_NEAR(p.y, 2.0, 1e-15);
  EXPECT_EQ(p.yaw, 0.0);
  // Heading 90 deg: along +y.
  const Pose2 q = integrateArc({0.0, 0.0, kPi / 2}, {1.0, 0.0}, 0.5);
  EXPECT_NEAR(q.x, 0.0, 1e-15);
  EXPECT_NEAR(q.y, 0.5, 1e-15);
}

TEST(Unicycle, QuarterCircleIsExact) {
  // v = 1 m/s, omega = pi/2 rad/s for 1 s: a quarter circle of radius R = v/omega = 2/pi
  // = 0.63662 m, from (0,0) heading +x to (R, R) heading +y.
  const double R = 2.0 / kPi;
  const Pose2 p = integrateArc({0.0, 0.0, 0.0}, {1.0, kPi / 2}, 1.0);
  EXPECT_NEAR(p.x, R, 1e-14);
  EXPECT_NEAR(p.y, R, 1e-14);
  EXPECT_NEAR(p.yaw, kPi / 2, 1e-14);
}

TEST(Unicycle, ArcsComposeSoACircleCloses) {
  // Exact integration composes: one 1 s step equals two 0.5 s steps...
  const UnicycleCommand u{0.8, 0.3};
  const Pose2 one = integrateArc({0.3, -0.2, 0.7}, u, 1.0);
  const Pose2 two = integrateArc(integrateArc({0.3, -0.2, 0.7}, u, 0.5), u, 0.5);
  EXPECT_NEAR(one.x, two.x, 1e-14);
  EXPECT_NEAR(one.y, two.y, 1e-14);
  EXPECT_NEAR(one.yaw, two.yaw, 1e-14);
  // ...so 400 steps of 0.05 s at omega = 2 pi / 20 s close the circle (Euler would spiral out:
  // each step would add v^2 dt^2 / 2 / R to the radius).
  const UnicycleCommand c{1.0, 2.0 * kPi / 20.0};
  Pose2 p{0.0, 0.0, 0.0};
  for (int i = 0; i < 400; ++i) p = integrateArc(p, c, 0.05);
  EXPECT_NEAR(p.x, 0.0, 1e-10);
  EXPECT_NEAR(p.y, 0.0, 1e-10);
  EXPECT_NEAR(std::remainder(p.yaw, 2 * kPi), 0.0, 1e-10);
}

TEST(Unicycle, TinyTurnRateIsContinuousAndTurningInPlaceStays) {
  const Pose2 a = integrateArc({0, 0, 0}, {1.0, 1e-12}, 1.0);
  EXPECT_NEAR(a.x, 1.0, 1e-12);
  EXPECT_NEAR(a.y, 0.5e-12, 1e-15);  // the arc's sagitta: v dt * sin(omega dt / 2)
  const Pose2 b = integrateArc({1.0, 1.0, 0.2}, {0.0, 0.3}, 1.0);
  EXPECT_EQ(b.x, 1.0);
  EXPECT_EQ(b.y, 1.0);
  EXPECT_NEAR(b.yaw, 0.5, 1e-15);
  // The heading stays wrapped to (-pi, pi].
  EXPECT_NEAR(integrateArc({0, 0, 3.0}, {0.0, 0.3}, 1.0).yaw, 3.3 - 2 * kPi, 1e-12);
}

TEST(Unicycle, FixedTurnRolloutMatchesRepeatedArcs) {
  // 400 steps at a fixed turn rate with a speed that changes every step (accelerating, then
  // braking, as the safety checks roll out): within 1e-12 m of integrateArc at every step.
  for (double omega : {0.0, 0.349, -0.2, 1e-9}) {
    Pose2 pose{1.0, -2.0, 2.5};
    FixedTurnRollout rollout(pose, omega, 0.05);
    for (int k = 1; k <= 400; ++k) {
      const double v = k < 200 ? 0.005 * k : std::max(0.0, 1.0 - 0.01 * (k - 200));
      pose = integrateArc(pose, {v, omega}, 0.05);
      const Vec2 r = rollout.step(v);
      ASSERT_NEAR(r.x(), pose.x, 1e-12) << "omega " << omega << " step " << k;
      ASSERT_NEAR(r.y(), pose.y, 1e-12) << "omega " << omega << " step " << k;
    }
  }
}

TEST(UnicycleLimits, ClampsToTheBoxThenTheAccelerationLimit) {
  UnicycleLimits lim;  // v in [0, 1], |omega| <= 20 deg/s = 0.349 rad/s, a 1 m/s^2, alpha 1 rad/s^2
  const double dt = 0.05;
  // From rest, asking for full speed: 1 m/s^2 * 0.05 s = 0.05 m/s this step.
  auto u = ofnav::applyLimits({2.0, 1.0}, {0.0, 0.0}, lim, dt);
  EXPECT_NEAR(u.v, 0.05, 1e-15);
  EXPECT_NEAR(u.omega, 0.05, 1e-15);  // 1 rad/s^2 * 0.05 s
  // Already fast: the box wins (v_max 1, omega_max 0.349).
  u = ofnav::applyLimits({2.0, -1.0}, {0.98, -0.34}, lim, dt);
  EXPECT_NEAR(u.v, 1.0, 1e-15);
  EXPECT_NEAR(u.omega, -lim.omega_max, 1e-15);
  // No reversing: v_min = 0.
  u = ofnav::applyLimits({-1.0, 0.0}, {0.02, 0.0}, lim, dt);
  EXPECT_EQ(u.v, 0.0);
  // Braking from 0.8 m/s: at most 0.05 m/s per step.
  u = ofnav::applyLimits({0.0, 0.0}, {0.8, 0.0}, lim, dt);
  EXPECT_NEAR(u.v, 0.75, 1e-15);
}

TEST(UnicycleLimits, RandomCommandsNeverBreakTheLimits) {
  UnicycleLimits lim;
  ofnav::Rng rng(77);
  UnicycleCommand prev;
  const double dt = 0.05;
  for (int i = 0; i < 20000; ++i) {
    const UnicycleCommand want{rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0)};
    const UnicycleCommand u = ofnav::applyLimits(want, prev, lim, dt);
    ASSERT_GE(u.v, lim.v_min);
    ASSERT_LE(u.v, lim.v_max);
    ASSERT_LE(std::abs(u.omega), lim.omega_max);
    ASSERT_LE(std::abs(u.v - prev.v), lim.a_max * dt + 1e-15);
    ASSERT_LE(std::abs(u.omega - prev.omega), lim.alpha_max * dt + 1e-15);
    prev = u;
  }
}

TEST(UnicycleLimits, ValidateNamesTheField) {
  UnicycleLimits lim;
  lim.a_max = 0.0;
  try {
    lim.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("a_max"), std::string::npos) << e.what();
  }
  lim = UnicycleLimits{};
  lim.omega_max = std::nan("");
  EXPECT_THROW(lim.validate(), std::invalid_argument);
  lim = UnicycleLimits{};
  lim.v_min = 2.0;  // above v_max
  EXPECT_THROW(lim.validate(), std::invalid_argument);
  EXPECT_NO_THROW(UnicycleLimits{}.validate());
}
