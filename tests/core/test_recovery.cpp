// Recovery from a blocked robot (sim/recovery.hpp): marking standing obstacles on the map,
// when the watcher replans, and a closed loop that only gets out with it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ofnav/control/controller_factory.hpp"
#include "ofnav/control/ofmpc.hpp"
#include "ofnav/planning/planner_factory.hpp"
#include "ofnav/sim/episode.hpp"
#include "ofnav/sim/recovery.hpp"

using ofnav::BlockedRecovery;
using ofnav::CellState;
using ofnav::EpisodeOutcome;
using ofnav::ObstacleState;
using ofnav::OccupancyGrid;
using ofnav::PlanningMap;
using ofnav::PlannerOnMap;
using ofnav::RecoveryOptions;
using ofnav::Vec2;

namespace {

constexpr double kRobotRadius = 0.12;

// 20 m x 8 m of free space at 0.2 m/cell, walls at the border.
PlanningMap openHall() { return PlanningMap(OccupancyGrid(100, 40, 0.2), {.inflation_radius_m = 0.12}); }

PlannerOnMap improvedAStar() {
  return [](const PlanningMap& m) { return ofnav::makePlanner("improved-astar", m); };
}

RecoveryOptions enabled() {
  RecoveryOptions o;
  o.enabled = true;
  return o;
}

// A disc standing on the straight line from the robot at (8, 4) to the goal at (18, 4), its
// edge 0.01 m from the robot's.
const ObstacleState kStandingAhead{{8.0 + kRobotRadius + 0.25 + 0.01, 4.0}, {0.0, 0.0}, 0.25, true};
const Vec2 kGoal{18.0, 4.0};

}  // namespace

TEST(MarkObstacles, MarksTheCellsWhoseCentresLieWithinRadiusPlusMargin) {
  // A disc of radius 0.25 + margin 0.1 = 0.35 m centred on the cell corner (1, 1). The nearest
  // cell centres are (0.9 | 1.1, 0.9 | 1.1), 0.141 m away; per quadrant the centres at offsets
  // (0.1, 0.1), (0.3, 0.1), (0.1, 0.3) are 0.141, 0.316, 0.316 m away (inside), (0.3, 0.3) is
  // 0.424 m and (0.5, 0.1) 0.510 m (outside): 4 x 3 = 12 cells.
  const OccupancyGrid grid(10, 10, 0.2);
  const std::vector<ObstacleState> o{{{1.0, 1.0}, {0.0, 0.0}, 0.25, true}};
  const OccupancyGrid marked = ofnav::markObstacles(grid, o, 0.1);
  EXPECT_EQ(marked.counts().occupied, 12u);
  EXPECT_EQ(marked.at({3, 4}), CellState::Occupied);  // centre (0.7, 0.9)
  EXPECT_EQ(marked.at({3, 3}), CellState::Free);      // centre (0.7, 0.7)
  // An absent obstacle and one off the map mark nothing; the input grid is not changed.
  const std::vector<ObstacleState> none{{{1.0, 1.0}, {0.0, 0.0}, 0.25, false},
                                        {{-5.0, -5.0}, {0.0, 0.0}, 0.25, true}};
  EXPECT_EQ(ofnav::markObstacles(grid, none, 0.1).counts().occupied, 0u);
  EXPECT_EQ(grid.counts().occupied, 0u);
}

