// End-to-end tests of the ofnav command-line tool: exit codes, outputs, and that bad input is
// reported with the file/option and value and leaves no output behind.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli_test_support.hpp"
#include "ofnav/io/ros_map.hpp"

TEST_F(CliTest, HelpListsCommandsAndUnits) {
  const auto top = run("--help");
  EXPECT_EQ(top.code, 0);
  EXPECT_THAT(top.out, HasSubstr("map"));
  EXPECT_THAT(top.out, HasSubstr("plan"));
  const auto plan = run("plan --help");
  EXPECT_EQ(plan.code, 0);
  EXPECT_THAT(plan.out, HasSubstr("--robot-radius"));
  EXPECT_THAT(plan.out, HasSubstr("[m]"));
  EXPECT_THAT(plan.out, HasSubstr("[s]"));
  const auto gen = run("map generate --help");
  EXPECT_EQ(gen.code, 0);
  EXPECT_THAT(gen.out, HasSubstr("--width-m"));
  EXPECT_THAT(gen.out, HasSubstr("[m/cell]"));
  EXPECT_EQ(run("map info --help").code, 0);
}

TEST_F(CliTest, UnknownCommandOrOptionIsBadInput) {
  EXPECT_EQ(run("frobnicate").code, 2);
  EXPECT_EQ(run("plan --map x.yaml --bogus 3").code, 2);
  EXPECT_EQ(run("").code, 2);  // a subcommand is required
}

TEST_F(CliTest, AFailedWriteToStandardOutputIsAnError) {
  // /dev/full accepts the open and fails every write with ENOSPC.
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full on this system";
  const std::string cmd = std::string(OFNAV_CLI) + " map info '" + source("maps/office.yaml") +
                          "' > /dev/full 2> '" + (dir_ / "err.txt").string() + "'";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_THAT(readFile(dir_ / "err.txt"),
              HasSubstr("writing to standard output failed: No space left on device"));
  // The same command to a file succeeds.
  EXPECT_EQ(run("map info '" + source("maps/office.yaml") + "'").code, 0);
}

TEST_F(CliTest, PlanBoundsTheSdmWindowAndTheDenseSpacing) {
  // 5e8 m once overflowed the SDM window's int half-width (a segfault); 1e-300 m the densifier's
  // point count (exit 0 with wrong metrics). Both are now outside the flags' ranges, the ranges
  // scenario files use.
  const std::string plan =
      "plan --map '" + source("maps/office.yaml") + "' --start 1.5,1.5 --goal 28.5,18.5 ";
  RunResult r = run(plan + "--sdm-distance 5e8");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("--sdm-distance: Value 5e8 not in range"));
  r = run(plan + "--dense-spacing 1e-300");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("--dense-spacing: Value 1e-300 not in range"));
  r = run(plan + "--sdm-distance nan");
  EXPECT_EQ(r.code, 2);
}

TEST_F(CliTest, BadOutputNamesAreRefusedBeforeAnyWork) {
  // A 300-character --commit (the model file holds 256) used to be refused after the whole
  // training, leaving an empty --out folder; --png and --trace on one path kept only the PNG.
  RunResult r = run("train --config '" + source("configs/train.yaml") +
                    "' --episodes 1 --quiet "
                    "--commit " +
                    std::string(300, 'a') + " --out '" + (dir_ / "t").string() + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("--commit: at most 256 characters, got 300"));
  EXPECT_FALSE(fs::exists(dir_ / "t"));
  const std::string episode = "run --scenario '" + source("scenarios/s1.yaml") + "' --seed 1 ";
  r = run(episode + "--png '" + (dir_ / "x").string() + "' --trace '" + (dir_ / "x").string() +
          "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("--png: expected a path ending in .png"));
  r = run(episode + "--png '" + (dir_ / "x.png").string() + "' --trace '" +
          (dir_ / "." / "x.png").string() + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("--png and --trace name the same file"));
  EXPECT_EQ(fileCount(), 0u);
}

TEST_F(CliTest, UnsignedFlagsRejectOverflowAndEmptyValues) {
  // CLI11 alone clamps 10^23 to 2^64 - 1 and reads '' as 0, so both ran as some other seed.
  const std::string episode = "run --scenario '" + source("scenarios/s1.yaml") + "' --seed ";
  RunResult r = run(episode + "99999999999999999999999");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("--seed: expected a non-negative decimal integer up to "
                               "18446744073709551615 (no leading zeros), got "
                               "'99999999999999999999999'"));
  r = run(episode + "''");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("got ''"));
  // CLI11 reads 010 as octal 8.
  r = run(episode + "010");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("(no leading zeros), got '010'"));
  EXPECT_EQ(run(episode + "0 --json").code, 0);
  r = run("eval --scenario '" + source("scenarios/s1.yaml") + "' --runs 2000000");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("--runs: Value 2000000 not in range 0 to 1000000"));
}

