// Consumer of an installed ofnav: plans on a tiny grid through the public API only.
#include <ofnav/planning/planner_factory.hpp>

#include <cstdio>

int main() {
  ofnav::OccupancyGrid grid(10, 10, 0.2);
  for (int r = 0; r < 8; ++r) grid.set({5, r}, ofnav::CellState::Occupied);
  ofnav::PlanningMap map(grid);
  auto planner = ofnav::makePlanner("improved-astar", map);
  ofnav::PlanRequest request;
  request.start = grid.cellCenter({1, 1});
  request.goal = grid.cellCenter({8, 1});
  const ofnav::PlanResult result = planner->plan(request);
  std::printf("status=%s waypoints=%zu\n", std::string(ofnav::toString(result.status)).c_str(),
              result.path.waypoints.size());
  return result.ok() ? 0 : 1;
}
