// Consumer of an installed ofnav: the README's library example, through the public API only.
#include <cstdio>
#include <ofnav/planning/planner_factory.hpp>
#include <string>

int main() {
  ofnav::OccupancyGrid grid(150, 100, 0.2);                                    // 30 m x 20 m
  for (int r = 0; r < 80; ++r) grid.set({75, r}, ofnav::CellState::Occupied);  // a wall with a gap

  ofnav::PlanningMap map(grid, {.inflation_radius_m = 0.12});  // distance field etc., once per map
  auto planner = ofnav::makePlanner("improved-astar", map);
  ofnav::PlanResult r = planner->plan({.start = {1.5, 1.5}, .goal = {28.5, 18.5}});
  std::printf("status=%s waypoints=%zu dense=%zu\n", std::string(ofnav::toString(r.status)).c_str(),
              r.path.waypoints.size(), r.path.dense.size());
  return r.ok() && r.path.waypoints.size() >= 3 ? 0 : 1;
}