TEST_F(CliTest, GenerateIsDeterministicPerSeed) {
  for (const char* kind : {"random", "rooms", "maze", "corridors"}) {
    const std::string base =
        "map generate --kind " + std::string(kind) + " --width-m 12 --height-m 8 --resolution 0.2 ";
    ASSERT_EQ(run(base + "--seed 5 --out " + (dir_ / "a.yaml").string()).code, 0) << kind;
    ASSERT_EQ(run(base + "--seed 5 --out " + (dir_ / "b.yaml").string()).code, 0) << kind;
    ASSERT_EQ(run(base + "--seed 6 --out " + (dir_ / "c.yaml").string()).code, 0) << kind;
    EXPECT_EQ(readFile(dir_ / "a.pgm"), readFile(dir_ / "b.pgm")) << kind;
    EXPECT_NE(readFile(dir_ / "a.pgm"), readFile(dir_ / "c.pgm")) << kind;
    // 12 m x 8 m at 0.2 m/cell = 60 x 40 cells.
    const auto info = run("map info --json " + (dir_ / "a.yaml").string());
    ASSERT_EQ(info.code, 0) << info.err;
    const auto j = nlohmann::json::parse(info.out);
    EXPECT_EQ(j["width"], 60);
    EXPECT_EQ(j["height"], 40);
    EXPECT_DOUBLE_EQ(j["resolution"].get<double>(), 0.2);
    EXPECT_EQ(j["free"].get<int>() + j["occupied"].get<int>() + j["unknown"].get<int>(), 2400);
  }
}

TEST_F(CliTest, GenerateRejectsBadValuesWithoutWriting) {
  const std::string out = (dir_ / "m.yaml").string();
  auto r = run("map generate --kind random --density 1.5 --out " + out);
  EXPECT_EQ(r.code, 2);
  // The flag, not the options struct's field name.
  EXPECT_THAT(r.err, HasSubstr("--density: 1.5 is outside the allowed range [0, 0.9]"));
  r = run("map generate --width-m 30 --obstacle-min-m 2 --obstacle-max-m 1 --out " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("--obstacle-max-m: 1 is outside the allowed range [2, 10000]"));
  r = run("map generate --width-m 100000 --height-m 100000 --out " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("= 250000000000 cells exceeds the limit of 33554432 cells"));
  r = run("map generate --kind spiral --out " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("spiral"));
  r = run("map generate --resolution abc --out " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("abc"));
  r = run("map generate --out " + (dir_ / "m.png").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr(".yaml"));
  r = run("map generate --out " + (dir_ / "missing" / "m.yaml").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("missing"));
  EXPECT_EQ(fileCount(), 0u);
}

TEST_F(CliTest, GenerateBarnPrintsItsTaskAndFailsWithOneWhenNoWorldHasAPath) {
  // At 0.05 m/cell (barn's default) the 4.5 x 12 m world is 90 x 240 cells.
  const std::string out = (dir_ / "b.yaml").string();
  auto r = run("map generate --kind barn --seed 3 --fill-fraction 0.25 --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("90 x 240 cells at 0.05 m/cell"));
  EXPECT_THAT(r.out, HasSubstr("barn task: start [2.25, 1, 90] (facing +y), goal [2.25, 11]"));
  fs::remove(dir_ / "b.yaml");
  fs::remove(dir_ / "b.pgm");
  // A field too dense for a 0.25 m robot's path: a valid request that did not succeed.
  r = run("map generate --kind barn --fill-fraction 0.6 --max-attempts 10 --out " + out);
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.err, HasSubstr("no field with a start-goal path"));
  r = run("map generate --kind barn --resolution 0.1 --out " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("--resolution: 0.1 is outside the allowed range"));
  r = run("map generate --kind barn --field-cells 2 --out " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("--field-cells: 2 is outside the allowed range [3, 200]"));
  EXPECT_EQ(fileCount(), 0u);
}

