// Freezing in static clutter (issue 23): a hand-built passage where the paper's OFMPC comes to a
// stop at the mouth of a gap and its static-stop override then holds for good, while ofnav-mpc
// drives through.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "ofnav/control/ofmpc.hpp"
#include "ofnav/control/ofnav_mpc.hpp"
#include "ofnav/planning/planner_factory.hpp"
#include "ofnav/planning/planning_map.hpp"
#include "ofnav/sim/episode.hpp"

namespace ofnav {
namespace {

// A 6 m x 4 m room at 0.05 m/cell (its border counts as a wall) cut by a 0.3 m thick wall
// across x in [2.85, 3.15] m, with one gap 0.4 m wide, y in [1.8, 2.2] m. The robot
// (r = 0.12 m) starts at (1, 1) facing +x; the goal (5, 3) is beyond the wall, so the path turns
// into the gap and out of it: 8 cm either side of a robot centred in it.
OccupancyGrid passage() {
  OccupancyGrid g(120, 80, 0.05);
  for (int r = 0; r < 80; ++r) {
    for (int c = 0; c < 120; ++c) {
      const Vec2 p = g.cellCenter({c, r});
      if (p.x() >= 2.85 && p.x() <= 3.15 && !(p.y() >= 1.8 && p.y() <= 2.2)) {
        g.set({c, r}, CellState::Occupied);
      }
    }
  }
  return g;
}

struct Passage {
  PlanningMap map{passage(), {.inflation_radius_m = 0.12}};
  EpisodeConfig config;
  Passage() {
    config.start = {1.0, 1.0, 0.0};
    config.goal = {5.0, 3.0};
    config.max_steps = 1200;  // 60 s
  }
};

TEST(StaticPassage, OfmpcStopsAtTheGapForGoodAndOfnavMpcGetsThrough) {
  Passage p;
  std::vector<std::unique_ptr<ObstacleMotion>> none;
  auto planner = makePlanner("improved-astar", p.map);
  Ofmpc ofmpc(p.map.distanceField(), p.config.limits, p.config.robot_radius_m, p.config.dt);
  const EpisodeResult stuck = runEpisode(p.map, *planner, ofmpc, none, p.config, true);
  EXPECT_EQ(stuck.metrics.outcome, EpisodeOutcome::Timeout);
  // It came to rest at the gap's mouth (its centre short of the wall) and never moved again
  // over the last 50 s: its override (Braking) held on nearly every step.
  ASSERT_EQ(stuck.trace.size(), 1200u);
  const Pose2& at10 = stuck.trace[200].pose;
  const Pose2& last = stuck.trace.back().pose;
  EXPECT_LT(at10.x, 2.85);
  EXPECT_NEAR(last.x, at10.x, 1e-6);
  EXPECT_NEAR(last.y, at10.y, 1e-6);
  EXPECT_GT(stuck.metrics.controller.stepsWith(ControlStatus::Braking), 1000u);

  OfnavMpc ours(p.map.distanceField(), p.config.limits, p.config.robot_radius_m, p.config.dt);
  const EpisodeMetrics through = runEpisode(p.map, *planner, ours, none, p.config).metrics;
  EXPECT_EQ(through.outcome, EpisodeOutcome::Success);
  EXPECT_GE(through.min_static_clearance_m, 0.0);
}

}  // namespace
}  // namespace ofnav
