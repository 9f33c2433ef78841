// `ofnav run` and `ofnav eval` end to end: outputs, schemas, exit codes, thread-count
// determinism of runs.csv, and bad input (exit 2, a message naming the culprit, no output).
#include <fmt/core.h>

#include <cstdlib>
#include <nlohmann/json.hpp>

#include "cli_test_support.hpp"
#include "ofnav/common/hash.hpp"
#include "ofnav/io/model_file.hpp"

namespace {

void writeText(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

constexpr const char* kSmallScenario = R"(name: small
map:
  generator: {kind: random, width_m: 20, height_m: 12, seed: 4, density: 0.06}
start_goal: {mode: sampled, min_clearance_m: 0.5, min_distance_m: 12.0}
obstacles:
  - {name: walkers, model: random_walk, count: 2, radius_m: 0.25}
)";

}  // namespace

TEST_F(CliTest, RunPrintsMetricsAndWritesFigureAndTrace) {
  const fs::path png = dir_ / "fig2.png", trace = dir_ / "trace.json";
  const auto r = run("run --scenario " + source("scenarios/s1.yaml") +
                     " --seed 7 --config improved-astar+ofmpc --png " + png.string() + " --trace " +
                     trace.string());
  ASSERT_TRUE(r.code == 0 || r.code == 1) << r.err;
  EXPECT_THAT(r.out, HasSubstr("config improved-astar+ofmpc"));
  EXPECT_THAT(r.out, HasSubstr("outcome"));
  EXPECT_THAT(r.out, HasSubstr("tracking error"));
  EXPECT_EQ(readFile(png).substr(1, 3), "PNG");
  const auto j = nlohmann::json::parse(readFile(trace));
  EXPECT_EQ(j["config"], "improved-astar+ofmpc");
  EXPECT_EQ(j["run_seed"], 7);
  ASSERT_FALSE(j["steps"].empty());
  EXPECT_EQ(j["steps"].size(), j["metrics"]["steps"].get<std::size_t>());
  EXPECT_EQ(j["steps"][0]["obstacles"].size(), 3u);  // s1 has three walkers
  EXPECT_EQ(j["steps"][0]["status"], "Ok");
  EXPECT_TRUE(j["steps"][0]["diagnostics"].contains("d_min"));  // OFMPC's values of the step
  EXPECT_EQ(r.code == 0, j["metrics"]["outcome"] == "success");
}

TEST_F(CliTest, RunWritesASelfContainedReplayPage) {
  const fs::path html = dir_ / "replay.html";
  const auto r = run("run --scenario " + source("scenarios/s1.yaml") +
                     " --seed 7 --config improved-astar+ofnav-mpc --html " + html.string());
  ASSERT_TRUE(r.code == 0 || r.code == 1) << r.err;
  const std::string page = readFile(html);
  EXPECT_THAT(page, HasSubstr("<!DOCTYPE html>"));
  EXPECT_THAT(page, HasSubstr("\"name\":\"improved-astar+ofnav-mpc\""));
  EXPECT_THAT(page, ::testing::Not(HasSubstr("/*OFNAV_REPLAY_DATA*/")));  // the data is in
  // Self-contained: no script, style or image is fetched from anywhere.
  EXPECT_THAT(page, ::testing::Not(HasSubstr("src=\"http")));
  EXPECT_THAT(page, ::testing::Not(HasSubstr("href=\"http")));
}

TEST_F(CliTest, RunReportsTheRecoverysReplansInItsOutputTraceAndFigure) {
  // Run 46 of `ofnav compare --scenarios s2_yield_recovery --seed 1` (run seed
  // runSeed(1, 46)): Improved A*-RPP replans once on the way to the goal (runs.csv).
  const fs::path png = dir_ / "fig.png", trace = dir_ / "trace.json";
  const auto r = run("run --scenario " + source("scenarios/s2_yield_recovery.yaml") +
                     " --seed 15195654558269419693 --config improved-astar+rpp --png " +
                     png.string() + " --trace " + trace.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("replans           1  ("));
  const auto j = nlohmann::json::parse(readFile(trace));
  EXPECT_EQ(j["metrics"]["replans"], 1);
  ASSERT_EQ(j["replans"].size(), 1u);
  EXPECT_GT(j["replans"][0]["t"].get<double>(), 2.0);  // after standing blocked_after_s
  EXPECT_GE(j["replans"][0]["waypoints"].size(), 2u);
  EXPECT_EQ(readFile(png).substr(1, 3), "PNG");
  // Without the recovery (s2_yield) the same episode never replans, and says nothing of it.
  const auto plain = run("run --scenario " + source("scenarios/s2_yield.yaml") +
                         " --seed 15195654558269419693 --config improved-astar+rpp --json");
  EXPECT_EQ(nlohmann::json::parse(plain.out)["replans"], 0);
}