TEST(BlockedRecovery, ReplansAroundAStandingObstacleOnceTheRobotHasStoodLongEnough) {
  const PlanningMap hall = openHall();
  BlockedRecovery recovery(hall, improvedAStar(), enabled(), kRobotRadius);
  const ofnav::Pose2 pose{8.0, 4.0, 0.0};
  const std::vector<ObstacleState> obstacles{kStandingAhead};
  // Standing from t = 0: nothing before blocked_after_s = 2 s.
  for (double t = 0.0; t < 1.99; t += 0.05) {
    EXPECT_FALSE(recovery.update(t, pose, 0.0, obstacles, kGoal, {}, 0)) << "t " << t;
  }
  const auto path = recovery.update(2.0, pose, 0.0, obstacles, kGoal, {}, 0);
  ASSERT_TRUE(path);
  EXPECT_EQ(recovery.replans(), 1);
  EXPECT_GT(recovery.timeS(), 0.0);
  // From the robot to the goal. Every cell whose centre is within 0.35 m of the disc's centre
  // is marked, so the marked squares cover the disc of radius 0.35 - 0.2 / sqrt(2) = 0.209 m
  // around it (a point that close lies in a cell whose centre is at most 0.141 m further), and
  // the planner keeps 0.12 m (its inflation) from them: past the first point (the robot, which
  // may stand inside that inflation) the path keeps 0.209 + 0.12 = 0.329 m from the centre.
  EXPECT_LT((path->dense.front() - Vec2(8.0, 4.0)).norm(), 1e-9);
  EXPECT_LT((path->dense.back() - kGoal).norm(), 1e-9);
  double closest = 1e9;
  for (std::size_t i = 1; i < path->dense.size(); ++i) {
    closest = std::min(closest, (path->dense[i] - kStandingAhead.position).norm());
  }
  EXPECT_GE(closest, 0.35 - 0.2 / std::sqrt(2.0) + 0.12 - 1e-9);
  // The next attempt waits another blocked_after_s.
  EXPECT_FALSE(recovery.update(2.05, pose, 0.0, obstacles, kGoal, {}, 0));
  EXPECT_TRUE(recovery.update(4.0, pose, 0.0, obstacles, kGoal, {}, 0));
  EXPECT_EQ(recovery.replans(), 2);
}

TEST(BlockedRecovery, NeedsAStoppedRobotAndAStandingObstacleNearIt) {
  const PlanningMap hall = openHall();
  const ofnav::Pose2 pose{8.0, 4.0, 0.0};
  {
    // Moving at 0.02 m/s (above stopped_speed_mps = 0.01) restarts the clock every step.
    BlockedRecovery r(hall, improvedAStar(), enabled(), kRobotRadius);
    for (double t = 0.0; t < 5.0; t += 0.05) {
      EXPECT_FALSE(r.update(t, pose, 0.02, {&kStandingAhead, 1}, kGoal, {}, 0));
    }
  }
  {
    // An obstacle walking at 0.05 m/s (not below standing_speed_mps) is not marked; one standing
    // 1.51 m away (beyond near_m = 1.5) neither: no attempt at all.
    ObstacleState walking = kStandingAhead;
    walking.velocity = {0.0, 0.05};
    ObstacleState far = kStandingAhead;
    far.position.x() = 8.0 + kRobotRadius + 0.25 + 1.51;
    BlockedRecovery r(hall, improvedAStar(), enabled(), kRobotRadius);
    EXPECT_FALSE(r.update(0.0, pose, 0.0, {&walking, 1}, kGoal, {}, 0));
    EXPECT_FALSE(r.update(2.0, pose, 0.0, {&walking, 1}, kGoal, {}, 0));
    EXPECT_FALSE(r.update(4.0, pose, 0.0, {&far, 1}, kGoal, {}, 0));
    EXPECT_EQ(r.attempts(), 0);
  }
  {
    // Off (the default), or out of replans, it never replans.
    BlockedRecovery off(hall, improvedAStar(), RecoveryOptions{}, kRobotRadius);
    EXPECT_FALSE(off.update(0.0, pose, 0.0, {&kStandingAhead, 1}, kGoal, {}, 0));
    EXPECT_FALSE(off.update(2.0, pose, 0.0, {&kStandingAhead, 1}, kGoal, {}, 0));
    RecoveryOptions once = enabled();
    once.max_replans = 1;
    BlockedRecovery r(hall, improvedAStar(), once, kRobotRadius);
    EXPECT_FALSE(r.update(0.0, pose, 0.0, {&kStandingAhead, 1}, kGoal, {}, 0));
    EXPECT_TRUE(r.update(2.0, pose, 0.0, {&kStandingAhead, 1}, kGoal, {}, 0));
    EXPECT_FALSE(r.update(4.0, pose, 0.0, {&kStandingAhead, 1}, kGoal, {}, 0));
    EXPECT_EQ(r.replans(), 1);
  }
}

