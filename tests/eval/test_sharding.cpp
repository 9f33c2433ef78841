// Sharded evaluation (EvaluationOptions::shard) and its merge: the shards' records, through
// their files, are exactly the unsharded evaluation's.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "ofnav/eval/evaluation.hpp"
#include "ofnav/eval/report.hpp"
#include "ofnav/io/evaluation_shard.hpp"
#include "ofnav/io/scenario_loader.hpp"

namespace ofnav::eval {
namespace {

namespace fs = std::filesystem;

std::string scenarioPath(const std::string& name) {
  return std::string(OFNAV_SOURCE_DIR) + "/scenarios/" + name;
}

TEST(Shard, ParsesKOverNAndRejectsEverythingElseNamingTheText) {
  EXPECT_EQ(parseShard("0/4"), (Shard{0, 4}));
  EXPECT_EQ(parseShard("3/4"), (Shard{3, 4}));
  EXPECT_EQ(parseShard("0/1"), (Shard{0, 1}));
  for (const char* bad : {"4/4", "1/0", "a/b", "1", "-1/4", "1/4x", "", "/4", "1/", " 1/4"}) {
    try {
      parseShard(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("'") + bad + "'"), std::string::npos)
          << e.what();
    }
  }
}

TEST(Shard, RunIGoesToShardIModN) {
  // Shard 1 of 4 over 10 runs: 1, 1 + 4 = 5, 1 + 8 = 9 (13 is past the last run, 9).
  EXPECT_EQ((Shard{1, 4}.runsOf(10)), (std::vector<std::size_t>{1, 5, 9}));
  EXPECT_TRUE((Shard{5, 8}.runsOf(3)).empty());  // more shards than runs: some are empty
  // Every run is in exactly one shard, for any N.
  for (std::size_t n = 1; n <= 7; ++n) {
    std::vector<int> seen(20, 0);
    for (std::size_t k = 0; k < n; ++k) {
      for (std::size_t run : Shard{k, n}.runsOf(20)) ++seen.at(run);
    }
    for (int s : seen) EXPECT_EQ(s, 1) << "N = " << n;
  }
}

/// Writes a partial result's files to `dir` and reads them back, as `ofnav merge` does.
EvaluationResult throughFiles(const EvaluationResult& partial, const fs::path& dir) {
  fs::create_directories(dir);
  const io::ShardFiles files = io::shardFiles(partial);
  std::ofstream(dir / io::kShardRecordsFile, std::ios::binary) << files.records_json;
  std::ofstream(dir / io::kShardStepTimesFile, std::ios::binary) << files.step_times;
  return io::readShardFiles(dir);
}

class Sharding : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ofnav_sharding_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::vector<EvaluationResult> shards(const Scenario& scenario, const EvaluationOptions& base,
                                       std::size_t n) const {
    std::vector<EvaluationResult> out;
    for (std::size_t k = 0; k < n; ++k) {
      EvaluationOptions o = base;
      o.shard = Shard{k, n};
      out.push_back(evaluate(scenario, configs_, o));
    }
    return out;
  }

  fs::path dir_;
  const std::vector<RunConfig> configs_ =
      parseRunConfigs("improved-astar+ofnav-mpc,improved-astar+rpp,astar+ofmpc");
};

TEST_F(Sharding, TheMergedShardsAreTheUnshardedEvaluationInEverythingButTheTimings) {
  const Scenario scenario = io::loadScenario(scenarioPath("s2.yaml"));
  EvaluationOptions options;
  options.runs = 11;  // 11 runs over 3 shards: 4, 4 and 3 runs
  options.seed = 5;
  options.threads = 2;
  options.barn_score = true;
  const EvaluationResult whole = evaluate(scenario, configs_, options);
  std::vector<EvaluationResult> read;
  for (const EvaluationResult& s : shards(scenario, options, 3)) {
    ASSERT_TRUE(s.shard);
    EXPECT_TRUE(s.summaries.empty());
    EXPECT_EQ(s.records.size(), s.shard->runsOf(11).size() * configs_.size());
    for (const RunRecord& r : s.records) {
      EXPECT_TRUE(s.shard->covers(r.run));
      EXPECT_EQ(r.run_seed, runSeed(5, r.run));  // the whole study's run seeds
    }
    read.push_back(throughFiles(s, dir_ / std::to_string(s.shard->index)));
  }
  const EvaluationResult merged = mergeShards(read);
  EXPECT_FALSE(merged.shard);
  EXPECT_EQ(runsCsv(merged), runsCsv(whole));
  ASSERT_EQ(merged.summaries.size(), whole.summaries.size());
  for (std::size_t c = 0; c < whole.summaries.size(); ++c) {
    const ConfigSummary& a = merged.summaries[c];
    const ConfigSummary& b = whole.summaries[c];
    EXPECT_EQ(a.successes, b.successes);
    EXPECT_EQ(a.collision_rate, b.collision_rate);
    EXPECT_EQ(a.passive_collision_rate, b.passive_collision_rate);
    EXPECT_EQ(a.mean_speed_mps, b.mean_speed_mps);
    EXPECT_EQ(a.mean_tracking_error_m, b.mean_tracking_error_m);
    EXPECT_EQ(a.mean_barn_score, b.mean_barn_score);
    EXPECT_EQ(a.failures.hit_standing, b.failures.hit_standing);
    EXPECT_EQ(a.failures.hit_moving, b.failures.hit_moving);
    EXPECT_EQ(a.failures.timeout, b.failures.timeout);
  }
  for (std::size_t i = 0; i < whole.records.size(); ++i) {
    const EpisodeMetrics& a = merged.records[i].metrics;
    const EpisodeMetrics& b = whole.records[i].metrics;
    EXPECT_EQ(a.step_times_s.size(), b.step_times_s.size());
    EXPECT_EQ(a.controller.steps, b.controller.steps);
    ASSERT_EQ(a.controller.counters.size(), b.controller.counters.size());
    for (std::size_t k = 0; k < a.controller.counters.size(); ++k) {
      EXPECT_EQ(a.controller.counters[k].name, b.controller.counters[k].name);
      EXPECT_EQ(a.controller.counters[k].value, b.controller.counters[k].value);
    }
  }
  EXPECT_EQ(summarizePaired(merged).runs, summarizePaired(whole).runs);
  EXPECT_EQ(showcaseRun(merged), showcaseRun(whole));
}