TEST_F(CliTest, RunPrintsTheControllersStepsByStatusAndItsCounters) {
  const std::string cmd = "run --scenario " + source("scenarios/s2.yaml") +
                          " --seed 7 --config improved-astar+ofnav-mpc";
  const auto r = run(cmd + " --json");
  ASSERT_LE(r.code, 1) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  int steps = 0;
  for (const auto& [status, n] : j["controller"]["steps"].items()) steps += n.get<int>();
  EXPECT_EQ(steps, j["steps"].get<int>());  // every step has one status
  const auto& c = j["controller"]["counters"];
  ASSERT_TRUE(c.contains("evasion_threats") && c.contains("evasion_escapes"));
  EXPECT_LE(c["evasion_escapes"].get<int>(), c["evasion_threats"].get<int>());  // only on threats
  EXPECT_TRUE(j.contains("collision_speed_mps"));
  EXPECT_THAT(run(cmd).out, HasSubstr("controller steps  Ok "));
}

TEST_F(CliTest, RunReproducesARowOfAnEvaluation) {
  const fs::path out = dir_ / "eval";
  const auto e = run("eval --scenario " + source("scenarios/s2.yaml") +
                     " --runs 3 --seed 11 --configs astar+ofmpc --out " + out.string());
  ASSERT_EQ(e.code, 0) << e.err;
  std::istringstream csv(readFile(out / "runs.csv"));
  std::string header, row;
  std::getline(csv, header);
  std::getline(csv, row);  // run 0
  std::vector<std::string> f;
  std::stringstream rs(row);
  for (std::string x; std::getline(rs, x, ',');) f.push_back(x);
  ASSERT_GE(f.size(), 8u);
  const auto r = run("run --scenario " + source("scenarios/s2.yaml") + " --seed " + f[1] +
                     " --config astar+ofmpc --json");
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["outcome"], f[5]);
  EXPECT_EQ(std::to_string(j["steps"].get<int>()), f[7]);
}

TEST_F(CliTest, EvalWritesTheFourOutputsWithTheDocumentedSchema) {
  const fs::path out = dir_ / "e";
  const auto r =
      run("eval --scenario " + source("scenarios/s1.yaml") +
          " --runs 6 --seed 3 --configs astar+ofmpc,improved-astar+ofmpc --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("| Metric | A*-OFMPC | Improved A*-OFMPC |"));
  EXPECT_EQ(readFile(out / "table.md"), r.out);
  const auto j = nlohmann::json::parse(readFile(out / "summary.json"));
  EXPECT_EQ(j["scenario"], "s1");
  EXPECT_EQ(j["runs"], 6);
  EXPECT_EQ(j["seed"], 3);
  ASSERT_EQ(j["configs"].size(), 2u);
  EXPECT_EQ(j["configs"][0]["planner"], "astar");
  EXPECT_EQ(j["configs"][1]["controller"], "ofmpc");
  const std::string runs = readFile(out / "runs.csv");
  EXPECT_EQ(std::count(runs.begin(), runs.end(), '\n'), 13);  // header + 6 runs x 2 configs
  const std::string timings = readFile(out / "timings.csv");
  EXPECT_EQ(std::count(timings.begin(), timings.end(), '\n'), 13);
  // Not a terminal: no progress bar on stderr, only the one-line wall-time note.
  EXPECT_THAT(r.err, ::testing::Not(HasSubstr("episodes]")));
  EXPECT_THAT(r.err, HasSubstr("12 episodes in"));
}

TEST_F(CliTest, EvalRunsCsvIsIdenticalForOneAndTwoThreads) {
  writeText(dir_ / "small.yaml", kSmallScenario);
  const std::string base = "eval --scenario " + (dir_ / "small.yaml").string() +
                           " --runs 8 --seed 9 --configs astar+ofmpc,improved-astar+ofmpc";
  ASSERT_EQ(run(base + " --threads 1 --out " + (dir_ / "t1").string()).code, 0);
  ASSERT_EQ(run(base + " --threads 2 --out " + (dir_ / "t2").string()).code, 0);
  const std::string a = readFile(dir_ / "t1" / "runs.csv"), b = readFile(dir_ / "t2" / "runs.csv");
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, b);
}