TEST(BlockedRecovery, AnObstacleBlockingTheOnlyCorridorGivesNoPath) {
  // A 1 m wide corridor (5 cells; with the border walls the inflated robot's traversable
  // centres are y = 0.3, 0.5, 0.7) with a disc standing across it: the marked map has no way through, so the robot
  // keeps its path and waits (no replan, one attempt).
  const PlanningMap corridor(OccupancyGrid(100, 5, 0.2), {.inflation_radius_m = 0.12});
  const ObstacleState across{{5.0, 0.5}, {0.0, 0.0}, 0.25, true};
  BlockedRecovery r(corridor, improvedAStar(), enabled(), kRobotRadius);
  const ofnav::Pose2 pose{4.5, 0.5, 0.0};
  EXPECT_FALSE(r.update(0.0, pose, 0.0, {&across, 1}, {18.0, 0.5}, {}, 0));
  EXPECT_FALSE(r.update(2.0, pose, 0.0, {&across, 1}, {18.0, 0.5}, {}, 0));
  EXPECT_EQ(r.attempts(), 1);
  EXPECT_EQ(r.replans(), 0);
}

TEST(BlockedRecovery, NeverStartsAcrossAWall) {
  // A corridor 0.6 m wide (y = 4.4 .. 5.0) under a 0.2 m wall (5.0 .. 5.2), open space above.
  // The robot at (8, 4.7) stands between two discs 0.01 m from it, at x = 7.62 and 8.38: every
  // corridor cell within 1 m of it is marked or within the robot's radius of a marked one, and
  // the nearest traversable cells (0.81 m away) lie above the wall. A straight hop there would
  // cross the wall, so there is no start: an attempt, no path.
  OccupancyGrid grid(100, 40, 0.2);
  for (int col = 0; col < 100; ++col) {
    grid.set({col, 21}, CellState::Occupied);  // y = 4.2 .. 4.4
    grid.set({col, 25}, CellState::Occupied);  // y = 5.0 .. 5.2
  }
  const PlanningMap map(grid, {.inflation_radius_m = kRobotRadius});
  const double gap = kRobotRadius + 0.25 + 0.01;
  const std::vector<ObstacleState> discs{{{8.0 - gap, 4.7}, {0.0, 0.0}, 0.25, true},
                                         {{8.0 + gap, 4.7}, {0.0, 0.0}, 0.25, true}};
  RecoveryOptions o = enabled();
  o.blocked_after_s = 0.0;
  BlockedRecovery r(map, improvedAStar(), o, kRobotRadius);
  EXPECT_FALSE(r.update(0.0, {8.0, 4.7, 0.0}, 0.0, discs, {18.0, 7.0}, {}, 0));
  EXPECT_EQ(r.attempts(), 1);
  EXPECT_EQ(r.replans(), 0);
}

TEST(BlockedRecovery, EnabledWithoutAPlannerIsAnError) {
  const PlanningMap hall = openHall();
  EXPECT_THROW(BlockedRecovery(hall, PlannerOnMap{}, enabled(), kRobotRadius),
               std::invalid_argument);
  EXPECT_NO_THROW(BlockedRecovery(hall, PlannerOnMap{}, RecoveryOptions{}, kRobotRadius));
  // And so is runEpisode with the recovery on but no replanner, before the episode runs.
  ofnav::EpisodeConfig config;
  config.start = {2.0, 4.0, 0.0};
  config.goal = kGoal;
  config.recovery = enabled();
  auto planner = ofnav::makePlanner("improved-astar", hall);
  ofnav::Ofmpc ofmpc(hall.distanceField(), config.limits, config.robot_radius_m, config.dt);
  std::vector<std::unique_ptr<ofnav::ObstacleMotion>> none;
  EXPECT_THROW(ofnav::runEpisode(hall, *planner, ofmpc, none, config), std::invalid_argument);
  // A stopped_speed_mps the robot can never exceed is refused too.
  config.recovery.stopped_speed_mps = config.limits.v_max;
  EXPECT_THROW(config.validate(), std::invalid_argument);
}

TEST(RecoveryOptions, ValidateNamesTheField) {
  RecoveryOptions o;
  o.near_m = -1.0;
  try {
    o.validate();
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("near_m"), std::string::npos) << e.what();
  }
  RecoveryOptions n;
  n.max_replans = -1;
  EXPECT_THROW(n.validate(), std::invalid_argument);
  RecoveryOptions z;
  z.standing_speed_mps = 0.0;  // would mark nothing
  EXPECT_THROW(z.validate(), std::invalid_argument);
}

