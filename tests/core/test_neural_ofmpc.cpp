// Neural-OFMPC pieces: the 15 features, the Eigen MLP, the safety shield (eq. 13-14) and the
// controller that combines them.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "ofnav/control/features.hpp"
#include "ofnav/control/neural_ofmpc.hpp"
#include "ofnav/control/residual_mlp.hpp"
#include "ofnav/control/safety_shield.hpp"
#include "ofnav/learning/hybrid_expert.hpp"
#include "ofnav/map/distance_field.hpp"
#include "ofnav/random/rng.hpp"

namespace ofnav {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDt = 0.05;
constexpr double kRobotRadius = 0.12;

/// An open 20 m x 12 m plane: no obstacles, the border not counted as one.
struct OpenPlane {
  OccupancyGrid grid{100, 60, 0.2};
  DistanceField field{grid, {UnknownCells::Occupied, false}};
};

TEST(Features, HandWorkedSceneWithOneObstacle) {
  // Path along the x axis from (0, 0) to (10, 0). Robot at (1, 0.25), yaw 0.1 rad, moving at
  // (v, omega) = (0.5, 0.1). One obstacle at (3, 0.25) moving at (-0.4, 0), r = 0.25.
  OpenPlane plane;
  const ReferencePath path({{0.0, 0.0}, {10.0, 0.0}});
  Ofmpc ofmpc(plane.field, UnicycleLimits{}, kRobotRadius, kDt);
  ofmpc.reset(path);
  const std::vector<ObstacleState> obstacles{{{3.0, 0.25}, {-0.4, 0.0}, 0.25, true}};
  const ControlInput input{{1.0, 0.25, 0.1}, {0.5, 0.1}, obstacles};
  ofmpc.compute(input).command;
  const OfmpcDiagnostics& d = ofmpc.diagnostics();
  ASSERT_EQ(d.critical_obstacle, 0);
  FeatureContext table;
  table.ofmpc = ofmpc.params();
  table.options.set = FeatureSet::Table;  // the definition of entries 0 and 11
  const FeatureVector f = computeFeatures(d, input, path, table);

  // OFMPC's own quantities, normalised.
  EXPECT_EQ(f(0), d.imminent ? 1.0f : 0.0f);
  EXPECT_EQ(f(1), d.risk ? 1.0f : 0.0f);
  EXPECT_FLOAT_EQ(f(2), static_cast<float>(std::clamp(d.t_ca / 5.0, 0.0, 1.0)));
  EXPECT_FLOAT_EQ(f(3), static_cast<float>(std::clamp(d.clearance / 0.5, -1.0, 1.0)));
  // Relative velocity in the robot frame: v_r = 0.5 (cos 0.1, sin 0.1) = (0.497502, 0.049917);
  // v_o - v_r = (-0.897502, -0.049917); rotated by -0.1 rad: (-0.898002, 0.039933); / 1.5.
  EXPECT_NEAR(f(4), -0.5986678, 1e-6);
  EXPECT_NEAR(f(5), 0.0266222, 1e-6);
  // Heading error: path heading 0 - yaw 0.1 = -0.1 rad, / pi.
  EXPECT_NEAR(f(6), -0.0318310, 1e-6);
  // Lateral: 0.25 m left of the path, / 0.5 m.
  EXPECT_NEAR(f(7), 0.5, 1e-6);
  EXPECT_NEAR(f(8), 0.5, 1e-6);         // 0.5 / 1.0
  EXPECT_NEAR(f(9), 0.2864789, 1e-6);   // 0.1 / (20 deg/s = 0.349066 rad/s)
  EXPECT_NEAR(f(10), 0.9003472, 1e-6);  // |(9, -0.25)| = 9.003472 m, / 10 m
  EXPECT_EQ(f(11), 0.0f);               // not within 1 m of the goal
  // Bearing: (2, 0) in the world is (1.990008, -0.199667) in the robot frame: -0.1 rad.
  EXPECT_NEAR(f(12), -0.0998334, 1e-6);
  EXPECT_NEAR(f(13), 0.9950042, 1e-6);
  EXPECT_FLOAT_EQ(f(14), static_cast<float>(std::clamp(d.static_clearance, 0.0, 1.0)));
}

TEST(Features, LookaheadGapsOfAHeadOnObstacle) {
  // Robot on the path at (1, 0), yaw 0, v = 0.5 m/s; obstacle r = 0.25 at (2.4, 0) coming at
  // (-0.5, 0). r_r + r_o = 0.37 m; a_max = 1 m/s^2, dt = 0.05 s: 0.05 m/s per step; 20 steps.
  OpenPlane plane;
  const ReferencePath path({{0.0, 0.0}, {10.0, 0.0}});
  Ofmpc ofmpc(plane.field, UnicycleLimits{}, kRobotRadius, kDt);
  ofmpc.reset(path);
  const std::vector<ObstacleState> obstacles{{{2.4, 0.0}, {-0.5, 0.0}, 0.25, true}};
  const ControlInput input{{1.0, 0.0, 0.0}, {0.5, 0.0}, obstacles};
  ofmpc.compute(input).command;
  const OfmpcDiagnostics& d = ofmpc.diagnostics();
  ASSERT_NEAR(d.nominal.v, 1.0, 1e-12);  // straight path, 9 m to go: full speed
  ASSERT_NEAR(d.nominal.omega, 0.0, 1e-12);
  FeatureContext context;
  context.ofmpc = ofmpc.params();
  const FeatureVector f = computeFeatures(d, input, path, context);
  // Stop: v = 0.45, 0.40, ..., 0 (10 steps), x = 1 + 0.05 * 2.25 = 1.1125, then stays; the
  // obstacle keeps coming, so the gap is smallest at step 20: 2.4 - 0.025 * 20 = 1.9;
  // 1.9 - 1.1125 - 0.37 = 0.4175 m; / 0.5 m = 0.835.
  EXPECT_NEAR(f(0), 0.835f, 1e-5);
  // Go: v = 0.55, ..., 1.0 (10 steps, 0.05 * 7.75 = 0.3875 m), then 0.05 m per step: at step 20
  // x = 1.8875, obstacle 1.9: centre distance 0.0125, gap -0.3575 m (steps 19 and 21: -0.2825,
  // -0.3075); / 0.5 m = -0.715.
  EXPECT_NEAR(f(11), -0.715f, 1e-5);
  EXPECT_NEAR(lookaheadContactGap(input.pose, 0.5, 1.0, 0.0, obstacles, kRobotRadius, 1.0, kDt, 20),
              -0.3575, 1e-9);
  // The other entries are the table's.
  FeatureContext table = context;
  table.options.set = FeatureSet::Table;
  const FeatureVector t = computeFeatures(d, input, path, table);
  for (int i = 1; i < 11; ++i) EXPECT_EQ(f(i), t(i)) << i;
  for (int i = 12; i < kFeatureCount; ++i) EXPECT_EQ(f(i), t(i)) << i;
}

TEST(Features, NoObstacleGivesTheDocumentedNeutralValues) {
  OpenPlane plane;
  const ReferencePath path({{0.0, 0.0}, {10.0, 0.0}});
  Ofmpc ofmpc(plane.field, UnicycleLimits{}, kRobotRadius, kDt);
  ofmpc.reset(path);
  const ControlInput input{{9.5, -0.1, 0.0}, {0.2, 0.0}, {}};
  ofmpc.compute(input).command;
  FeatureContext table;
  table.ofmpc = ofmpc.params();
  table.options.set = FeatureSet::Table;
  const FeatureVector f = computeFeatures(ofmpc.diagnostics(), input, path, table);
  // The lookahead gaps are 1 without obstacles (nothing to run into).
  FeatureContext lookahead;
  lookahead.ofmpc = ofmpc.params();
  const FeatureVector g = computeFeatures(ofmpc.diagnostics(), input, path, lookahead);
  EXPECT_EQ(g(0), 1.0f);
  EXPECT_EQ(g(11), 1.0f);
  EXPECT_EQ(f(0), 0.0f);
  EXPECT_EQ(f(1), 0.0f);
  EXPECT_EQ(f(2), 1.0f);  // no approach
  EXPECT_EQ(f(3), 1.0f);  // all clear
  EXPECT_EQ(f(4), 0.0f);
  EXPECT_EQ(f(5), 0.0f);
  EXPECT_NEAR(f(7), -0.2, 1e-6);  // 0.1 m right of the path, / 0.5 m
  EXPECT_EQ(f(11), 1.0f);         // 0.51 m from the goal
  EXPECT_EQ(f(12), 0.0f);
  EXPECT_EQ(f(13), 0.0f);
  for (int i = 0; i < kFeatureCount; ++i) {
    EXPECT_GE(f(i), -1.0f);
    EXPECT_LE(f(i), 1.0f);
  }
}

TEST(ResidualMlp, ForwardPassByHand) {
  // One path through the network: x0 standardised by std 2, then w1(0,0) = w2(0,0) = w3(0,0) =
  // 1 and w4 = (0.5, -1): for x0 = 2, h = 1 all the way, o = (tanh 0.5, tanh -1)
  // = (0.4621172, -0.7615942). For x0 = -2 the ReLUs cut it: o = tanh(b4) = (0, 0).
  ResidualMlp m;
  m.feature_std(0) = 2.0f;
  m.w1(0, 0) = 1.0f;
  m.w2(0, 0) = 1.0f;
  m.w3(0, 0) = 1.0f;
  m.w4(0, 0) = 0.5f;
  m.w4(1, 0) = -1.0f;
  FeatureVector x = FeatureVector::Zero();
  x(0) = 2.0f;
  auto o = m.forward(x);
  EXPECT_NEAR(o(0), 0.4621172, 1e-6);
  EXPECT_NEAR(o(1), -0.7615942, 1e-6);
  x(0) = -2.0f;
  o = m.forward(x);
  EXPECT_EQ(o(0), 0.0f);
  EXPECT_EQ(o(1), 0.0f);
  // The identity network is exactly zero on any input.
  Rng rng(3);
  for (int i = 0; i < kFeatureCount; ++i) x(i) = static_cast<float>(rng.uniform(-1, 1));
  EXPECT_EQ(ResidualMlp::identity().forward(x), (Eigen::Vector2f::Zero()));
}

TEST(ResidualMlp, ValidateRejectsNonFiniteWeightsAndBadScaling) {
  ResidualMlp m;
  m.w3(4, 7) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(m.validate(), std::invalid_argument);
  ResidualMlp s;
  s.feature_std(3) = 0.0f;
  EXPECT_THROW(s.validate(), std::invalid_argument);
}

TEST(SafetyShield, RejectsASteerIntoAnObstacleAndAcceptsTheSafeOne) {
  // Robot at (5, 5) heading +x at v = 0.5; a standing obstacle (r = 0.25) ahead-left at
  // (5.8, 5.5). d_safe(0.5) = 0.12 + 0.25 + 0.5 * 0.2 + 0.25 / 2 = 0.595 m. Over a 1 s horizon
  // (20 steps) the closest approach is 0.517 m turning left at 20 deg/s, 0.583 m straight
  // ahead and 0.663 m turning right: only the right turn is accepted.
  OpenPlane plane;
  const std::vector<ObstacleState> obstacles{{{5.8, 5.5}, {0.0, 0.0}, 0.25, true}};
  const ShieldContext ctx{plane.field, UnicycleLimits{}, kRobotRadius, kDt, OfmpcParams{}};
  ShieldParams p;
  p.horizon_steps = 20;
  const Pose2 pose{5.0, 5.0, 0.0};
  EXPECT_FALSE(shieldAccepts({0.5, 0.349}, pose, obstacles, ctx, p));
  EXPECT_FALSE(shieldAccepts({0.5, 0.0}, pose, obstacles, ctx, p));
  EXPECT_TRUE(shieldAccepts({0.5, -0.349}, pose, obstacles, ctx, p));
  // An absent obstacle does not count.
  std::vector<ObstacleState> absent = obstacles;
  absent[0].present = false;
  EXPECT_TRUE(shieldAccepts({0.5, 0.349}, pose, absent, ctx, p));
}

TEST(SafetyShield, ACommandAwayFromAnObstacleInsideDSafeIsRejected) {
  // Robot at (5, 5) heading +x; a disc (r = 0.25) standing 0.001 m behind it, centre distance
  // 0.371 m. Driving on at 0.3 m/s: d_safe(0.3) = 0.37 + 0.3 * 0.2 + 0.09 / 2 = 0.475 m, and after
  // one step the distance is 0.371 + 0.015 = 0.386 m < 0.475: eq. (13) rejects it although the
  // command only takes the robot away (the paper's literal check), as it rejects driving at the
  // disc ahead. Standing still, d_safe(0) = 0.37 m < 0.371 m: accepted.
  OpenPlane plane;
  const Pose2 pose{5.0, 5.0, 0.0};
  const std::vector<ObstacleState> behind{{{5.0 - 0.371, 5.0}, {0.0, 0.0}, 0.25, true}};
  const std::vector<ObstacleState> ahead{{{5.0 + 0.371, 5.0}, {0.0, 0.0}, 0.25, true}};
  const ShieldParams p;
  const ShieldContext ctx{plane.field, UnicycleLimits{}, kRobotRadius, kDt, OfmpcParams{}};
  EXPECT_FALSE(shieldAccepts({0.3, 0.0}, pose, behind, ctx, p));
  EXPECT_FALSE(shieldAccepts({0.3, 0.0}, pose, ahead, ctx, p));
  EXPECT_TRUE(shieldAccepts({0.0, 0.0}, pose, behind, ctx, p));
}

TEST(SafetyShield, TheDwellChecksTheStopAgainstAnObstacleWalkingIntoIt) {
  // A standing robot at (6, 6) keeps standing (command (0, 0)); an obstacle (r = 0.25) at
  // (7, 6) walks toward it at 0.5 m/s along -x. Contact distance 0.12 + 0.25 = 0.37 m.
  // Horizon 3 steps: the obstacle reaches x = 7 - 0.5 * 0.15 = 6.925, gap 0.925 - 0.37 = 0.555.
  // The robot is at rest from the start, so the wait begins at step 4:
  //   dwell 20 (steps 4..23, t <= 1.15 s): x = 7 - 0.575 = 6.425, gap 0.055;
  //   dwell 40 (steps 4..43): at step 40 (t = 2 s) the obstacle stands on the robot, -0.37.
  OpenPlane plane;
  const std::vector<ObstacleState> obstacles{{{7.0, 6.0}, {-0.5, 0.0}, 0.25, true}};
  const ShieldContext ctx{plane.field, UnicycleLimits{}, kRobotRadius, kDt, OfmpcParams{}};
  const Pose2 pose{6.0, 6.0, 0.0};
  ShieldParams p;
  const PredictedSeparation none = predictSeparation({0.0, 0.0}, pose, obstacles, ctx, p);
  EXPECT_NEAR(none.contact_gap_m, 0.555, 1e-9);
  EXPECT_TRUE(std::isinf(none.standing_gap_m));
  EXPECT_NEAR(none.overallGap(), 0.555, 1e-9);
  p.dwell_steps = 20;
  const PredictedSeparation short_wait = predictSeparation({0.0, 0.0}, pose, obstacles, ctx, p);
  EXPECT_NEAR(short_wait.contact_gap_m, 0.555, 1e-9);
  EXPECT_NEAR(short_wait.standing_gap_m, 0.055, 1e-9);
  p.dwell_steps = 40;
  const PredictedSeparation long_wait = predictSeparation({0.0, 0.0}, pose, obstacles, ctx, p);
  EXPECT_NEAR(long_wait.standing_gap_m, -0.37, 1e-9);
  EXPECT_NEAR(long_wait.overallGap(), -0.37, 1e-9);
  // A robot still moving at the end of the horizon (braking tail not checked) never waits.
  p.check_braking = false;
  EXPECT_TRUE(std::isinf(predictSeparation({0.5, 0.0}, pose, obstacles, ctx, p).standing_gap_m));
  ShieldParams bad;
  bad.dwell_steps = -1;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

TEST(SafetyShield, TheWaitBeginsTheStepAfterTheBrakingTail) {
  // Limits that stop the robot in one step (a_max = 100 m/s^2). Command (0.5, 0) from (6, 6):
  // the 3-step horizon ends at x = 6.075, the braking tail is step 4 (v = 0, no motion), so the
  // wait begins at step 5 (t = 0.25 s). An obstacle on the x axis moving -x at 1 m/s from
  // x = 6.325 stands on the robot at exactly t = 0.25 s: with a 1-step dwell the standing gap is
  // 0 - 0.37 = -0.37 (at step 4 it would have been 0.05 - 0.37 = -0.32).
  OpenPlane plane;
  UnicycleLimits stiff;
  stiff.a_max = 100.0;
  const ShieldContext ctx{plane.field, stiff, kRobotRadius, kDt, OfmpcParams{}};
  const std::vector<ObstacleState> obstacles{{{6.325, 6.0}, {-1.0, 0.0}, 0.25, true}};
  ShieldParams p;
  p.dwell_steps = 1;
  const PredictedSeparation s = predictSeparation({0.5, 0.0}, {6.0, 6.0, 0.0}, obstacles, ctx, p);
  EXPECT_NEAR(s.standing_gap_m, -0.37, 1e-9);
  EXPECT_NEAR(s.contact_gap_m, -0.32, 1e-9);  // step 4, the tail
}

TEST(SafetyShield, WithADwellTheEvasionRuleSeesThatTheStopWillBeWalkedInto) {
  // Robot (6, 6) heading +x; an obstacle (r = 0.25) at (6.05, 5.45) crosses upward at 0.5 m/s
  // and passes through (6.05, 6) at t = 1.1 s. No braking tail (check_braking off), 3 steps.
  // Candidate (0.5, 0): at step 1 the distance is 0.5256 < d_safe(0.5) = 0.595, so the literal
  // check fails; its smallest contact gap is at step 3, hypot(0.025, 0.475) - 0.37 = 0.1057.
  // Fallback stop (0, 0): hypot(0.05, 0.475) - 0.37 = 0.1076 over the horizon, larger, so
  // without a dwell the evasion rule keeps the stop. With a 30-step dwell the stopped robot is
  // walked into (standing gap hypot(0.05, 0) - 0.37 = -0.32 at t = 1.1 s), while the candidate
  // is still moving at the horizon's end (no wait): the rule accepts the candidate.
  OpenPlane plane;
  const ShieldContext ctx{plane.field, UnicycleLimits{}, kRobotRadius, kDt, OfmpcParams{}};
  const std::vector<ObstacleState> obstacles{{{6.05, 5.45}, {0.0, 0.5}, 0.25, true}};
  const Pose2 pose{6.0, 6.0, 0.0};
  ShieldParams p;
  p.check_braking = false;
  EXPECT_FALSE(shieldAccepts({0.5, 0.0}, pose, obstacles, ctx, p));
  EXPECT_NEAR(predictSeparation({0.5, 0.0}, pose, obstacles, ctx, p).contact_gap_m,
              std::hypot(0.025, 0.475) - 0.37, 1e-9);
  EXPECT_NEAR(predictSeparation({0.0, 0.0}, pose, obstacles, ctx, p).contact_gap_m,
              std::hypot(0.05, 0.475) - 0.37, 1e-9);
  EXPECT_FALSE(shieldAcceptsEvasion({0.5, 0.0}, {0.0, 0.0}, pose, obstacles, ctx, p));
  p.dwell_steps = 30;
  EXPECT_NEAR(predictSeparation({0.0, 0.0}, pose, obstacles, ctx, p).standing_gap_m, 0.05 - 0.37,
              1e-9);
  EXPECT_TRUE(shieldAcceptsEvasion({0.5, 0.0}, {0.0, 0.0}, pose, obstacles, ctx, p));
}

TEST(SafetyShield, EnforcesTheCommandLimitsAndStaticClearance) {
  OpenPlane plane;
  const ShieldContext ctx{plane.field, UnicycleLimits{}, kRobotRadius, kDt, OfmpcParams{}};
  const ShieldParams p;  // 3 steps
  const Pose2 pose{5.0, 5.0, 0.0};
  EXPECT_TRUE(shieldAccepts({1.0, 0.349}, pose, {}, ctx, p));
  EXPECT_FALSE(shieldAccepts({1.01, 0.0}, pose, {}, ctx, p));  // v > v_max
  EXPECT_FALSE(shieldAccepts({-0.1, 0.0}, pose, {}, ctx, p));  // v < v_min = 0
  EXPECT_FALSE(shieldAccepts({0.5, 0.36}, pose, {}, ctx, p));  // |omega| > 20 deg/s
  EXPECT_FALSE(shieldAccepts({std::nan(""), 0.0}, pose, {}, ctx, p));

  // A wall: cells x >= 6 m occupied. From x = 5.76 at 1 m/s the disc (r = 0.12) reaches the
  // wall within 3 steps (5.76 + 0.15 + 0.12 > 6); at 0.2 m/s it stays 0.09 m clear.
  OccupancyGrid g(100, 60, 0.2);
  for (int r = 0; r < 60; ++r) {
    for (int c = 30; c < 100; ++c) g.set({c, r}, CellState::Occupied);
  }
  const DistanceField wall(g, {UnknownCells::Occupied, false});
  const ShieldContext wc{wall, UnicycleLimits{}, kRobotRadius, kDt, OfmpcParams{}};
  EXPECT_FALSE(shieldAccepts({1.0, 0.0}, {5.76, 5.0, 0.0}, {}, wc, p));
  EXPECT_TRUE(shieldAccepts({0.2, 0.0}, {5.76, 5.0, 0.0}, {}, wc, p));
}

/// Drives `controller` along a straight 16 m reference on the open plane for `steps` steps
/// with one obstacle crossing ahead; returns the commands.
std::vector<UnicycleCommand> drive(Controller& controller, int steps) {
  OpenPlane plane;
  const ReferencePath path({{2.0, 6.0}, {18.0, 6.0}});
  controller.reset(path);
  Pose2 pose{2.0, 6.0, 0.0};
  UnicycleCommand prev{};
  ObstacleState o{{8.0, 9.0}, {0.0, -0.4}, 0.25, true};
  std::vector<UnicycleCommand> out;
  for (int k = 0; k < steps; ++k) {
    const std::vector<ObstacleState> obs{o};
    const UnicycleCommand u = controller.compute({pose, prev, obs}).command;
    out.push_back(u);
    pose = integrateArc(pose, u, kDt);
    prev = u;
    o.position += o.velocity * kDt;
  }
  return out;
}

TEST(NeuralOfmpc, AZeroResidualReproducesOfmpcStepForStep) {
  OpenPlane plane;
  Ofmpc ofmpc(plane.field, UnicycleLimits{}, kRobotRadius, kDt);
  NeuralOfmpc neural(plane.field, UnicycleLimits{}, kRobotRadius, kDt, OfmpcParams{},
                     std::make_shared<ResidualMlp>(ResidualMlp::identity()));
  const auto a = drive(ofmpc, 400);
  const auto b = drive(neural, 400);
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].v, b[k].v) << "step " << k;
    ASSERT_EQ(a[k].omega, b[k].omega) << "step " << k;
  }
  EXPECT_EQ(neural.stats().counter("shield_checks"), 400u);
}

