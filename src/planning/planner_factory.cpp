#include "ofnav/planning/planner_factory.hpp"

#include <mutex>
#include <stdexcept>
#include <utility>

#include "ofnav/planning/theta_star.hpp"

namespace ofnav {

namespace {

const std::vector<std::string>& builtinNames() {
  static const std::vector<std::string> names{"astar", "sdm-astar", "improved-astar", "theta-star"};
  return names;
}

/// The registered planners. Function-local statics, so registration from another static
/// initialiser (or from any thread) finds them constructed.
struct Registry {
  std::mutex mutex;
  std::vector<std::pair<std::string, PlannerBuilder>> entries;
};
Registry& registry() {
  static Registry r;
  return r;
}

std::string joinedNames() {
  std::string known;
  for (const auto& n : plannerNames()) known += (known.empty() ? "" : ", ") + n;
  return known;
}

}  // namespace

std::vector<std::string> plannerNames() {
  std::vector<std::string> names = builtinNames();
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  for (const auto& e : r.entries) names.push_back(e.first);
  return names;
}

void registerPlanner(std::string name, PlannerBuilder builder) {
  const std::string quoted = "registerPlanner: name '" + name + "'";
  if (name.empty() || name == "all" || name.find_first_of("+,") != std::string::npos) {
    throw std::invalid_argument(quoted +
                                " is not allowed (empty, 'all', or containing '+' or ',')");
  }
  if (!builder) throw std::invalid_argument(quoted + ": the builder is empty");
  for (const auto& n : builtinNames()) {
    if (n == name) throw std::invalid_argument(quoted + " is a built-in planner");
  }
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  for (const auto& e : r.entries) {
    if (e.first == name) throw std::invalid_argument(quoted + " is already registered");
  }
  r.entries.emplace_back(std::move(name), std::move(builder));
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
    PlannerBuilder builder;
    {
      Registry& r = registry();
      std::lock_guard<std::mutex> lock(r.mutex);
      for (const auto& e : r.entries) {
        if (e.first == name) builder = e.second;
      }
    }
    if (!builder) {
      throw std::invalid_argument("unknown planner '" + std::string(name) +
                                  "' (known: " + joinedNames() + ")");
    }
    return builder(map, settings);  // outside the lock: building may take a while
  }
  return std::make_unique<GridAStar>(map, std::move(options), std::string(name));
}

}  // namespace ofnav