// --print-config prints a scenario the loader reads back: evaluating the printed file gives the
// same runs as the original (S2 with reacting obstacles and the recovery: base:, every section
// and most defaults), and it runs nothing and writes nothing.
TEST_F(CliTest, PrintConfigPrintsAScenarioThatRunsTheSame) {
  const std::string scenario = source("scenarios/s2_yield_recovery.yaml");
  const RunResult printed =
      run("eval --scenario " + scenario + " --print-config --out " + (dir_ / "never").string());
  ASSERT_EQ(printed.code, 0) << printed.err;
  EXPECT_FALSE(fs::exists(dir_ / "never"));
  EXPECT_THAT(printed.out, HasSubstr("recovery:\n  enabled: on\n"));
  EXPECT_THAT(printed.out, HasSubstr("  mppi:\n    batch_size: 1000\n"));
  writeText(dir_ / "printed.yaml", printed.out);
  const std::string tail = " --runs 4 --seed 3 --configs improved-astar+ofmpc,improved-astar+dwa";
  ASSERT_EQ(run("eval --scenario " + scenario + tail + " --out " + (dir_ / "a").string()).code, 0);
  ASSERT_EQ(run("eval --scenario " + (dir_ / "printed.yaml").string() + tail + " --out " +
                (dir_ / "b").string())
                .code,
            0);
  const std::string a = readFile(dir_ / "a" / "runs.csv"), b = readFile(dir_ / "b" / "runs.csv");
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, b);
  // run and compare print the same document.
  EXPECT_EQ(run("run --scenario " + scenario + " --print-config").out, printed.out);
  const RunResult compared = run("compare --scenarios " + scenario + "," +
                                 source("scenarios/s1.yaml") + " --print-config");
  ASSERT_EQ(compared.code, 0) << compared.err;
  EXPECT_THAT(compared.out, HasSubstr(printed.out + "---\n# the resolved configuration of "));
  // A bad file is bad input, as without the flag.
  writeText(dir_ / "bad.yaml", "name: t\nmap: {generator: {kind: random}}\ndt: -1\n");
  const RunResult bad = run("eval --scenario " + (dir_ / "bad.yaml").string() + " --print-config");
  EXPECT_EQ(bad.code, 2);
  EXPECT_THAT(bad.err, HasSubstr("dt"));
}

TEST_F(CliTest, TrainPrintConfigNeedsNoTrainingAndAppliesTheOverrides) {
  const RunResult r = run("train --config " + source("configs/train.yaml") +
                          " --seed 5 --episodes 2 --print-config --out " + (dir_ / "m").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("\nseed: 5\n"));
  EXPECT_THAT(r.out, HasSubstr("episodes: 2\n"));
  EXPECT_FALSE(fs::exists(dir_ / "m"));
}