TEST(NeuralOfmpc, TheShieldReplacesAnUnsafeResidualByOfmpc) {
  // A residual that always asks for 1.9x OFMPC's speed and a hard left turn. A standing
  // obstacle 0.63 m ahead-left: the learned command (0.65 m/s after the acceleration limit)
  // would come within 0.54 m in 3 steps, inside d_safe(0.65) = 0.12 + 0.25 + 0.13 + 0.21 =
  // 0.71 m, so the shield replaces it by u_of exactly.
  OpenPlane plane;
  auto model = std::make_shared<ResidualMlp>();
  model->b4 << static_cast<float>(std::atanh(0.9)), static_cast<float>(std::atanh(0.8));
  NeuralOfmpc neural(plane.field, UnicycleLimits{}, kRobotRadius, kDt, OfmpcParams{}, model);
  const ReferencePath path({{2.0, 6.0}, {18.0, 6.0}});
  neural.reset(path);
  Pose2 pose{6.0, 6.0, 0.0};
  const std::vector<ObstacleState> obs{{{6.6, 6.2}, {0.0, 0.0}, 0.25, true}};
  const UnicycleCommand u = neural.compute({pose, {0.6, 0.0}, obs}).command;
  EXPECT_TRUE(neural.lastStep().shield_rejected);
  EXPECT_EQ(u.v, neural.lastStep().ofmpc.v);
  EXPECT_EQ(u.omega, neural.lastStep().ofmpc.omega);
  EXPECT_EQ(neural.stats().counter("shield_interventions"), 1u);
  // Far from everything the same residual is accepted: faster and turning left.
  const UnicycleCommand free = neural.compute({{6.0, 6.0, 0.0}, {0.6, 0.0}, {}}).command;
  EXPECT_FALSE(neural.lastStep().shield_rejected);
  EXPECT_GT(free.omega, neural.lastStep().ofmpc.omega);
  NeuralOfmpcParams off;
  off.shield_enabled = false;
  NeuralOfmpc unshielded(plane.field, UnicycleLimits{}, kRobotRadius, kDt, OfmpcParams{}, model,
                         off);
  unshielded.reset(path);
  unshielded.compute({pose, {0.6, 0.0}, obs}).command;
  EXPECT_EQ(unshielded.stats().counter("shield_checks"), 0u);
}

