// `--shard K/N` on eval and compare, and `ofnav merge` (docs/cluster.md): the merged shards are
// the unsharded command's outputs (runs.csv byte for byte, summary.json apart from the
// wall-clock fields), a shard can be re-run alone, and a missing, duplicated or foreign shard
// is bad input with nothing written.
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_test_support.hpp"

namespace {

constexpr const char* kConfigs = "improved-astar+ofnav-mpc,improved-astar+rpp,astar+ofmpc";

/// summary.json without its wall-clock fields (docs/cluster.md names them) and the command
/// line, which names the output folder.
nlohmann::json withoutWallClock(nlohmann::json j) {
  if (j.is_object()) {
    for (const char* key : {"wall_time_s", "mean_planning_time_s", "mean_controller_time_s",
                            "step_time_us_p50", "step_time_us_p99", "step_time_us_max",
                            "mean_replanning_time_s", "command"}) {
      j.erase(key);
    }
    for (auto& [key, value] : j.items()) value = withoutWallClock(value);
  } else if (j.is_array()) {
    for (auto& value : j) value = withoutWallClock(value);
  }
  return j;
}

class ShardCli : public CliTest {
 protected:
  std::string compare(const std::string& extra) const {
    return "compare --root " + source("") + " --scenarios s2,s3 --runs 9 --seed 4 --configs " +
           kConfigs + " --quiet " + extra;
  }
  std::string eval(const std::string& extra) const {
    return "eval --scenario " + source("scenarios/s2.yaml") + " --runs 7 --configs " + kConfigs +
           " --quiet " + extra;
  }
  std::string shardFolders(const std::string& name, std::size_t n) const {
    std::string s;
    for (std::size_t k = 0; k < n; ++k) s += " " + (dir_ / name / std::to_string(k)).string();
    return s;
  }
};

TEST_F(ShardCli, MergedCompareShardsAreTheUnshardedComparison) {
  ASSERT_EQ(run(compare("--out " + (dir_ / "whole").string())).code, 0);
  for (int k = 0; k < 3; ++k) {
    const auto r = run(compare("--threads 1 --shard " + std::to_string(k) + "/3 --out " +
                               (dir_ / "shards" / std::to_string(k)).string()));
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_THAT(r.err, HasSubstr("shard " + std::to_string(k) + "/3"));
  }
  // A shard's folder: its manifest, and per scenario its records.
  const fs::path s1 = dir_ / "shards" / "1";
  const auto manifest = nlohmann::json::parse(readFile(s1 / "manifest.json"));
  EXPECT_EQ(manifest["shard"], nlohmann::json({{"index", 1}, {"count", 3}}));
  EXPECT_EQ(manifest["run_indices"], nlohmann::json({1, 4, 7}));  // i mod 3 = 1 of 9 runs
  EXPECT_EQ(manifest["subcommand"], "compare");
  EXPECT_EQ(manifest["seed"], 4);
  ASSERT_EQ(manifest["scenarios"].size(), 2u);
  EXPECT_THAT(manifest["scenarios"][0]["checksum"].get<std::string>(), HasSubstr("fnv1a64:"));
  EXPECT_TRUE(manifest["model"].is_null());  // no neural-ofmpc configuration
  for (const char* f : {"runs.csv", "timings.csv", "records.json", "step_times.bin"}) {
    EXPECT_TRUE(fs::exists(s1 / "s2" / f)) << f;
  }
  EXPECT_FALSE(fs::exists(s1 / "COMPARE.md"));

  const auto m = run("merge --out " + (dir_ / "merged").string() + shardFolders("shards", 3));
  ASSERT_EQ(m.code, 0) << m.err;
  const fs::path a = dir_ / "whole", b = dir_ / "merged";
  for (const char* f : {"s2/runs.csv", "s3/runs.csv", "s2/paths.png", "s3/paths.png",
                        "s2/replay.html"}) {
    EXPECT_EQ(readFile(a / f), readFile(b / f)) << f;
  }
  for (const char* f : {"summary.json", "s2/summary.json", "s3/summary.json"}) {
    EXPECT_EQ(withoutWallClock(nlohmann::json::parse(readFile(a / f))),
              withoutWallClock(nlohmann::json::parse(readFile(b / f))))
        << f;
  }
  // The merged outputs stand for the unsharded command, with the merge's --out.
  const auto merged = nlohmann::json::parse(readFile(b / "summary.json"));
  EXPECT_THAT(merged["command"].get<std::string>(), HasSubstr("--seed 4 --configs"));
  EXPECT_THAT(merged["command"].get<std::string>(), Not(HasSubstr("--shard")));
  EXPECT_THAT(readFile(b / "COMPARE.md"), HasSubstr("merged by `ofnav merge` from 3 shards"));
}

TEST_F(ShardCli, MergedEvalShardsAreTheUnshardedEvaluation) {
  ASSERT_EQ(run(eval("--out " + (dir_ / "whole").string())).code, 0);
  // In any order, and more shards than some would need: shard 3/4 has run 3 only.
  for (int k : {3, 0, 2, 1}) {
    ASSERT_EQ(run(eval("--shard " + std::to_string(k) + "/4 --out " +
                       (dir_ / "shards" / std::to_string(k)).string()))
                  .code,
              0);
  }
  const auto m = run("merge --out " + (dir_ / "merged").string() + shardFolders("shards", 4));
  ASSERT_EQ(m.code, 0) << m.err;
  EXPECT_EQ(readFile(dir_ / "whole" / "runs.csv"), readFile(dir_ / "merged" / "runs.csv"));
  EXPECT_EQ(withoutWallClock(nlohmann::json::parse(readFile(dir_ / "whole" / "summary.json"))),
            withoutWallClock(nlohmann::json::parse(readFile(dir_ / "merged" / "summary.json"))));
  EXPECT_TRUE(fs::exists(dir_ / "merged" / "table.md"));
  EXPECT_TRUE(fs::exists(dir_ / "merged" / "timings.csv"));
}

TEST_F(ShardCli, AMissingDuplicatedOrForeignShardIsBadInputWithNothingWritten) {
  for (int k = 0; k < 3; ++k) {
    ASSERT_EQ(run(eval("--shard " + std::to_string(k) + "/3 --out " +
                       (dir_ / "shards" / std::to_string(k)).string()))
                  .code,
              0);
  }
  const std::string out = " --out " + (dir_ / "merged").string();
  const std::string s0 = (dir_ / "shards/0").string(), s1 = (dir_ / "shards/1").string(),
                    s2 = (dir_ / "shards/2").string();
  struct Case {
    std::string args;
    std::string expected;
  };
  // A shard of the same study but another seed, and one of another command.
  ASSERT_EQ(run(eval("--seed 9 --shard 1/3 --out " + (dir_ / "seed9").string())).code, 0);
  ASSERT_EQ(run("eval --scenario " + source("scenarios/s2.yaml") +
                " --runs 7 --configs improved-astar+rpp --quiet --shard 1/3 --out " +
                (dir_ / "other").string())
                .code,
            0);
  fs::copy(dir_ / "shards/2", dir_ / "copy2", fs::copy_options::recursive);
  const std::vector<Case> cases = {
      {s0 + " " + s2, "shard 1/3 is missing"},
      {s0 + " " + s1 + " " + s2 + " " + s1, "'" + s1 + "' is given twice"},
      {s0 + " " + s1 + " " + s2 + " " + (dir_ / "copy2").string(), "are both shard 2/3"},
      {s0 + " " + (dir_ / "seed9").string() + " " + s2,
       "'" + (dir_ / "seed9").string() + "' belongs to another study"},
      {s0 + " " + (dir_ / "other").string() + " " + s2, "belongs to another study"},
      {s0 + " " + s1 + " " + (dir_ / "nowhere").string(), "nowhere: not a shard folder"},
      {s0 + " " + s1 + " " + source("scenarios"), "no manifest.json"},
  };
  // --out may not be, or hold, a shard folder: the merged output replaces it.
  for (const std::string& bad : {s1, (dir_ / "shards").string()}) {
    const auto r = run("merge --out " + bad + " " + s0 + " " + s1 + " " + s2);
    EXPECT_EQ(r.code, 2);
    EXPECT_THAT(r.err, HasSubstr("is or holds the shard folder"));
    EXPECT_TRUE(fs::exists(dir_ / "shards/1/manifest.json"));
  }
  for (const Case& c : cases) {
    const auto r = run("merge" + out + " " + c.args);
    EXPECT_EQ(r.code, 2) << c.args;
    EXPECT_THAT(r.err, HasSubstr(c.expected)) << c.args;
    EXPECT_FALSE(fs::exists(dir_ / "merged")) << c.args;
  }
  // Shards of another build: one of another binary, or all of another commit than the merge's.
  const auto edit = [&](const fs::path& folder, const char* key, const char* value) {
    auto manifest = nlohmann::json::parse(readFile(folder / "manifest.json"));
    manifest[key] = value;
    std::ofstream(folder / "manifest.json", std::ios::trunc) << manifest.dump(2);
  };
  fs::create_directories(dir_ / "edited");
  for (const char* f : {"shards/0", "shards/1", "shards/2"}) {
    fs::copy(dir_ / f, dir_ / "edited" / fs::path(f).filename(), fs::copy_options::recursive);
  }
  const std::string e0 = (dir_ / "edited/0").string(), e1 = (dir_ / "edited/1").string(),
                    e2 = (dir_ / "edited/2").string();
  edit(dir_ / "edited/1", "binary", "fnv1a64:0000000000000000");
  auto r = run("merge" + out + " " + e0 + " " + e1 + " " + e2);
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("belongs to another study than '" + e0 + "': ofnav binary"));
  for (const std::string& e : {e0, e1, e2}) {
    edit(e, "commit", "deadbee");
    edit(e, "binary", "fnv1a64:0000000000000000");
  }
  r = run("merge" + out + " " + e0 + " " + e1 + " " + e2);
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("the shards were run by ofnav at commit deadbee"));
  EXPECT_FALSE(fs::exists(dir_ / "merged"));

  // A damaged records file is named too.
  std::ofstream(dir_ / "shards/1/records.json") << "{}";
  r = run("merge" + out + " " + s0 + " " + s1 + " " + s2);
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("shards/1/./records.json: format: missing"));
  EXPECT_FALSE(fs::exists(dir_ / "merged"));
}

