#include "ofnav/planning/planner_factory.hpp"

#include <utility>

#include "ofnav/common/registry.hpp"
#include "ofnav/planning/theta_star.hpp"

namespace ofnav {

namespace {

/// A grid A* variant: astar, sdm-astar (+ the safety distance matrix), improved-astar (+ the
/// key turning nodes).
PlannerBuilder gridAStar(std::string name, bool sdm, bool key_turning_nodes,
                         bool jump_points = false) {
  return [name = std::move(name), sdm, key_turning_nodes, jump_points](
             const PlanningMap& map, const PlannerSettings& settings) {
    GridAStarOptions options;
    options.connectivity = settings.connectivity;
    options.dense_spacing_m = settings.dense_spacing_m;
    options.jump_points = jump_points;
    if (sdm) options.sdm = settings.sdm;
    if (key_turning_nodes) options.key_turning_nodes = settings.key_turning_nodes;
    return std::unique_ptr<GlobalPlanner>(
        std::make_unique<GridAStar>(map, std::move(options), name));
  };
}

/// Function-local static, so registration from any thread finds it constructed.
NamedRegistry<PlannerBuilder>& registry() {
  static NamedRegistry<PlannerBuilder> r(
      "planner", "registerPlanner",
      {{"astar", gridAStar("astar", false, false)},
       {"sdm-astar", gridAStar("sdm-astar", true, false)},
       {"improved-astar", gridAStar("improved-astar", true, true)},
       {"theta-star",
        [](const PlanningMap& map, const PlannerSettings& settings) {
          ThetaStarOptions t;
          t.dense_spacing_m = settings.dense_spacing_m;
          return std::unique_ptr<GlobalPlanner>(std::make_unique<ThetaStar>(map, t));
        }},
       {"jps", gridAStar("jps", false, false, true)}});
  return r;
}

}  // namespace

std::vector<std::string> plannerNames() {
  return registry().names();
}

void registerPlanner(std::string name, PlannerBuilder builder) {
  registry().add(std::move(name), std::move(builder));
}

void PlannerSettings::validate() const {
  // Each planner's own checks first (they name "sdm.", "key_turning_nodes.", "rrt_star.").
  sdm.validate();
  key_turning_nodes.validate();
  rrt_star.validate();
  validateTable(*this, "planner");
}

std::unique_ptr<GlobalPlanner> makePlanner(std::string_view name, const PlanningMap& map,
                                           const PlannerSettings& settings) {
  // Built outside the registry's lock: building may take a while.
  return registry().find(name)(map, settings);
}

}  // namespace ofnav
