// `ofnav compare` end to end: the outputs and their schema (the same per scenario as
// `ofnav eval`'s), scenario names under --root, the default configurations, and bad input
// (exit 2, a message naming the value, no output folder).
#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "cli_test_support.hpp"
#include "ofnav/control/controller_factory.hpp"

namespace {

constexpr const char* kConfigs = "improved-astar+ofmpc,improved-astar+rpp,astar+ofmpc";

bool isPng(const fs::path& p) {
  return readFile(p).rfind("\x89PNG\r\n\x1a\n", 0) == 0;
}

}  // namespace

TEST_F(CliTest, CompareWritesATableSummaryAndFigurePerScenario) {
  const fs::path out = dir_ / "cmp";
  const auto r = run("compare --root " + source("") + " --scenarios small_traffic," +
                     source("scenarios/s1.yaml") + " --runs 2 --seed 3 --configs " + kConfigs +
                     " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* name : {"Improved A*-OFMPC", "Improved A*-RPP", "A*-OFMPC"}) {
    EXPECT_THAT(r.out, HasSubstr(name));
  }
  const auto summary = nlohmann::json::parse(readFile(out / "summary.json"));
  EXPECT_EQ(summary["runs"], 2);
  EXPECT_EQ(summary["seed"], 3);
  EXPECT_EQ(summary["configs"],
            nlohmann::json({"improved-astar+ofmpc", "improved-astar+rpp", "astar+ofmpc"}));
  EXPECT_THAT(summary["command"].get<std::string>(), HasSubstr("compare --root"));
  ASSERT_EQ(summary["scenarios"].size(), 2u);
  const std::vector<std::string> names = {"small_traffic", "s1"};
  for (std::size_t i = 0; i < names.size(); ++i) {
    const fs::path dir = out / names[i];
    const auto& s = summary["scenarios"][i];
    // The same object `ofnav eval` writes, also beside the scenario's table.
    EXPECT_EQ(s, nlohmann::json::parse(readFile(dir / "summary.json")));
    EXPECT_EQ(s["scenario"], names[i]);
    EXPECT_EQ(s["runs"], 2);
    EXPECT_EQ(s["seed"], 3);
    ASSERT_EQ(s["configs"].size(), 3u);
    EXPECT_EQ(s["configs"][1]["name"], "improved-astar+rpp");
    EXPECT_EQ(s["configs"][2]["planner"], "astar");
    EXPECT_TRUE(s["configs"][0].contains("step_time_us_p99"));
    EXPECT_TRUE(s["paired"].contains("runs"));
    const std::string table = readFile(dir / "table.md");
    EXPECT_THAT(table, HasSubstr("| Metric | Improved A*-OFMPC | Improved A*-RPP | A*-OFMPC |"));
    EXPECT_THAT(r.out, HasSubstr(table));
    const std::string runs = readFile(dir / "runs.csv");
    EXPECT_EQ(std::count(runs.begin(), runs.end(), '\n'), 7);  // header + 2 runs x 3 configs
    EXPECT_TRUE(fs::exists(dir / "timings.csv"));
    EXPECT_TRUE(isPng(dir / "paths.png"));
    // The figure's episode as a replay page, every configuration in it.
    const std::string replay = readFile(dir / "replay.html");
    EXPECT_THAT(replay, HasSubstr("\"name\":\"improved-astar+rpp\""));
    EXPECT_THAT(replay, HasSubstr("\"name\":\"astar+ofmpc\""));
  }
  const std::string report = readFile(out / "COMPARE.md");
  EXPECT_THAT(report, HasSubstr("## small_traffic"));
  EXPECT_THAT(report, HasSubstr("## s1"));
  EXPECT_THAT(report, HasSubstr("- command: `ofnav compare --root"));
  EXPECT_THAT(report, HasSubstr("![small_traffic: run "));
  EXPECT_THAT(report, HasSubstr("- ofnav commit: "));

  // Identical episodes: the runs `ofnav eval` makes with the same seed and configurations.
  const auto e =
      run("eval --scenario " + source("scenarios/small_traffic.yaml") +
          " --runs 2 --seed 3 --configs " + kConfigs + " --out " + (dir_ / "eval").string());
  ASSERT_EQ(e.code, 0) << e.err;
  EXPECT_EQ(readFile(dir_ / "eval" / "runs.csv"), readFile(out / "small_traffic" / "runs.csv"));
}