TEST(NeuralOfmpc, TheCommandIsNotCappedAtTheNominalSpeed) {
  // 0.56 m before the end of a straight path, OFMPC's nominal speed is the goal approach's
  // sqrt(2 * goal_decel * (d - goal_tolerance)) = sqrt(2 * 0.5 * (0.56 - 0.2)) = 0.6 m/s, and
  // with nothing around v_of = v_nom (alpha = 1). A residual asking for beta = 1.9 wants
  // 1.14 m/s: clamped to v_max = 1, not to v_nom = 0.6 as the expert's labels are. The
  // acceleration bounds are loosened so eq. (8) does not bind, and the shield is off so only
  // the clamp decides.
  OpenPlane plane;
  UnicycleLimits limits;
  limits.a_max = 100.0;
  limits.alpha_max = 100.0;
  auto model = std::make_shared<ResidualMlp>();
  model->b4 << static_cast<float>(std::atanh(0.9)), 0.0f;
  const ReferencePath path({{2.0, 6.0}, {18.0, 6.0}});
  const ControlInput in{{17.44, 6.0, 0.0}, {0.6, 0.0}, {}};
  NeuralOfmpcParams params;
  params.shield_enabled = false;
  NeuralOfmpc neural(plane.field, limits, kRobotRadius, kDt, OfmpcParams{}, model, params);
  neural.reset(path);
  const UnicycleCommand u = neural.compute(in).command;
  EXPECT_NEAR(neural.lastStep().ofmpc.v, 0.6, 1e-9);
  EXPECT_DOUBLE_EQ(u.v, 1.0);
}

