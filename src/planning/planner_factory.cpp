#include "ofnav/planning/planner_factory.hpp"

#include <stdexcept>

#include "ofnav/planning/theta_star.hpp"

namespace ofnav {

const std::vector<std::string>& plannerNames() {
  static const std::vector<std::string> names{"astar", "sdm-astar", "improved-astar",
                                              "theta-star"};
  return names;
}

std::unique_ptr<GlobalPlanner> makePlanner(std::string_view name, const PlanningMap& map,
                                           const PlannerSettings& settings) {
  if (name == "theta-star") {
    ThetaStarOptions t;
    t.dense_spacing_m = settings.dense_spacing_m;
    return std::make_unique<ThetaStar>(map, t);
  }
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