TEST_F(CliTest, CompareDefaultsToImprovedAStarWithEveryControllerThenAStarOfmpc) {
  const auto r = run("compare --list-configs");
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream lines(r.out);
  std::vector<std::string> names;
  for (std::string line; std::getline(lines, line);)
    names.push_back(line.substr(0, line.find('\t')));
  ASSERT_EQ(names.size(), ofnav::controllerNames().size() + 1) << r.out;
  for (std::size_t i = 0; i < ofnav::controllerNames().size(); ++i) {
    EXPECT_EQ(names[i], "improved-astar+" + ofnav::controllerNames()[i]);
  }
  EXPECT_EQ(names.back(), "astar+ofmpc");
  EXPECT_THAT(r.out, HasSubstr("improved-astar+ofmpc\tImproved A*-OFMPC\n"));
  // --help states the same default.
  const auto help = run("compare --help");
  EXPECT_THAT(help.out, HasSubstr("improved-astar+ofmpc,improved-astar+neural-ofmpc"));
}

TEST_F(CliTest, CompareRejectsBadInputWithExitTwoAndNoOutput) {
  const fs::path out = dir_ / "never";
  const std::string base = "compare --root " + source("") + " --out " + out.string();
  struct Case {
    std::string args, message;
  };
  const std::vector<Case> cases = {
      {" --scenarios s1,s9 --configs improved-astar+rpp", "unknown scenario 's9'"},
      {" --scenarios " + (dir_ / "nope.yaml").string(),
       "no scenario file '" + (dir_ / "nope.yaml").string() + "'"},
      {" --scenarios s1, --configs improved-astar+rpp", "empty scenario name"},
      {" --scenarios s1,s1 --configs improved-astar+rpp", "both named 's1'"},
      {" --scenarios s1 --configs improved-astar+teb", "unknown controller 'teb'"},
      {" --scenarios s1 --configs improved-astar+rpp --runs 0",
       "--runs: expected at least 1 run, got 0"},
      {" --scenarios s1 --configs improved-astar+neural-ofmpc --model " +
           (dir_ / "missing.ofnn").string(),
       "missing.ofnn"},
  };
  for (const Case& c : cases) {
    const auto r = run(base + c.args);
    EXPECT_EQ(r.code, 2) << c.args;
    EXPECT_THAT(r.err, HasSubstr(c.message)) << c.args;
    EXPECT_FALSE(fs::exists(out)) << c.args << ": bad input must leave no output";
  }
  // The unknown-scenario message lists the known ones.
  EXPECT_THAT(run(base + " --scenarios s9").err,
              HasSubstr("s1, s1_reflect, s1_yield, s1_yield_recovery, s2, "));
  const auto no_out = run("compare --root " + source("") + " --scenarios s1 --runs 1");
  EXPECT_EQ(no_out.code, 2);
  EXPECT_THAT(no_out.err, HasSubstr("--out"));
}