namespace {

struct HallRun {
  ofnav::EpisodeMetrics metrics;
  ofnav::Pose2 final_pose{};
};

// A controller of the factory (OFMPC by default) from (2, 4) to (18, 4) in the hall, against
// one obstacle, for at most 100 s.
HallRun runHall(const ObstacleState& obstacle, ofnav::ObstacleReaction reaction,
                std::optional<RecoveryOptions> recovery, const char* controller = "ofmpc") {
  const PlanningMap hall = openHall();
  ofnav::EpisodeConfig config;
  config.start = {2.0, 4.0, 0.0};
  config.goal = kGoal;
  config.max_steps = 2000;
  if (recovery) config.recovery = *recovery;
  auto planner = ofnav::makePlanner("improved-astar", hall);
  const auto ctl = ofnav::makeController(
      controller, {hall.distanceField(), config.limits, config.robot_radius_m, config.dt});
  const ofnav::StaticWorld world(hall.distanceField());
  std::vector<std::unique_ptr<ofnav::ObstacleMotion>> obstacles;
  obstacles.push_back(std::make_unique<ofnav::LinearMotion>(world, obstacle, reaction));
  const auto r = ofnav::runEpisode(hall, *planner, *ctl, obstacles, config, false, improvedAStar());
  return {r.metrics, r.final_pose};
}

}  // namespace

TEST(Episode, AYieldingObstacleHeadOnDeadlocksTheRobotUnlessItReplans) {
  // A disc walking head-on along the path at 0.4 m/s that waits while its next step would run
  // into the robot (reaction yield), as in s2_yield. RPP stops for it (its collision-ahead
  // check), the disc walks up to the robot and waits for it: without the recovery both stand
  // until the step limit. With it, the robot replans around the disc after standing 2 s, turns
  // away, drives off, the disc walks on, and the robot reaches the goal.
  const ObstacleState head_on{{14.0, 4.0}, {-0.4, 0.0}, 0.25, true};
  const HallRun stuck = runHall(head_on, ofnav::ObstacleReaction::Yield, std::nullopt, "rpp");
  EXPECT_EQ(stuck.metrics.outcome, EpisodeOutcome::Timeout);
  EXPECT_EQ(stuck.metrics.replans, 0);
  const HallRun out = runHall(head_on, ofnav::ObstacleReaction::Yield, enabled(), "rpp");
  EXPECT_EQ(out.metrics.outcome, EpisodeOutcome::Success);
  EXPECT_GE(out.metrics.replans, 1);
  EXPECT_GE(out.metrics.min_separation_m, 0.0);
  // OFMPC stays deadlocked with the recovery too: beside the disc, inside d_safe(v_nom), eq. (7)
  // scales its speed to zero whichever way the new path leads, so it replans until it runs
  // out of replans (max_replans, 20) and times out.
  const HallRun ofmpc = runHall(head_on, ofnav::ObstacleReaction::Yield, enabled());
  EXPECT_EQ(ofmpc.metrics.outcome, EpisodeOutcome::Timeout);
  EXPECT_EQ(ofmpc.metrics.replans, 20);
}

TEST(Episode, ADiscStandingForGoodIsPassedOnlyWithRoomForOfmpcsSafeDistance) {
  // A disc that never moves, in the middle of the path. Without the recovery OFMPC stops 1.57 m
  // short of it for good (recovery.hpp, near_m). With it, the robot replans around the disc
  // marked with mark_margin_m; but OFMPC's speed law (eq. 7) stops it wherever its nominal arc
  // comes within d_safe(v_nom) of the disc and does not recede from it, so a path 0.1 m wider
  // than the disc leaves it standing beside it; with 0.5 m it gets past. (The yielding discs
  // of the *_yield scenarios walk on once the robot has moved, which is why 0.1 m is the
  // default: docs/simulation.md.)
  const ObstacleState standing{{10.0, 4.0}, {0.0, 0.0}, 0.25, true};
  EXPECT_EQ(runHall(standing, ofnav::ObstacleReaction::None, std::nullopt).metrics.outcome,
            EpisodeOutcome::Timeout);
  const HallRun narrow = runHall(standing, ofnav::ObstacleReaction::None, enabled());
  EXPECT_EQ(narrow.metrics.outcome, EpisodeOutcome::Timeout);
  EXPECT_GE(narrow.metrics.replans, 1);
  RecoveryOptions wide = enabled();
  wide.mark_margin_m = 0.5;
  const HallRun past = runHall(standing, ofnav::ObstacleReaction::None, wide);
  EXPECT_EQ(past.metrics.outcome, EpisodeOutcome::Success);
  EXPECT_GE(past.metrics.replans, 1);
}
