// rrt-star through the CLI: in `ofnav plan --planner all` with the same metrics and figure as
// the grid planners, deterministic per --seed, its options checked by name; and accepted by
// `ofnav eval` configurations. Without OMPL, the name is refused as unknown.
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "cli_test_support.hpp"

namespace {

constexpr const char* kOffice = " --start 1.5,1.5 --goal 28.5,18.5";

}  // namespace

#ifdef OFNAV_HAVE_OMPL

TEST_F(CliTest, PlanAllIncludesRrtStarWithMetricsAndFigure) {
  const fs::path png = dir_ / "fig1.png";
  const std::string base = "plan --map " + source("maps/office.yaml") + kOffice;
  const auto r = run(base + " --planner all --json --png " + png.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["planners"].size(), 6u);
  const auto& rrt = j["planners"][5];
  EXPECT_EQ(rrt["planner"], "rrt-star");
  EXPECT_EQ(rrt["status"], "Success");
  EXPECT_EQ(rrt["waypoints"].front(), (std::vector<double>{1.5, 1.5}));
  EXPECT_EQ(rrt["waypoints"].back(), (std::vector<double>{28.5, 18.5}));
  EXPECT_GT(rrt["metrics"]["min_clearance_m"].get<double>(), 0.1);  // the robot radius is 0.12
  EXPECT_EQ(rrt["metrics"]["expansions"], 1500);                    // the iteration budget
  EXPECT_GT(fs::file_size(png), 10000u);
  // The text table lists it too.
  const auto text = run(base + " --planner all");
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_THAT(text.out, HasSubstr("rrt-star"));
  // The same seed gives the same path; --seed changes it. (Seeds 1 and 2 find the office's
  // doors within the default 1500 iterations; seed 3 does not:
  // docs/experiments/planner_studies.md.)
  const auto once = run(base + " --planner rrt-star --json --seed 1");
  const auto again = run(base + " --planner rrt-star --json --seed 1");
  const auto other = run(base + " --planner rrt-star --json --seed 2");
  ASSERT_EQ(once.code, 0) << once.err;
  const auto wp = [](const std::string& out) {
    return nlohmann::json::parse(out)["planners"][0]["waypoints"];
  };
  EXPECT_EQ(wp(once.out), wp(again.out));
  EXPECT_NE(wp(once.out), wp(other.out));
}

TEST_F(CliTest, RrtStarOptionsAreCheckedByName) {
  const std::string base =
      "plan --map " + source("maps/office.yaml") + kOffice + " --planner rrt-star";
  for (const auto& [args, named] : std::vector<std::pair<std::string, std::string>>{
           {" --rrt-iterations 0", "rrt-star.iterations = 0"},
           {" --rrt-max-time-s nan", "--rrt-max-time-s"},
           {" --rrt-range -2", "--rrt-range"},
           {" --seed -1", "--seed"}}) {
    const auto r = run(base + args);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_THAT(r.err, HasSubstr(named)) << args;
  }
  // An iteration budget too small to reach the goal: a valid request that failed (exit 1).
  const auto r = run(base + " --rrt-iterations 1 --json");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["planners"][0]["status"], "IterationLimit");
}

TEST_F(CliTest, EvalAcceptsRrtStarConfigurations) {
  const fs::path out = dir_ / "e";
  const auto r =
      run("eval --scenario " + source("scenarios/small_traffic.yaml") +
          " --runs 2 --seed 3 --configs improved-astar+ofmpc,rrt-star+ofmpc --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("| Metric | Improved A*-OFMPC | RRT*-OFMPC |"));
  const auto j = nlohmann::json::parse(readFile(out / "summary.json"));
  ASSERT_EQ(j["configs"].size(), 2u);
  EXPECT_EQ(j["configs"][1]["planner"], "rrt-star");
  const std::string runs = readFile(out / "runs.csv");
  EXPECT_THAT(runs, HasSubstr(",rrt-star+ofmpc,rrt-star,ofmpc,"));
}

#else

TEST_F(CliTest, RrtStarIsUnknownWithoutOmpl) {
  const auto r = run("plan --map " + source("maps/office.yaml") + kOffice + " --planner rrt-star");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("rrt-star"));
}

#endif