TEST(NeuralOfmpc, TheResidualChangesOfmpcsTurnInPlace) {
  // The robot at (6, 6) faces -x while its path runs +x: the look-ahead point (6.6, 6) is
  // behind it, heading error pi > turn_in_place_rad (60 deg), so OFMPC turns in place (v_nom =
  // 0). The heading is just under pi, so the error is just over -pi and it turns right at
  // omega = clamp(1.5 * (-pi), +-omega_max) = -omega_max. A residual asking for delta_omega =
  // +0.9 omega_max cancels most of that turn: -omega_max + 0.9 omega_max = -0.1 omega_max
  // (the paper's controller: the residual acts on every step).
  OpenPlane plane;
  UnicycleLimits limits;
  limits.alpha_max = 100.0;  // eq. (8) on omega does not bind, so only the residual differs
  auto model = std::make_shared<ResidualMlp>();
  model->b4 << 0.0f, static_cast<float>(std::atanh(0.9));
  const ReferencePath path({{2.0, 6.0}, {18.0, 6.0}});
  const ControlInput in{{6.0, 6.0, kPi - 1e-3}, {0.0, 0.0}, {}};
  NeuralOfmpc neural(plane.field, limits, kRobotRadius, kDt, OfmpcParams{}, model);
  neural.reset(path);
  const UnicycleCommand u = neural.compute(in).command;
  const double omega_max = limits.omega_max;
  EXPECT_NEAR(neural.lastStep().ofmpc.omega, -omega_max, 1e-12);
  EXPECT_EQ(u.v, 0.0);
  EXPECT_NEAR(u.omega, -0.1 * omega_max, 1e-6);  // the float bias: tanh(atanh(0.9)) to 1e-7
  EXPECT_EQ(neural.stats().counter("shield_checks"), 1u);
}