TEST_F(CliTest, InfoCellsPrintsTopRowFirst) {
  // 3 x 2 map: bottom row (row 0) is "#..", top row (row 1) is ".?#".
  ofnav::OccupancyGrid g(3, 2, 0.5, ofnav::Pose2{1.0, -2.0, 0.0});
  g.set({0, 0}, ofnav::CellState::Occupied);
  g.set({1, 1}, ofnav::CellState::Unknown);
  g.set({2, 1}, ofnav::CellState::Occupied);
  ofnav::io::saveRosMap(g, dir_ / "tiny.yaml");
  const auto r = run("map info --json --cells " + (dir_ / "tiny.yaml").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["rows"], (std::vector<std::string>{".?#", "#.."}));
  EXPECT_EQ(j["free"], 3);
  EXPECT_EQ(j["occupied"], 2);
  EXPECT_EQ(j["unknown"], 1);
  EXPECT_EQ(j["origin"], (std::vector<double>{1.0, -2.0, 0.0}));
  const auto text = run("map info --cells " + (dir_ / "tiny.yaml").string());
  EXPECT_EQ(text.code, 0);
  EXPECT_THAT(text.out, HasSubstr(".?#\n#..\n"));
  EXPECT_THAT(text.out, HasSubstr("3 free, 2 occupied, 1 unknown"));
}

TEST_F(CliTest, InfoOnMissingOrBrokenFileIsBadInput) {
  auto r = run("map info " + (dir_ / "nope.yaml").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("nope.yaml"));
  std::ofstream(dir_ / "bad.yaml") << "image: x.pgm\nresolution: -1\n";
  r = run("map info " + (dir_ / "bad.yaml").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("bad.yaml"));
  r = run("map info " + (dir_ / "map.txt").string());
  EXPECT_EQ(r.code, 2);
}

TEST_F(CliTest, PlanAllPlannersOnBundledMapWithFigure) {
  const fs::path png = dir_ / "fig1.png";
  const auto r =
      run("plan --map " + source("maps/office.yaml") +
          " --start 1.5,1.5 --goal 28.5,18.5 --planner all --json --png " + png.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
#ifdef OFNAV_HAVE_OMPL
  ASSERT_EQ(j["planners"].size(), 6u);
  EXPECT_EQ(j["planners"][5]["planner"], "rrt-star");
#else
  ASSERT_EQ(j["planners"].size(), 5u);
#endif
  EXPECT_EQ(j["planners"][0]["planner"], "astar");
  EXPECT_EQ(j["planners"][2]["planner"], "improved-astar");
  EXPECT_EQ(j["planners"][3]["planner"], "theta-star");
  EXPECT_EQ(j["planners"][4]["planner"], "jps");
  // jps finds astar's optimal length (perhaps by another path among the equally short ones).
  EXPECT_NEAR(j["planners"][4]["metrics"]["length_m"].get<double>(),
              j["planners"][0]["metrics"]["length_m"].get<double>(), 1e-9);
  for (const auto& p : j["planners"]) {
    EXPECT_EQ(p["status"], "Success");
    const auto& m = p["metrics"];
    for (const char* key :
         {"length_m", "waypoints", "turns", "total_heading_change_rad", "max_heading_change_rad",
          "min_clearance_m", "mean_clearance_m", "expansions", "planning_time_s"}) {
      EXPECT_TRUE(m.contains(key)) << key;
    }
    // Endpoints match the request exactly.
    EXPECT_EQ(p["waypoints"].front(), (std::vector<double>{1.5, 1.5}));
    EXPECT_EQ(p["waypoints"].back(), (std::vector<double>{28.5, 18.5}));
  }
  // Improved A* keeps far fewer waypoints than A*, and is no longer than the A* grid path.
  EXPECT_LT(j["planners"][2]["metrics"]["waypoints"].get<int>(),
            j["planners"][0]["metrics"]["waypoints"].get<int>() / 5);
  EXPECT_LE(j["planners"][2]["metrics"]["length_m"].get<double>(),
            j["planners"][0]["metrics"]["length_m"].get<double>() + 1e-9);
  EXPECT_GT(fs::file_size(png), 10000u);
}

TEST_F(CliTest, PlanWithLandmarksFindsAPathWithinTheWeightBound) {
  // --sdm-landmarks 8 on the bundled office map: a valid improved-astar path from the same
  // request, whose penalised cost is within w = 1.5 of the unweighted optimum (w = 1, exact for
  // both heuristics, so both runs print the same optimum); out of range it is bad input.
  const std::string plan = "plan --map " + source("maps/office.yaml") +
                           " --start 1.5,1.5 --goal 28.5,18.5 --planner improved-astar --json ";
  const auto cost = [&](const std::string& extra) {
    const auto r = run(plan + extra);
    EXPECT_EQ(r.code, 0) << extra << ": " << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["planners"][0]["status"], "Success") << extra;
    return j["planners"][0]["search_cost"].get<double>();
  };
  const double optimum = cost("--sdm-heuristic-weight 1");
  EXPECT_NEAR(cost("--sdm-heuristic-weight 1 --sdm-landmarks 8"), optimum, 1e-6 * optimum);
  const double weighted = cost("--sdm-landmarks 8");
  EXPECT_GE(weighted, optimum - 1e-9);
  EXPECT_LE(weighted, 1.5 * optimum + 1e-9);
  const auto bad = run(plan + "--sdm-landmarks 33");
  EXPECT_EQ(bad.code, 2);
  EXPECT_THAT(bad.err, HasSubstr("--sdm-landmarks"));
  EXPECT_EQ(fileCount(), 0u);
}