TEST_F(CliTest, EvalAndRunRejectBadInputWithExitTwoAndNoOutput) {
  writeText(dir_ / "small.yaml", kSmallScenario);
  const std::string small = (dir_ / "small.yaml").string();
  const fs::path out = dir_ / "never";

  auto r = run("eval --scenario " + small + " --runs 2 --configs astar+teb --out " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("unknown controller 'teb'"));

  r = run("run --scenario " + small + " --config bogus+ofmpc");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("unknown planner 'bogus'"));

  writeText(dir_ / "bad.yaml", std::string(kSmallScenario) + "speed_limit: 3\n");
  r = run("eval --scenario " + (dir_ / "bad.yaml").string() + " --runs 2 --out " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("bad.yaml"));
  EXPECT_THAT(r.err, HasSubstr("unknown key 'speed_limit'"));

  writeText(dir_ / "range.yaml",
            "map: {generator: {kind: random, width_m: 20, height_m: 12}}\ndt: -0.1\n");
  r = run("run --scenario " + (dir_ / "range.yaml").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("field 'dt'"));
  EXPECT_THAT(r.err, HasSubstr("'-0.1' is outside the allowed range"));

  writeText(dir_ / "rec.yaml", std::string(kSmallScenario) +
                                   "  - {name: peds, model: recorded, recorded: {file: "
                                   "missing_peds.txt}}\n");
  r = run("eval --scenario " + (dir_ / "rec.yaml").string() + " --runs 2 --out " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("missing_peds.txt"));

  writeText(dir_ / "peds.txt", "0 1 1.0 2.0\n10 1 oops 2.0\n");
  writeText(dir_ / "rec2.yaml", std::string(kSmallScenario) +
                                    "  - {name: peds, model: recorded, recorded: {file: "
                                    "peds.txt}}\n");
  r = run("eval --scenario " + (dir_ / "rec2.yaml").string() + " --runs 2 --out " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("peds.txt"));
  EXPECT_THAT(r.err, HasSubstr("line 2"));

  r = run("eval --scenario " + small + " --runs 0 --out " + out.string());
  EXPECT_EQ(r.code, 2);
  r = run("eval --scenario " + (dir_ / "nope.yaml").string() + " --runs 2");
  EXPECT_EQ(r.code, 2);
  EXPECT_FALSE(fs::exists(out)) << "bad input must leave no output";

  // An --out folder that cannot be made (a file is in the way) is named, not reported as a
  // bare filesystem_error.
  writeText(dir_ / "plain", "x");
  r = run("eval --scenario " + small + " --runs 1 --configs improved-astar+ofmpc --out " +
          (dir_ / "plain" / "x").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr((dir_ / "plain" / "x").string() + ": '" + (dir_ / "plain").string() +
                               "' is not a folder"));
  // --png, --trace and --html into a folder that does not exist: refused before the episode
  // runs.
  for (const char* flag : {"--png", "--trace", "--html"}) {
    const std::string name = std::string(flag) == "--png"    ? "f.png"
                             : std::string(flag) == "--html" ? "r.html"
                                                             : "t.json";
    r = run("run --scenario " + small + " --seed 1 --config improved-astar+ofmpc " + flag + " " +
            (dir_ / "nowhere" / name).string());
    EXPECT_EQ(r.code, 2) << flag;
    EXPECT_THAT(r.err, HasSubstr(std::string(flag) + ": output folder '")) << flag;
  }
  EXPECT_FALSE(fs::exists(dir_ / "nowhere"));
  // --html must end in .html, and may not name the --trace file.
  r = run("run --scenario " + small + " --seed 1 --html " + (dir_ / "r.htm").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("--html: expected a path ending in .html"));
  r = run("run --scenario " + small + " --seed 1 --html " + (dir_ / "r.html").string() +
          " --trace " + (dir_ / "r.html").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("--trace and --html name the same file"));
  EXPECT_FALSE(fs::exists(dir_ / "r.html"));
}

TEST_F(CliTest, EvalOutIntoAFileIsRejected) {
  writeText(dir_ / "small.yaml", kSmallScenario);
  writeText(dir_ / "file", "x");
  const auto r = run("eval --scenario " + (dir_ / "small.yaml").string() + " --runs 1 --out " +
                     (dir_ / "file").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("is not a folder"));
  EXPECT_EQ(readFile(dir_ / "file"), "x");
}