TEST(NeuralOfmpc, TheEvasionRuleKeepsAResidualThatOutrunsAnObstacleFromBehind) {
  // Robot (6, 6) heading +x at 0.5 m/s; an obstacle (r = 0.25) 0.6 m behind it, at (5.4, 6),
  // also heading +x at 0.5 m/s. OFMPC sees the risk and slows (0.45 m/s), which lets it close
  // in. The residual asks for beta = 1.5, 0.675 m/s: 0.55 m/s after the acceleration limit
  // (0.5 + a_max dt). d_safe(0.55) = 0.37 + 0.55 * 0.2 + 0.55^2 / 2 = 0.63125 m > 0.6 m, so
  // the literal check (eq. 13) fails at once; but keeping ahead predicts a larger contact gap
  // than slowing, with no contact over the horizon and the braking tail: the evasion rule
  // accepts it.
  OpenPlane plane;
  auto model = std::make_shared<ResidualMlp>();
  model->b4 << static_cast<float>(std::atanh(0.5)), 0.0f;  // beta_v = 1.5
  NeuralOfmpcParams params;
  NeuralOfmpc neural(plane.field, UnicycleLimits{}, kRobotRadius, kDt, OfmpcParams{}, model,
                     params);
  neural.reset(ReferencePath({{2.0, 6.0}, {18.0, 6.0}}));
  const std::vector<ObstacleState> obs{{{5.4, 6.0}, {0.5, 0.0}, 0.25, true}};
  const Pose2 pose{6.0, 6.0, 0.0};
  const UnicycleCommand u = neural.compute({pose, {0.5, 0.0}, obs}).command;
  const auto& step = neural.lastStep();
  EXPECT_NEAR(step.ofmpc.v, 0.45, 1e-12);
  EXPECT_NEAR(step.residual.v, 0.55, 1e-12);
  const ShieldContext ctx{plane.field, UnicycleLimits{}, kRobotRadius, kDt, OfmpcParams{}};
  EXPECT_FALSE(shieldAccepts(step.residual, pose, obs, ctx, ShieldParams{}));
  EXPECT_GT(predictSeparation(step.residual, pose, obs, ctx, ShieldParams{}).contact_gap_m, 0.0);
  EXPECT_EQ(u.v, step.residual.v);
  EXPECT_FALSE(step.shield_rejected);
  EXPECT_EQ(neural.stats().counter("shield_evasions"), 1u);
  EXPECT_EQ(neural.stats().counter("shield_interventions"), 0u);
  // With the rule off the literal shield replaces it: by u_of if that passes, else a brake.
  params.shield.allow_evasion = false;
  NeuralOfmpc literal(plane.field, UnicycleLimits{}, kRobotRadius, kDt, OfmpcParams{}, model,
                      params);
  literal.reset(ReferencePath({{2.0, 6.0}, {18.0, 6.0}}));
  EXPECT_LT(literal.compute({pose, {0.5, 0.0}, obs}).command.v, 0.5);
  EXPECT_TRUE(literal.lastStep().shield_rejected);
  EXPECT_EQ(literal.stats().counter("shield_interventions"), 1u);
}