TEST_F(CliTest, PlanWithCellsAndText) {
  const auto r = run("plan --map " + source("maps/cluttered.yaml") +
                     " --start-cell 5,5 --goal-cell 140,90 --planner astar");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("astar"));
  EXPECT_THAT(r.out, HasSubstr("Success"));
  // Cell (5,5) at 0.2 m/cell has its centre at (1.1, 1.1).
  EXPECT_THAT(r.out, HasSubstr("start (1.1, 1.1)"));
}

TEST_F(CliTest, PlanBadEndpointsAreBadInputAndWriteNothing) {
  const std::string map = " --map " + source("maps/office.yaml");
  const std::string png = " --png " + (dir_ / "f.png").string();
  auto r = run("plan" + map + " --start 100,1 --goal 5,5" + png);
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("--start"));
  EXPECT_THAT(r.err, HasSubstr("(100, 1)"));
  EXPECT_THAT(r.err, HasSubstr("outside"));
  EXPECT_TRUE(r.out.empty()) << r.out;                              // nothing half-printed either
  r = run("plan" + map + " --start 1.5,1.5 --goal 0.1,0.1" + png);  // the border wall
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("--goal"));
  EXPECT_THAT(r.err, HasSubstr("obstacle"));
  r = run("plan" + map + " --start nan,1 --goal 5,5" + png);
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("nan,1"));
  r = run("plan" + map + " --start 1,2,3 --goal 5,5");
  EXPECT_EQ(r.code, 2);
  r = run("plan" + map + " --start 1.5,1.5");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("--goal"));
  r = run("plan" + map + " --start-cell 500,1 --goal-cell 5,5");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("--start-cell"));
  r = run("plan" + map + " --start 1.5,1.5 --goal 5,5 --png " + (dir_ / "no" / "f.png").string());
  EXPECT_EQ(r.code, 2);
  r = run("plan" + map + " --start 1.5,1.5 --goal 5,5 --max-time-s -1");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("--max-time-s"));
  EXPECT_EQ(fileCount(), 0u);
}

TEST_F(CliTest, PlanNoPathIsFailureNotBadInput) {
  // A wall splits the map into two halves.
  ofnav::OccupancyGrid g(20, 10, 0.2);
  for (int r = 0; r < 10; ++r) g.set({10, r}, ofnav::CellState::Occupied);
  ofnav::io::saveRosMap(g, dir_ / "split.yaml");
  const auto r = run("plan --map " + (dir_ / "split.yaml").string() +
                     " --start-cell 3,5 --goal-cell 16,5 --json --robot-radius 0");
  EXPECT_EQ(r.code, 1) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["planners"][0]["status"], "NoPath");
}

namespace {
// A 6 x 4 Moving AI map (y from the top):
//   y=0  ......
//   y=1  .@@@@.
//   y=2  .@....
//   y=3  ......
constexpr const char* kMap =
    "type octile\r\nheight 4\r\nwidth 6\r\nmap\r\n......\r\n.@@@@.\r\n.@....\r\n......";
}  // namespace