TEST_F(CliTest, EvalDrawsAProgressBarOnlyOnATerminal) {
  // util-linux `script` runs the command on a pseudo-terminal (bsdutils is essential in Debian).
  if (!fs::exists("/usr/bin/script")) GTEST_SKIP() << "no /usr/bin/script";
  writeText(dir_ / "small.yaml", kSmallScenario);
  const fs::path log = dir_ / "tty.txt";
  const std::string inner = std::string(OFNAV_CLI) + " eval --scenario " +
                            (dir_ / "small.yaml").string() +
                            " --runs 2 --configs astar+ofmpc > /dev/null";
  const std::string cmd =
      "/usr/bin/script -qec \"" + inner + "\" /dev/null > '" + log.string() + "' 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string tty = readFile(log);
  EXPECT_THAT(tty, HasSubstr("] 1/2 episodes"));
  EXPECT_THAT(tty, HasSubstr("] 2/2 episodes"));
  const auto quiet =
      run("eval --scenario " + (dir_ / "small.yaml").string() + " --runs 2 --configs astar+ofmpc");
  EXPECT_THAT(quiet.err, ::testing::Not(HasSubstr("episodes]")));
  EXPECT_THAT(quiet.err, ::testing::Not(HasSubstr("1/2")));
}

// The CI guard of reproducible training (docs/neural_ofmpc.md, "Reproducible training"): three
// learning episodes of the shipped configuration on the pinned kernels give this state dict and
// learning curve, bit for bit, whatever kernels the machine would pick itself (asked for here
// through the variables ofnav train pins, set to other values: it must override them). A
// difference means another libtorch, OpenBLAS or compiler: then the shipped model cannot be
// reproduced here either. The expected values are the FNV-1a 64 of the files, written by this
// test's own command at 6e70a81; the curve's three rows are also the shipped curve's first three.
TEST_F(CliTest, TrainingOnThePinnedKernelsGivesTheCommittedStateDict) {
#ifndef OFNAV_HAVE_TORCH
  GTEST_SKIP() << "built without libtorch";
#else
#if defined(__x86_64__)
  __builtin_cpu_init();
  if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma")) {
    GTEST_SKIP() << "this CPU cannot run the pinned kernels (AVX2 and FMA)";
  }
#else
  GTEST_SKIP() << "the pinned kernels are x86-64's";
#endif
  setenv("OPENBLAS_CORETYPE", "Prescott", 1);
  setenv("ATEN_CPU_CAPABILITY", "default", 1);
  const fs::path out = dir_ / "m";
  const auto r = run("train --config " + source("configs/train.yaml") +
                     " --episodes 3 --seed 1 --quiet --out " + out.string());
  unsetenv("OPENBLAS_CORETYPE");
  unsetenv("ATEN_CPU_CAPABILITY");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("training pins OPENBLAS_CORETYPE=Haswell (it was Prescott)"));
  EXPECT_THAT(r.out, HasSubstr("trained on ATen AVX2, OpenBLAS Haswell"));
  const auto hex = [](const std::string& bytes) {
    return fmt::format("{:016x}", ofnav::fnv1a64(bytes));
  };
  EXPECT_EQ(hex(readFile(out / "neural_ofmpc.pt")), "bcf48fa5cf7063d9") << r.out;
  const std::string curve = readFile(out / "learning_curve.csv");
  EXPECT_EQ(hex(curve), "495fc5c6a21a5775") << r.out;
  const std::string shipped = readFile(source("models/learning_curve.csv"));
  const auto lines = [](const std::string& text, int n) {
    std::size_t end = 0;
    for (int i = 0; i < n && end != std::string::npos; ++i) end = text.find('\n', end + 1);
    return text.substr(0, end);
  };
  EXPECT_EQ(lines(curve, 4), lines(shipped, 4));  // the header and episodes 1-3
  EXPECT_EQ(ofnav::io::loadResidualModel(out / "neural_ofmpc.ofnn")
                .training_kernels.rfind("ATen AVX2, OpenBLAS Haswell", 0),
            0u);
#endif
}

