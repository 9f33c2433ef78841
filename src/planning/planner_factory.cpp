#include "ofnav/planning/planner_factory.hpp"

#include <stdexcept>

namespace ofnav {

const std::vector<std::string>& plannerNames() {
  static const std::vector<std::string> names{"astar", "sdm-astar", "improved-astar"};
  return names;
}

std::unique_ptr<GlobalPlanner> makePlanner(std::string_view name, const PlanningMap& map,
                                           const PlannerSettings& settings) {
  GridAStarOptions options;
  options.connectivity = settings.connectivity;
  options.dense_spacing_m = settings.dense_spacing_m;
  if (name == "astar") {
  } else if (name == "sdm-astar") {
    options.sdm = settings.sdm;
  } else if (name == "improved-astar") {
    options.sdm = settings.sdm;
    options.key_turning_nodes = settings.key_turning_nodes;
  } else {
    std::string known;
    for (const auto& n : plannerNames()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown planner '" + std::string(name) + "' (known: " + known +
                                ")");
  }
  return std::make_unique<GridAStar>(map, std::move(options), std::string(name));
}

}  // namespace ofnav