TEST_F(ShardCli, AFailedShardIsReRunAloneAndTheMergeThenSucceeds) {
  ASSERT_EQ(run(eval("--out " + (dir_ / "whole").string())).code, 0);
  for (int k = 0; k < 2; ++k) {
    ASSERT_EQ(run(eval("--shard " + std::to_string(k) + "/2 --out " +
                       (dir_ / "shards" / std::to_string(k)).string()))
                  .code,
              0);
  }
  // Shard 1 "pre-empted": its folder never appeared (a killed run leaves nothing behind).
  fs::remove_all(dir_ / "shards/1");
  const std::string merge = "merge --out " + (dir_ / "merged").string() + shardFolders("shards", 2);
  EXPECT_EQ(run(merge).code, 2);
  ASSERT_EQ(run(eval("--threads 2 --shard 1/2 --out " + (dir_ / "shards/1").string())).code, 0);
  ASSERT_EQ(run(merge).code, 0);
  EXPECT_EQ(readFile(dir_ / "whole" / "runs.csv"), readFile(dir_ / "merged" / "runs.csv"));
}

TEST_F(ShardCli, AScenarioChangedAfterTheShardsRanIsRefused) {
  const fs::path scenario = dir_ / "s.yaml";
  fs::copy_file(source("scenarios/small_traffic.yaml"), scenario);
  const std::string args = "eval --scenario " + scenario.string() + " --runs 2 --configs " +
                           kConfigs + " --quiet --shard ";
  ASSERT_EQ(run(args + "0/2 --out " + (dir_ / "a").string()).code, 0);
  ASSERT_EQ(run(args + "1/2 --out " + (dir_ / "b").string()).code, 0);
  // A comment is not a change (the checksum is of the scenario as it runs); a value is.
  std::string text = readFile(scenario);
  std::ofstream(scenario, std::ios::app) << "\n# a comment\n";
  EXPECT_EQ(run("merge --out " + (dir_ / "m").string() + " " + (dir_ / "a").string() + " " +
                (dir_ / "b").string())
                .code,
            0);
  fs::remove_all(dir_ / "m");
  text.replace(text.find("density: 0.08"), 13, "density: 0.09");
  std::ofstream(scenario, std::ios::trunc) << text;
  const auto r = run("merge --out " + (dir_ / "m").string() + " " + (dir_ / "a").string() + " " +
                     (dir_ / "b").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr(scenario.string() + ": the scenario has changed since the shards ran"));
  EXPECT_FALSE(fs::exists(dir_ / "m"));
}