TEST(NeuralOfmpc, TheSpeedFactorScalesOfmpcsCommand) {
  // Eq. (10): v = beta_v * v_of. An obstacle right in front: OFMPC stops (v_of = 0), so no beta
  // moves the robot. On the open path from rest OFMPC's v_of is the acceleration limit,
  // a_max dt = 0.05 m/s, and beta_v = 0.5 gives 0.025 m/s.
  OpenPlane plane;
  auto model = std::make_shared<ResidualMlp>();
  model->b4 << static_cast<float>(std::atanh(-0.5)), 0.0f;  // beta_v = 0.5
  const ReferencePath path({{2.0, 6.0}, {18.0, 6.0}});
  const std::vector<ObstacleState> obs{{{6.5, 6.0}, {-0.3, 0.0}, 0.25, true}};
  NeuralOfmpcParams params;
  params.shield_enabled = false;
  NeuralOfmpc neural(plane.field, UnicycleLimits{}, kRobotRadius, kDt, OfmpcParams{}, model,
                     params);
  neural.reset(path);
  EXPECT_EQ(neural.compute({{6.0, 6.0, 0.0}, {0.0, 0.0}, obs}).command.v, 0.0);
  neural.reset(path);
  const UnicycleCommand free = neural.compute({{6.0, 6.0, 0.0}, {0.0, 0.0}, {}}).command;
  EXPECT_NEAR(neural.lastStep().ofmpc.v, 0.05, 1e-12);
  EXPECT_NEAR(free.v, 0.025, 1e-9);
}

}  // namespace
}  // namespace ofnav