TEST_F(CliTest, TrainWritesTheModelStateDictAndLearningCurves) {
#ifndef OFNAV_HAVE_TORCH
  const auto r =
      run("train --config " + source("configs/train.yaml") + " --out " + (dir_ / "m").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("built without libtorch"));
#else
  writeText(dir_ / "tiny.yaml", "episodes: 2\nmax_steps: 300\nscenarios: [" +
                                    source("scenarios/train/clutter.yaml") +
                                    "]\ntrainer: {epochs: 2}\n");
  const fs::path out = dir_ / "m";
  const auto r = run("train --config " + (dir_ / "tiny.yaml").string() + " --seed 3 --out " +
                     out.string() + " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("trained 2 learning episodes"));
  for (const char* f :
       {"neural_ofmpc.ofnn", "neural_ofmpc.pt", "learning_curve.csv", "learning_curve.png"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  const std::string csv = readFile(out / "learning_curve.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);  // header + 2 episodes
  // Provenance: without --commit the model records the commit ofnav was built at.
  const ofnav::ResidualMlp model = ofnav::io::loadResidualModel(out / "neural_ofmpc.ofnn");
  EXPECT_FALSE(model.commit.empty());
  EXPECT_EQ(model.training_seed, 3u);
  EXPECT_EQ(model.feature_set, ofnav::FeatureSet::Lookahead);
  // The model it wrote drives the harness.
  const auto e = run("eval --scenario " + source("scenarios/s2.yaml") +
                     " --runs 2 --configs improved-astar+neural-ofmpc --model " +
                     (out / "neural_ofmpc.ofnn").string());
  EXPECT_EQ(e.code, 0) << e.err;
  EXPECT_THAT(e.out, HasSubstr("Improved A*-Neural-OFMPC"));
  // Bad input: exit 2, nothing written.
  writeText(dir_ / "bad.yaml", "episodes: 2\nscenarios: [nowhere.yaml]\n");
  const auto b =
      run("train --config " + (dir_ / "bad.yaml").string() + " --out " + (dir_ / "never").string());
  EXPECT_EQ(b.code, 2);
  // The config file and its entry come first, then the scenario's own error.
  EXPECT_THAT(b.err, HasSubstr((dir_ / "bad.yaml").string() + ": field 'scenarios[0]': "));
  EXPECT_THAT(b.err, HasSubstr("nowhere.yaml: cannot open scenario: file does not exist"));
  EXPECT_FALSE(fs::exists(dir_ / "never"));
#endif
}

TEST_F(CliTest, NeuralOfmpcWithoutAModelIsBadInput) {
  const auto r = run("eval --scenario " + source("scenarios/s2.yaml") +
                     " --runs 1 --configs improved-astar+neural-ofmpc --model " +
                     (dir_ / "missing.ofnn").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("missing.ofnn"));
}

TEST_F(CliTest, ReproduceWritesTheReportTablesAndFigures) {
  const fs::path out = dir_ / "rep";
  const auto r = run("reproduce --root " + source("") + " --model " +
                     source("models/neural_ofmpc.ofnn") + " --runs 3 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string report = readFile(out / "REPORT.md");
  EXPECT_THAT(report, HasSubstr("## Table I — S1: A*-OFMPC vs Improved A*-OFMPC"));
  EXPECT_THAT(report, HasSubstr("## Table II — S2"));
  EXPECT_THAT(report, HasSubstr("## Table II — S3"));
  EXPECT_THAT(report, HasSubstr("paper (Python, i9)"));
  // Every value the paper's Table II gives is in its reference columns, S3's tracking error
  // included (0.019 and 0.043 m).
  EXPECT_THAT(report, HasSubstr("| Avg. tracking error (m) | 0.019 | 0.043 |"));
  EXPECT_THAT(report, HasSubstr("runs per scenario: 3"));
  for (const char* f :
       {"fig1_paths.png", "fig2a_astar_ofmpc.png", "fig2b_improved_astar_ofmpc.png",
        "fig3_learning_curves.png", "fig4a_s2_ofmpc.png", "fig4b_s2_neural_ofmpc.png",
        "fig5a_s3_ofmpc.png", "fig5b_s3_neural_ofmpc.png", "table1_s1_runs.csv", "replay_fig2.html",
        "replay_fig4.html", "replay_fig5.html"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  EXPECT_THAT(readFile(out / "REPORT.md"), HasSubstr("[replay_fig4.html](replay_fig4.html)"));
  const auto bad =
      run("reproduce --root " + source("") + " --model " + (dir_ / "none.ofnn").string() +
          " --runs 1 --out " + (dir_ / "never").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_THAT(bad.err, HasSubstr("none.ofnn"));
  EXPECT_FALSE(fs::exists(dir_ / "never")) << "bad input must leave no output";
}
