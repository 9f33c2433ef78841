// Consumer of an installed ofnav: the README's library example, through the public API only.
#include <cstdio>
#include <ofnav/control/controller_factory.hpp>
#include <ofnav/planning/planner_factory.hpp>
#include <string>
#include <vector>

int main() {
  ofnav::OccupancyGrid grid(150, 100, 0.2);                                    // 30 m x 20 m
  for (int r = 0; r < 80; ++r) grid.set({75, r}, ofnav::CellState::Occupied);  // a wall with a gap

  ofnav::PlanningMap map(grid, {.inflation_radius_m = 0.12});  // distance field etc., once per map
  auto planner = ofnav::makePlanner("improved-astar", map);
  ofnav::PlanResult plan = planner->plan({.start = {1.5, 1.5}, .goal = {28.5, 18.5}});
  std::printf("status=%s waypoints=%zu dense=%zu\n",
              std::string(ofnav::toString(plan.status)).c_str(), plan.path.waypoints.size(),
              plan.path.dense.size());
  if (!plan.ok() || plan.path.waypoints.size() < 3) return 1;

  // The controller loop, on the robot's own model (no obstacles): it must reach the goal.
  const ofnav::UnicycleLimits limits;
  auto controller = ofnav::makeController("rpp", {map.distanceField(), limits, 0.12, 0.05});
  controller->reset(ofnav::ReferencePath(plan.path.dense));
  ofnav::Pose2 pose{1.5, 1.5, 0.0};
  ofnav::UnicycleCommand previous{};
  const std::vector<ofnav::ObstacleState> obstacles;
  ofnav::ControlStatus status = ofnav::ControlStatus::Ok;
  for (int k = 0; k < 4000 && status != ofnav::ControlStatus::AtGoal; ++k) {
    const ofnav::ControlResult r = controller->compute({pose, previous, obstacles});
    pose = ofnav::integrateArc(pose, r.command, 0.05);
    previous = r.command;
    status = r.status;
  }
  std::printf("controller status=%s at (%.2f, %.2f)\n",
              std::string(ofnav::toString(status)).c_str(), pose.x, pose.y);
  return status == ofnav::ControlStatus::AtGoal ? 0 : 1;
}
