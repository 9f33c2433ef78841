// The planner factory's registry (planner_factory.hpp): how an adapter adds a planner core
// cannot build itself (rrt-star, tests/ompl), checked here with core alone.
#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "ofnav/planning/planner_factory.hpp"
#include "ofnav/planning/theta_star.hpp"

namespace ofnav {
namespace {

/// Theta* under another name: other tests of this program loop over plannerNames(), and this
/// one plans like a built-in planner there.
class RenamedThetaStar final : public GlobalPlanner {
 public:
  RenamedThetaStar(const PlanningMap& map, std::string name)
      : inner_(map), name_(std::move(name)) {}
  std::string_view name() const override { return name_; }
  PlanResult plan(const PlanRequest& request) override { return inner_.plan(request); }

 private:
  ThetaStar inner_;
  std::string name_;
};

PlannerBuilder renamed(const std::string& name) {
  return [name](const PlanningMap& map, const PlannerSettings&) {
    return std::make_unique<RenamedThetaStar>(map, name);
  };
}

TEST(PlannerRegistry, RegisteredPlannersAreListedAndBuilt) {
  const std::vector<std::string> before = plannerNames();
  EXPECT_EQ(std::vector<std::string>(before.begin(), before.begin() + 4),
            (std::vector<std::string>{"astar", "sdm-astar", "improved-astar", "theta-star"}));
  // Registration from two threads at once (the registry is locked).
  std::thread t1([] { registerPlanner("test-theta-a", renamed("test-theta-a")); });
  std::thread t2([] { registerPlanner("test-theta-b", renamed("test-theta-b")); });
  t1.join();
  t2.join();
  const std::vector<std::string> after = plannerNames();
  ASSERT_EQ(after.size(), before.size() + 2);
  EXPECT_EQ(std::vector<std::string>(after.begin(), after.begin() + before.size()), before);
  for (const char* name : {"test-theta-a", "test-theta-b"}) {
    EXPECT_EQ(std::count(after.begin(), after.end(), name), 1) << name;
    const PlanningMap map{OccupancyGrid(20, 10, 0.2)};
    auto planner = makePlanner(name, map);
    EXPECT_EQ(planner->name(), name);
    EXPECT_TRUE(planner->plan({{0.5, 0.5}, {3.5, 1.5}, {}}).ok());
  }
  // The unknown-planner message lists the registered names too.
  try {
    makePlanner("dijkstra", PlanningMap{OccupancyGrid(4, 4, 0.2)});
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("theta-star, "), std::string::npos) << what;
    EXPECT_NE(what.find("test-theta-a"), std::string::npos) << what;
  }
}

TEST(PlannerRegistry, RefusesNamesThatCollideOrBreakTheSyntax) {
  const auto message = [](const std::string& name, PlannerBuilder builder) {
    try {
      registerPlanner(name, std::move(builder));
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message("astar", renamed("astar")),
            "registerPlanner: name 'astar' is a built-in planner");
  EXPECT_EQ(message("all", renamed("all")),
            "registerPlanner: name 'all' is not allowed (empty, 'all', or containing '+' or ',')");
  EXPECT_NE(message("", renamed("")).find("is not allowed"), std::string::npos);
  EXPECT_NE(message("a+b", renamed("a+b")).find("is not allowed"), std::string::npos);
  EXPECT_NE(message("a,b", renamed("a,b")).find("is not allowed"), std::string::npos);
  EXPECT_EQ(message("test-empty", PlannerBuilder{}),
            "registerPlanner: name 'test-empty': the builder is empty");
  ASSERT_EQ(message("test-twice", renamed("test-twice")), "accepted");
  EXPECT_EQ(message("test-twice", renamed("test-twice")),
            "registerPlanner: name 'test-twice' is already registered");
}

}  // namespace
}  // namespace ofnav