TEST_F(CliTest, BatchScenarioMatchesOptimalLengths) {
  std::ofstream(dir_ / "tiny.map", std::ios::binary) << kMap;
  // (0,0)->(5,0): straight along the top row, 5.
  // (2,2)->(5,3): 3 columns and 1 row: 2 + sqrt(2) = 3.41421356.
  // (0,3)->(2,2): (1,2) is blocked, so no diagonal from (1,3)->(2,2) corner cut past (1,2):
  //   (0,3)->(1,3)->(2,3)->(2,2) = 3; the diagonal (1,3)->(2,2) needs (1,2) free, it is not.
  std::ofstream(dir_ / "tiny.map.scen") << "version 1\n"
                                        << "0\ttiny.map\t6\t4\t0\t0\t5\t0\t5\n"
                                        << "0\ttiny.map\t6\t4\t2\t2\t5\t3\t3.41421356\n"
                                        << "0\ttiny.map\t6\t4\t0\t3\t2\t2\t3\n";
  const std::string args = "plan --planner astar --map " + (dir_ / "tiny.map").string() +
                           " --scen " + (dir_ / "tiny.map.scen").string();
  auto r = run(args + " --json");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["summary"]["count"], 3);
  EXPECT_EQ(j["summary"]["matched"], 3);
  for (const char* key : {"mean_time_s", "median_time_s", "expansions_per_s"}) {
    EXPECT_TRUE(j["summary"].contains(key)) << key;
  }
  ASSERT_EQ(j["queries"].size(), 3u);
  const auto& q = j["queries"][1];
  for (const char* key : {"index", "start", "goal", "optimal", "length", "expansions", "time_s"}) {
    EXPECT_TRUE(q.contains(key)) << key;
  }
  EXPECT_EQ(q["start"], (std::vector<int>{2, 2}));
  EXPECT_NEAR(q["length"].get<double>(), 2.0 + std::sqrt(2.0), 1e-9);
  // jps answers the same batch with the same optimal lengths.
  const std::string jps_args = "plan --planner jps --map " + (dir_ / "tiny.map").string() +
                               " --scen " + (dir_ / "tiny.map.scen").string() + " --json";
  const auto jr = run(jps_args);
  ASSERT_EQ(jr.code, 0) << jr.out << jr.err;
  const auto jj = nlohmann::json::parse(jr.out);
  EXPECT_EQ(jj["summary"]["matched"], 3);
  EXPECT_NEAR(jj["queries"][1]["length"].get<double>(), 2.0 + std::sqrt(2.0), 1e-9);
  // --limit runs only the first N lines.
  r = run(args + " --json --limit 2");
  ASSERT_EQ(r.code, 0);
  EXPECT_EQ(nlohmann::json::parse(r.out)["summary"]["count"], 2);
  // Text mode prints one summary.
  r = run(args);
  EXPECT_EQ(r.code, 0);
  EXPECT_THAT(r.out, HasSubstr("3 of 3"));
}

TEST_F(CliTest, BatchMismatchIsFailureAndBadScenarioIsBadInput) {
  std::ofstream(dir_ / "tiny.map", std::ios::binary) << kMap;
  std::ofstream(dir_ / "wrong.scen") << "version 1\n0\ttiny.map\t6\t4\t0\t0\t5\t0\t4.5\n";
  const std::string base = "plan --map " + (dir_ / "tiny.map").string() + " --scen ";
  auto r = run(base + (dir_ / "wrong.scen").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.out, HasSubstr("0 of 1"));
  std::ofstream(dir_ / "othermap.scen") << "version 1\n0\tother.map\t6\t4\t0\t0\t5\t0\t5\n";
  r = run(base + (dir_ / "othermap.scen").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("other.map"));
  EXPECT_THAT(r.err, HasSubstr("line 2"));
  std::ofstream(dir_ / "broken.scen") << "version 1\n0\ttiny.map\t6\t4\tx\t0\t5\t0\t5\n";
  r = run(base + (dir_ / "broken.scen").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("broken.scen"));
  EXPECT_THAT(r.err, HasSubstr("line 2"));
  std::ofstream(dir_ / "outside.scen") << "version 1\n0\ttiny.map\t6\t4\t9\t0\t5\t0\t5\n";
  r = run(base + (dir_ / "outside.scen").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("outside"));
}