TEST_F(CliTest, CompareReportsEachScenarioOfAFolderAndPoolsThemWithTheBarnScore) {
  // Two BARN-style worlds in a folder of their own (a set), and s1 on its own beside it.
  const fs::path set = dir_ / "worlds";
  fs::create_directories(set);
  for (const char* n : {"03", "07"}) {
    std::ofstream(set / (std::string("w") + n + ".yaml"))
        << "base: " << source("scenarios/barn/world_" + std::string(n) + ".yaml")
        << "\nname: w" << n << "\n";
  }
  { std::ofstream(set / "notes.txt") << "not a scenario"; }
  std::string folder = set.string().substr(1);  // DIR/sets/<the path without '/'s>
  std::replace(folder.begin(), folder.end(), '/', '_');
  const fs::path out = dir_ / "cmp";
  const auto r = run("compare --root " + source("") + " --scenarios " + set.string() +
                     ",small_traffic --runs 1 --barn-score --configs "
                     "improved-astar+ofnav-mpc,improved-astar+rpp --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto summary = nlohmann::json::parse(readFile(out / "summary.json"));
  ASSERT_EQ(summary["scenarios"].size(), 3u);  // w03, w07 (sorted), small_traffic
  EXPECT_EQ(summary["scenarios"][0]["scenario"], "w03");
  EXPECT_EQ(summary["scenarios"][1]["scenario"], "w07");
  ASSERT_EQ(summary["sets"].size(), 1u);
  const auto& pooled = summary["sets"][0];
  EXPECT_EQ(pooled, [&] {
    auto j = nlohmann::json::parse(readFile(out / "sets" / folder / "summary.json"));
    j["folder"] = set.string();
    return j;
  }());
  EXPECT_EQ(pooled["runs"], 2);
  for (std::size_t c = 0; c < 2; ++c) {
    // The pooled score is the mean of the two worlds' (one run each), and successes add up.
    const auto& w03 = summary["scenarios"][0]["configs"][c];
    const auto& w07 = summary["scenarios"][1]["configs"][c];
    EXPECT_NEAR(pooled["configs"][c]["mean_barn_score"].get<double>(),
                (w03["mean_barn_score"].get<double>() + w07["mean_barn_score"].get<double>()) / 2,
                1e-12);
    EXPECT_EQ(pooled["configs"][c]["successes"].get<int>(),
              w03["successes"].get<int>() + w07["successes"].get<int>());
    EXPECT_GE(w03["mean_barn_score"].get<double>(), 0.0);
    EXPECT_LE(w03["mean_barn_score"].get<double>(), 0.5);
  }
  const std::string runs = readFile(out / "w03" / "runs.csv");
  EXPECT_THAT(runs, HasSubstr(",optimal_time_s,barn_score\n"));
  const std::string table = readFile(out / "sets" / folder / "table.md");
  EXPECT_THAT(table, HasSubstr("(2 scenarios pooled)`, 2 runs"));
  EXPECT_THAT(table, HasSubstr("| BARN score⁸ |"));
  EXPECT_THAT(r.out, HasSubstr(table));
  const std::string report = readFile(out / "COMPARE.md");
  EXPECT_THAT(report, HasSubstr(": 2 scenarios pooled ("));
  EXPECT_LT(report.find("scenarios pooled"), report.find("## w03"));  // the set leads

  // A folder without scenarios is bad input, and nothing is written.
  fs::create_directories(dir_ / "empty");
  const auto e = run("compare --root " + source("") + " --scenarios " + (dir_ / "empty").string() +
                     " --runs 1 --configs improved-astar+rpp --out " + (dir_ / "never").string());
  EXPECT_EQ(e.code, 2);
  EXPECT_THAT(e.err, HasSubstr("folder '" + (dir_ / "empty").string() + "' holds no .yaml"));
  EXPECT_FALSE(fs::exists(dir_ / "never"));
}

TEST_F(CliTest, CompareRefusesTheOracleOnTrafficThatReactsToTheRobot) {
  // Its future would depend on the robot: bad input, named, and nothing written.
  const fs::path out = dir_ / "cmp";
  const auto r = run("compare --root " + source("") + " --scenarios s1,s1_yield --runs 1 " +
                     "--configs improved-astar+oracle --out " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("scenario 's1_yield': obstacle group"));
  EXPECT_THAT(r.err, HasSubstr("reacts to the robot (reaction: yield)"));
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(CliTest, ParamsTablesInTheDocsAreTheCommandsOutput) {
  // The reference tables are generated (scripts/update-param-docs.sh); a table changed in a
  // struct's describe() without regenerating them fails here.
  for (const auto& [args, doc] : std::vector<std::pair<std::string, std::string>>{
           {"params", "docs/controllers.md"},
           {"params --tables scenario", "docs/scenarios.md"},
           {"params --tables training", "docs/file_formats.md"}}) {
    const auto r = run(args);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_THAT(readFile(source(doc)), HasSubstr(r.out))
        << doc << " is not `ofnav " << args << "`'s output: run scripts/update-param-docs.sh";
  }
}

TEST_F(CliTest, ParamsBlocksOfScenarioAndTrainingFiles) {
  const auto robot = run("params --block robot");
  ASSERT_EQ(robot.code, 0) << robot.err;
  // Key, unit, range, default (ScenarioSpec{}.robot_radius_m = 0.12, paper §VIII), doc.
  EXPECT_THAT(robot.out, HasSubstr("| `robot.radius_m` | m | [0.001, 100] | 0.12 | "));
  EXPECT_THAT(robot.out, ::testing::Not(HasSubstr("map.generator")));
  const auto expert = run("params --block expert");
  ASSERT_EQ(expert.code, 0) << expert.err;
  EXPECT_THAT(expert.out, HasSubstr("| `expert.alphas` |  | non-empty list, each in [0, 2] | "
                                    "[0, 0.25, 0.5, 0.75, 1, 1.25, 1.5, 1.75, 2] |"));
  // A '|' inside a doc is escaped, so the row keeps its five cells.
  const auto weights = run("params --block weights");
  EXPECT_THAT(weights.out, HasSubstr("\\|beta - 1\\|"));
  // An obstacle group's rows follow its model: one row per distinct (range, default), with
  // the models it applies to (a recording replays every track by default).
  const auto groups = run("params --block obstacles");
  ASSERT_EQ(groups.code, 0) << groups.err;
  EXPECT_THAT(groups.out, HasSubstr("| `obstacles[i].count` | linear, random_walk, waypoints |  | "
                                    "[1, 10000] | 1 | "));
  EXPECT_THAT(groups.out, HasSubstr("| `obstacles[i].count` | recorded |  | [0, 10000] | 0 | "));
  EXPECT_THAT(groups.out, HasSubstr("| `obstacles[i].radius_m` | all | m | [0.01, 10] | 0.25 | "));
  EXPECT_THAT(groups.out, HasSubstr("| `obstacles[i].crossing_spread_deg` | linear | deg | "
                                    "[0, 180] | 30.0001 | "));
  const auto planner = run("params --block planner");
  EXPECT_THAT(planner.out, HasSubstr("| `planner.max_time_s` | s | [1e-06, inf] | 10 | "));
  EXPECT_THAT(planner.out, HasSubstr("| `planner.sdm.*` |  | a block of keys | — | "));
  const auto bad = run("params --tables nope");
  EXPECT_EQ(bad.code, 2);
  EXPECT_TRUE(bad.out.empty());
}

TEST_F(CliTest, ParamsPrintsEveryControllersTableAndAScenarioAcceptsItsKeys) {
  const auto r = run("params");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* name : {"ofmpc", "neural-ofmpc", "dwa", "rpp", "mppi"}) {
    EXPECT_THAT(r.out, HasSubstr(std::string("### `") + name + "`"));
  }
  // A row: key, unit, range, default (OfmpcParams{}.safe_margin_m), doc.
  EXPECT_THAT(r.out, HasSubstr("| `controller.ofmpc.safe_margin_m` | m | [0, 10] | 0.2 | "
                               "delta of eq. (4)"));
  EXPECT_THAT(r.out, HasSubstr("| `controller.mppi.obstacles.critical_weight` |"));
  const auto one = run("params --controller dwa");
  ASSERT_EQ(one.code, 0) << one.err;
  EXPECT_THAT(one.out, HasSubstr("controller.dwa.w_path"));
  EXPECT_THAT(one.out, ::testing::Not(HasSubstr("controller.rpp.")));
  EXPECT_EQ(run("params --controller nope").code, 2);
  // A printed key, written in a scenario file, is read (and a wrong value is refused there).
  const fs::path scenario = dir_ / "s.yaml";
  const auto write = [&](const std::string& block) {
    std::ofstream(scenario) << readFile(source("scenarios/small_traffic.yaml")) << block;
  };
  write("controller:\n  dwa:\n    w_path: 0.25\n");
  const auto good =
      run("run --scenario " + scenario.string() + " --seed 1 --config " + "improved-astar+dwa");
  EXPECT_NE(good.code, 2) << good.err;
  write("controller:\n  dwa:\n    w_path: -1\n");
  const auto bad =
      run("run --scenario " + scenario.string() + " --seed 1 --config " + "improved-astar+dwa");
  EXPECT_EQ(bad.code, 2);
  EXPECT_THAT(bad.err, HasSubstr("field 'controller.dwa.w_path'"));
}
