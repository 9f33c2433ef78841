// Builds planners by the names the CLI and the scenario files use.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "ofnav/planning/grid_astar.hpp"

namespace ofnav {

/// Parameters of every planner the factory can build, each with its documented default.
struct PlannerSettings {
  Connectivity connectivity = Connectivity::Eight;
  SdmOptions sdm{};
  KeyTurningNodeOptions key_turning_nodes{};
  double dense_spacing_m = 0.1;
};

/// "astar", "sdm-astar", "improved-astar", "theta-star".
const std::vector<std::string>& plannerNames();

/// Throws std::invalid_argument for an unknown name, listing the known ones.
std::unique_ptr<GlobalPlanner> makePlanner(std::string_view name, const PlanningMap& map,
                                           const PlannerSettings& settings = {});

}  // namespace ofnav