namespace ofnav {
namespace {

/// Limits whose acceleration bounds do not bind, so each candidate is executed as asked.
UnicycleLimits looseLimits() {
  UnicycleLimits l;
  l.a_max = 100.0;
  l.alpha_max = 100.0;
  return l;
}

TEST(HybridExpert, PicksTheOnlyCollisionFreeCandidate) {
  // The shield scene above: robot (5, 5) heading +x at 0.5 m/s, a standing obstacle at
  // (5.8, 5.5). Candidates alpha = 1 and delta_omega in {-0.349, 0, +0.349} over 20 steps:
  // closest approaches 0.663 (right), 0.583 (straight), 0.517 m (left) against d_safe = 0.595 m.
  // Only the right turn survives.
  OpenPlane plane;
  const ReferencePath path({{5.0, 5.0}, {15.0, 5.0}});
  const std::vector<ObstacleState> obs{{{5.8, 5.5}, {0.0, 0.0}, 0.25, true}};
  const ControlInput input{{5.0, 5.0, 0.0}, {0.5, 0.0}, obs};
  OfmpcDiagnostics diag;
  diag.progress_s = 0.0;
  diag.nominal = {0.5, 0.0};
  const ExpertContext ctx{plane.field, looseLimits(), kRobotRadius, kDt, OfmpcParams{}};
  ExpertParams p;
  p.alphas = {1.0};
  p.omega_candidates = 3;
  p.horizon_steps = 20;
  p.screening = ExpertScreening::DSafe;
  const ExpertLabel label = expertLabel(input, {0.5, 0.0}, diag, path, ctx, p);
  ASSERT_TRUE(label.found);
  EXPECT_EQ(label.safe_candidates, 1);
  EXPECT_DOUBLE_EQ(label.delta_omega, -p.delta_omega_max);
  EXPECT_DOUBLE_EQ(label.target_omega, -1.0);
  EXPECT_DOUBLE_EQ(label.target_v, 0.0);  // beta = 1
}

TEST(HybridExpert, TheDefaultContactScreeningDiscardsACandidateThatReachesAWall) {
  // A wall of cells across x in [6.0, 6.2] m; the robot at (5, 5) heading +x at 0.5 m/s. The
  // limits do not bind, so a candidate is held for the 20-step (1 s) horizon and then brakes to
  // rest in one step. alpha = 2 (1 m/s) ends at x = 6.0: its disc (front 6.12) is in the wall,
  // so the default contact screening discards it, though forward progress would make it the
  // cheapest. alpha = 1 (0.5 m/s) ends at 5.5, front 5.62, 0.38 m from the wall (> the 0.1 m
  // contact margin): the only survivor, label beta = 1 (target o_1 = 0).
  OccupancyGrid grid{100, 60, 0.2};
  for (int y = 0; y < 60; ++y) grid.set({30, y}, CellState::Occupied);
  const DistanceField field(grid, {UnknownCells::Occupied, false});
  const ReferencePath path({{2.0, 5.0}, {15.0, 5.0}});
  const ControlInput input{{5.0, 5.0, 0.0}, {0.5, 0.0}, {}};
  OfmpcDiagnostics diag;
  diag.progress_s = 3.0;
  diag.nominal = {1.0, 0.0};
  const ExpertContext ctx{field, looseLimits(), kRobotRadius, kDt, OfmpcParams{}};
  ExpertParams p;
  ASSERT_EQ(p.screening, ExpertScreening::Contact);  // the default
  p.alphas = {1.0, 2.0};
  p.omega_candidates = 1;
  const ExpertLabel label = expertLabel(input, {0.5, 0.0}, diag, path, ctx, p);
  ASSERT_TRUE(label.found);
  EXPECT_EQ(label.safe_candidates, 1);
  EXPECT_DOUBLE_EQ(label.beta, 1.0);
  EXPECT_DOUBLE_EQ(label.target_v, 0.0);
  // In the open both survive and the faster one wins.
  OpenPlane plane;
  const ExpertContext open{plane.field, looseLimits(), kRobotRadius, kDt, OfmpcParams{}};
  const ExpertLabel free = expertLabel(input, {0.5, 0.0}, diag, path, open, p);
  EXPECT_EQ(free.safe_candidates, 2);
  EXPECT_DOUBLE_EQ(free.beta, 2.0);
}

TEST(HybridExpert, OnAnOpenStraightPathItAsksForSpeedAndNoTurn) {
  // No obstacles: progress dominates, so the fastest straight candidate wins: alpha = 2 on
  // v_of = 0.5 gives v = 1 = v_max (target o_1 = 1), delta_omega = 0 (target o_2 = 0).
  OpenPlane plane;
  const ReferencePath path({{2.0, 5.0}, {15.0, 5.0}});
  const ControlInput input{{5.0, 5.0, 0.0}, {0.5, 0.0}, {}};
  OfmpcDiagnostics diag;
  diag.progress_s = 3.0;
  diag.nominal = {1.0, 0.0};  // OFMPC's nominal speed on an open straight path: v_max
  const ExpertContext ctx{plane.field, looseLimits(), kRobotRadius, kDt, OfmpcParams{}};
  const ExpertLabel label = expertLabel(input, {0.5, 0.0}, diag, path, ctx, ExpertParams{});
  ASSERT_TRUE(label.found);
  EXPECT_EQ(label.safe_candidates, 99);  // 9 alphas x 11 turn rates, all safe
  EXPECT_DOUBLE_EQ(label.beta, 2.0);
  EXPECT_DOUBLE_EQ(label.delta_omega, 0.0);
  EXPECT_DOUBLE_EQ(label.target_v, 1.0);
  EXPECT_DOUBLE_EQ(label.command.v, 1.0);
}

/// The crossing of the next three tests: the robot at (5, 5) heading +x at 0.5 m/s on a path
/// along y = 5, an obstacle (r = 0.25) crossing x = 5 along +y at 0.5 m/s from (5, 3.5); the
/// limits do not bind, so each candidate is executed exactly and brakes to rest in one step.
struct CrossingScene {
  CrossingScene() = default;
  CrossingScene(const CrossingScene&) = delete;  // input refers to obs
  OpenPlane plane;
  ReferencePath path{{{2.0, 5.0}, {15.0, 5.0}}};
  std::vector<ObstacleState> obs{{{5.0, 3.5}, {0.0, 0.5}, 0.25, true}};
  ControlInput input{{5.0, 5.0, 0.0}, {0.5, 0.0}, obs};
  OfmpcDiagnostics diag = [] {
    OfmpcDiagnostics d;
    d.progress_s = 3.0;
    d.nominal = {1.0, 0.0};
    return d;
  }();
  ExpertContext ctx{plane.field, looseLimits(), kRobotRadius, kDt, OfmpcParams{}};
  ExpertLabel label(const UnicycleCommand& u_of, const ExpertParams& p) const {
    return expertLabel(input, u_of, diag, path, ctx, p);
  }
};

TEST(HybridExpert, WithADwellAStopInAnObstaclesWayIsNoPlaceToWait) {
  // Robot (5, 5) heading +x at 0.5 m/s; the limits do not bind, so each candidate is executed
  // exactly and brakes to rest in one step. Candidates alpha in {0, 2} on v_of = 0.5, no turn:
  // alpha = 0 stands at (5, 5), alpha = 2 drives 1 m/s for 1 s to (6, 5). An obstacle crosses
  // x = 5 along +y at 0.5 m/s from (5, 3.5): it reaches the standing robot at t = 3 s.
  // Over the 1 s horizon both keep > 0.9 m of contact gap, so both pass the screening.
  // Cost (w_progress = 0): alpha = 0 keeps d - d_safe(0) >= 1.0 - 0.37 = 0.63 > guard 0.5, no
  // clearance penalty; alpha = 2 comes within d = 1.342 m (step 12) of the obstacle with
  // d_safe(1) = 0.37 + 0.2 + 0.5 = 1.07, penalty 1 - 0.272 / 0.5 = 0.456: alpha = 0 wins.
  // With a 3 s dwell (60 steps) the obstacle walks into the stopped alpha = 0 robot (step 60),
  // while it passes 1 m behind the alpha = 2 robot: only alpha = 2 survives.
  const CrossingScene scene;
  ExpertParams p;
  p.alphas = {0.0, 2.0};
  p.omega_candidates = 1;
  p.w_progress = 0.0;
  const ExpertLabel wait = scene.label({0.5, 0.0}, p);
  ASSERT_TRUE(wait.found);
  EXPECT_EQ(wait.safe_candidates, 2);
  EXPECT_DOUBLE_EQ(wait.beta, 0.0);
  p.dwell_steps = 60;
  const ExpertLabel go = scene.label({0.5, 0.0}, p);
  ASSERT_TRUE(go.found);
  EXPECT_EQ(go.safe_candidates, 1);
  EXPECT_DOUBLE_EQ(go.beta, 2.0);
  EXPECT_DOUBLE_EQ(go.command.v, 1.0);
}

TEST(HybridExpert, TheEscapeScreeningSeesTheStopAnObstacleWalksInto) {
  // The dwell scene above: alpha = 0 stands at (5, 5), alpha = 2 drives 1 m/s for 1 s to (6, 5);
  // the obstacle crosses x = 5 along +y at 0.5 m/s from (5, 3.5). Escape screening holds each
  // candidate 1 s (evasion.hold_s), brakes, and stands until 4 s (evasion.horizon_s): the
  // standing robot is within r_r + r_o + margin = 0.12 + 0.25 + 0.05 = 0.42 m of the obstacle
  // once 1.5 - 0.5 t < 0.42, at t = 2.16 s < 4 s, so alpha = 0 is not clear. alpha = 2 comes no
  // closer than 1.342 m (t = 0.6 s) and then stands 1 m beside the obstacle's line: the only
  // survivor, where the 1 s contact screening kept both and let alpha = 0 win.
  const CrossingScene scene;
  ExpertParams p;
  p.alphas = {0.0, 2.0};
  p.omega_candidates = 1;
  p.w_progress = 0.0;
  EXPECT_DOUBLE_EQ(scene.label({0.5, 0.0}, p).beta, 0.0);
  p.screening = ExpertScreening::Escape;
  const ExpertLabel go = scene.label({0.5, 0.0}, p);
  ASSERT_TRUE(go.found);
  EXPECT_FALSE(go.evasive);
  EXPECT_EQ(go.safe_candidates, 1);
  EXPECT_DOUBLE_EQ(go.beta, 2.0);
  EXPECT_DOUBLE_EQ(go.command.v, 1.0);
}

TEST(HybridExpert, WhenNoCandidateIsClearTheBestEscapeIsProjectedOntoTheOutputRange) {
  // The same scene with alpha = 0 the only candidate: standing is hit (t = 2.16 s), so the
  // escapes are rolled out. Pure pursuit along the path at 1 m/s (the first escape) ends at
  // (6, 5), clear, with the most progress; Hold (1, 0) ties and comes later. Projected on
  // v_of = 0.5: beta = 1 / 0.5 = 2, delta_omega = 0 - 0 = 0, so the label asks for 1 m/s.
  // With OFMPC stopped (v_of = 0) no beta can ask for speed: beta = 1, the robot stays.
  const CrossingScene scene;
  ExpertParams p;
  p.alphas = {0.0};
  p.omega_candidates = 1;
  p.screening = ExpertScreening::Escape;
  const ExpertLabel go = scene.label({0.5, 0.0}, p);
  ASSERT_TRUE(go.found);
  EXPECT_TRUE(go.evasive);
  EXPECT_TRUE(go.projected);
  EXPECT_EQ(go.safe_candidates, 0);
  EXPECT_DOUBLE_EQ(go.beta, 2.0);
  EXPECT_NEAR(go.delta_omega, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(go.target_v, 1.0);
  EXPECT_DOUBLE_EQ(go.command.v, 1.0);
  const ExpertLabel stay = scene.label({0.0, 0.0}, p);
  EXPECT_TRUE(stay.projected);
  EXPECT_DOUBLE_EQ(stay.beta, 1.0);
  EXPECT_DOUBLE_EQ(stay.command.v, 0.0);
}

TEST(HybridExpert, WithNothingSafeTheLabelFollowsOfmpc) {
  OpenPlane plane;
  const ReferencePath path({{2.0, 5.0}, {15.0, 5.0}});
  const std::vector<ObstacleState> obs{{{5.2, 5.0}, {0.0, 0.0}, 0.25, true}};  // overlapping
  const ControlInput input{{5.0, 5.0, 0.0}, {0.0, 0.0}, obs};
  OfmpcDiagnostics diag;
  const ExpertContext ctx{plane.field, UnicycleLimits{}, kRobotRadius, kDt, OfmpcParams{}};
  const ExpertLabel label = expertLabel(input, {0.0, 0.1}, diag, path, ctx, ExpertParams{});
  EXPECT_FALSE(label.found);
  EXPECT_EQ(label.safe_candidates, 0);
  EXPECT_EQ(label.target_v, 0.0);
  EXPECT_EQ(label.target_omega, 0.0);
  EXPECT_EQ(label.command.omega, 0.1);
}

}  // namespace
}  // namespace ofnav
