// Builds planners by the names the CLI and the scenario files use.
//
// The built-in planners (astar, sdm-astar, improved-astar, theta-star) are core's own. Planners
// that need a framework core must not link (rrt-star needs OMPL) are added at run time by their
// adapter through registerPlanner(), explicitly: the program's composition root calls the
// adapter's registration (ofnav::ompl::registerPlanners() in the CLI's main), and from then on
// plannerNames() lists them and makePlanner() builds them (common/registry.hpp).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "ofnav/planning/grid_astar.hpp"
#include "ofnav/planning/rrt_star_options.hpp"

namespace ofnav {

/// Parameters of every planner the factory can build, each with its documented default.
struct PlannerSettings {
  Connectivity connectivity = Connectivity::Eight;
  SdmOptions sdm{};
  KeyTurningNodeOptions key_turning_nodes{};
  /// Used by rrt-star (when the OMPL adapter is registered); its dense_spacing_m is replaced by
  /// the one below.
  RrtStarOptions rrt_star{};
  double dense_spacing_m = 0.1;

  static constexpr ParamChoice<Connectivity> kConnectivities[] = {{"4", Connectivity::Four},
                                                                  {"8", Connectivity::Eight}};
  template <class V>
  void describe(V& v) {
    v.choice({"connectivity", "", 0, 0, "grid moves: 4 or 8 neighbours"}, connectivity,
             std::span<const ParamChoice<Connectivity>>(kConnectivities));
    v.number({"dense_spacing_m", "m", 1e-3, 100.0,
              "spacing of the dense reference the controller tracks"},
             dense_spacing_m);
    v.group({"sdm", "", 0, 0, "the safety distance matrix (improved-astar, sdm-astar)"}, sdm);
    v.group({"key_turning_nodes", "", 0, 0, "the key turning nodes (improved-astar)"},
            key_turning_nodes);
    v.group({"rrt_star", "", 0, 0, "OMPL's RRT* (rrt-star)"}, rrt_star);
  }
  /// The table's ranges, then each planner's own checks.
  void validate() const;
};

/// The built-in names ("astar", "sdm-astar", "improved-astar", "theta-star", "jps"), then the
/// registered ones in the order they were registered. A copy: safe while another thread
/// registers.
std::vector<std::string> plannerNames();

/// Throws std::invalid_argument for an unknown name, listing the known ones.
std::unique_ptr<GlobalPlanner> makePlanner(std::string_view name, const PlanningMap& map,
                                           const PlannerSettings& settings = {});

/// Builds one planner; must return one whose name() is the name it was registered under.
using PlannerBuilder =
    std::function<std::unique_ptr<GlobalPlanner>(const PlanningMap&, const PlannerSettings&)>;

/// Adds a planner to the factory (thread-safe). Throws std::invalid_argument when the name is
/// empty, "all" (the CLI's word for every planner), contains '+' or ',' (the separators of the
/// harness's "PLANNER+CONTROLLER,..." lists), is already known, or the builder is empty.
/// Adapters make their own registration idempotent (std::call_once).
void registerPlanner(std::string name, PlannerBuilder builder);

}  // namespace ofnav