TEST_F(Sharding, TheFilesKeepEveryStepTimeExactlySoTheMergedPercentilesAreTheShardsOwn) {
  const Scenario scenario = io::loadScenario(scenarioPath("s3.yaml"));
  EvaluationOptions options;
  options.runs = 6;
  options.threads = 1;
  std::vector<EvaluationResult> in_memory = shards(scenario, options, 2);
  std::vector<EvaluationResult> read;
  for (const EvaluationResult& s : in_memory) {
    read.push_back(throughFiles(s, dir_ / std::to_string(s.shard->index)));
  }
  const EvaluationResult a = mergeShards(in_memory);
  const EvaluationResult b = mergeShards(read);
  EXPECT_EQ(timingsCsv(a), timingsCsv(b));
  EXPECT_EQ(summaryJson(a), summaryJson(b));  // wall_time_s too: the shards' added
  for (std::size_t i = 0; i < a.records.size(); ++i) {
    EXPECT_EQ(a.records[i].metrics.step_times_s, b.records[i].metrics.step_times_s);
  }
}

TEST_F(Sharding, AMissingDuplicatedOrForeignShardIsRefusedNamingIt) {
  const Scenario scenario = io::loadScenario(scenarioPath("s2.yaml"));
  EvaluationOptions options;
  options.runs = 4;
  options.threads = 2;
  const std::vector<EvaluationResult> parts = shards(scenario, options, 3);
  const auto refused = [](std::vector<EvaluationResult> given, const std::string& expected) {
    try {
      mergeShards(std::move(given));
      ADD_FAILURE() << "merged, expected: " << expected;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  refused({parts[0], parts[2]}, "shard 1/3 is missing");
  refused({parts[0], parts[1], parts[1], parts[2]}, "shard 1/3 is given twice");
  EvaluationOptions other = options;
  other.seed = 2;
  other.shard = Shard{1, 3};
  refused({parts[0], evaluate(scenario, configs_, other), parts[2]}, "seed 2");
  other.seed = options.seed;
  other.shard = Shard{1, 4};
  refused({parts[0], evaluate(scenario, configs_, other), parts[2]}, "shard count");
  EvaluationResult tampered = parts[1];
  tampered.records.front().run = 0;  // shard 0's run
  refused({parts[0], tampered, parts[2]}, "not its own");
  EvaluationOptions whole = options;
  refused({evaluate(scenario, configs_, whole)}, "not a shard's partial result");
  EXPECT_THROW(pool({&parts[0]}, "pooled"), std::invalid_argument);
}

TEST_F(Sharding, MoreShardsThanRunsLeavesSomeEmptyAndStillMerges) {
  const Scenario scenario = io::loadScenario(scenarioPath("s1.yaml"));
  EvaluationOptions options;
  options.runs = 3;
  options.threads = 1;
  std::vector<EvaluationResult> parts = shards(scenario, options, 5);
  EXPECT_TRUE(parts[4].records.empty());
  std::vector<EvaluationResult> read;
  for (const EvaluationResult& s : parts) {
    read.push_back(throughFiles(s, dir_ / std::to_string(s.shard->index)));
  }
  EXPECT_EQ(runsCsv(mergeShards(read)), runsCsv(evaluate(scenario, configs_, options)));
}

}  // namespace
}  // namespace ofnav::eval