TEST_F(CliTest, BatchLineOnAnObstacleIsBadInputNamingTheLineUnlessSkipped) {
  // On an obstacle is as much a mistake as off the map (which the .scen reader refuses): the
  // line does not fit the map. Lines 3 and 4 start and end on '@' cells of kMap.
  std::ofstream(dir_ / "tiny.map", std::ios::binary) << kMap;
  std::ofstream(dir_ / "unfit.scen") << "version 1\n"
                                     << "0\ttiny.map\t6\t4\t0\t0\t5\t0\t5\n"
                                     << "0\ttiny.map\t6\t4\t1\t1\t5\t0\t4.41421356\n"
                                     << "0\ttiny.map\t6\t4\t0\t0\t2\t1\t3\n";
  const std::string args = "plan --planner astar --robot-radius 0 --map " +
                           (dir_ / "tiny.map").string() + " --scen " +
                           (dir_ / "unfit.scen").string();
  auto r = run(args);
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("unfit.scen: line 3: start (1, 1) is on an obstacle or within the "
                               "robot radius 0 m of one (--skip-unfit-queries skips such lines)"));
  EXPECT_EQ(r.out, "");
  // Skipped on request, and counted: the one line that fits runs and matches.
  r = run(args + " --skip-unfit-queries --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["summary"]["count"], 1);
  EXPECT_EQ(j["summary"]["matched"], 1);
  EXPECT_EQ(j["summary"]["skipped"], 2);
  EXPECT_THAT(run(args + " --skip-unfit-queries").out,
              HasSubstr("1 of 1 queries matched the optimal length (planner astar); 2 lines "
                        "skipped: their start or goal does not fit the map"));
}

TEST_F(CliTest, BundledMapsAreReproducibleFromTheirDocumentedCommands) {
  // The commands of docs/maps.md, writing into the scratch folder instead of maps/.
  const std::vector<std::pair<std::string, std::string>> maps{
      {"office",
       "--kind rooms --width-m 30 --height-m 20 --room-min-m 4 --door-width-m 1.2 --seed 7"},
      {"cluttered",
       "--kind random --width-m 30 --height-m 20 --density 0.16 --obstacle-min-m 0.4 "
       "--obstacle-max-m 1.8 --seed 3"},
      {"warehouse",
       "--kind corridors --width-m 30 --height-m 20 --corridor-width-m 1.4 --block-m 2.6 --seed 5"},
      {"maze", "--kind maze --width-m 20 --height-m 20 --corridor-width-m 1.4 --seed 11"},
  };
  for (const auto& [name, args] : maps) {
    const auto r = run("map generate " + args + " --out " + (dir_ / (name + ".yaml")).string());
    ASSERT_EQ(r.code, 0) << name << ": " << r.err;
    EXPECT_EQ(readFile(dir_ / (name + ".pgm")), readFile(source("maps/" + name + ".pgm"))) << name;
    EXPECT_EQ(readFile(dir_ / (name + ".yaml")), readFile(source("maps/" + name + ".yaml")))
        << name;
  }
}

TEST_F(CliTest, NonFiniteAndNegativeOptionValuesAreRejectedByName) {
  const std::string plan =
      "plan --map " + source("maps/office.yaml") + " --start 1.5,1.5 --goal 5,5 ";
  for (const std::string bad :
       {"--robot-radius nan", "--sdm-distance inf", "--ktn-margin -1", "--dense-spacing 0",
        "--sdm-weight nan", "--max-time-s inf", "--max-expansions -1", "--limit -3"}) {
    const auto r = run(plan + bad);
    EXPECT_EQ(r.code, 2) << bad;
    EXPECT_THAT(r.err, HasSubstr(bad.substr(0, bad.find(' ')))) << bad;
    EXPECT_THAT(r.err, HasSubstr(bad.substr(bad.find(' ') + 1))) << bad;
  }
  const auto r = run("map generate --seed -1 --out " + (dir_ / "m.yaml").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("--seed"));
  EXPECT_EQ(fileCount(), 0u);
}

TEST_F(CliTest, BatchDefaultsToPlainAStar) {
  // The benchmark's optimal lengths are plain A*'s, so --scen without --planner checks astar;
  // naming a planner is still honoured.
  std::ofstream(dir_ / "tiny.map", std::ios::binary) << kMap;
  std::ofstream(dir_ / "tiny.map.scen") << "version 1\n0\ttiny.map\t6\t4\t0\t0\t5\t0\t5\n";
  const std::string args =
      "plan --map " + (dir_ / "tiny.map").string() + " --scen " + (dir_ / "tiny.map.scen").string();
  const auto r = run(args);
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("(planner astar)"));
  EXPECT_THAT(run(args + " --planner improved-astar").out, HasSubstr("(planner improved-astar)"));
}