TEST_F(ShardCli, AShardTooLargeForItsFilesIsRefusedBeforeItRuns) {
  // 1,000,000 runs over 2 shards x 3 configurations: 1,500,000 records a shard, over the
  // 200,000 a shard file holds; 16 would do (200,000 / 3 = 66,666 runs a shard, and
  // 1,000,000 / 66,666 = 15.0002).
  const auto r = run("eval --scenario " + source("scenarios/s2.yaml") + " --runs 1000000 --configs " +
                     kConfigs + " --shard 0/2 --out " + (dir_ / "x").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("1500000 records per scenario"));
  EXPECT_THAT(r.err, HasSubstr("N at least 16"));
  EXPECT_FALSE(fs::exists(dir_ / "x"));
}

TEST_F(ShardCli, BadShardOptionsAreBadInput) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--shard 3/3 --out " + (dir_ / "x").string(), "--shard: shard '3/3': K counts from 0"},
      {"--shard 0/0 --out " + (dir_ / "x").string(), "N must be at least 1"},
      {"--shard 1of3 --out " + (dir_ / "x").string(), "expected K/N"},
      {"--shard 0/3", "--shard: needs --out"},
      {"--shard 0/2000000 --out " + (dir_ / "x").string(), "N may be at most 1000000"},
  };
  for (const auto& [extra, expected] : cases) {
    const auto r = run(eval(extra));
    EXPECT_EQ(r.code, 2) << extra;
    EXPECT_THAT(r.err, HasSubstr(expected)) << extra;
    EXPECT_FALSE(fs::exists(dir_ / "x"));
  }
}

}  // namespace
