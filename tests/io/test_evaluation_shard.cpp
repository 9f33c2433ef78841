// The shard files of a partial evaluation (io/evaluation_shard.hpp): an exact round trip, and
// errors that name the file, the field and the value.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "io_test_util.hpp"
#include "ofnav/io/evaluation_shard.hpp"

namespace ofnav::io {
namespace {

using ::testing::HasSubstr;
using test::formatErrorOf;
using test::TempDir;
using test::writeFile;

double ns(std::int64_t n) { return std::chrono::duration<double>(std::chrono::nanoseconds(n)).count(); }

/// Shard 1 of 2 of a 4-run study of two configurations: runs 1 and 3, awkward numbers included.
eval::EvaluationResult partial() {
  eval::EvaluationResult r;
  r.scenario = "s2";
  r.runs = 4;
  r.seed = 7;
  r.shard = eval::Shard{1, 2};
  r.configs = {{"improved-astar+rpp", "improved-astar", "rpp"},
               {"astar+ofmpc", "astar", "ofmpc"}};
  r.barn_score = true;
  r.reacting_groups = {"walkers: yield"};
  r.wall_time_s = 1.25;
  for (std::size_t run : {1, 3}) {
    for (std::size_t c = 0; c < 2; ++c) {
      eval::RunRecord rec;
      rec.run = run;
      rec.run_seed = runSeed(7, run);  // a full 64-bit number
      rec.config = c;
      rec.start = Pose2{0.1, 1.0 / 3.0, -3.141592653589793};
      rec.goal = Vec2(1e-300, 5e300);
      rec.optimal_time_s = c == 0 ? std::numeric_limits<double>::quiet_NaN() : 12.000000000000002;
      rec.run_time_s = 0.1 + 1e-17 * run;  // 0.1 is not a binary fraction
      rec.setup_time_s = 0.01 * (run + 1);
      EpisodeMetrics& m = rec.metrics;
      m.outcome = c == 0 ? EpisodeOutcome::CollisionDynamic : EpisodeOutcome::Success;
      m.plan_status = PlanStatus::Success;
      m.steps = 3;
      m.sim_time_s = 0.15000000000000002;
      m.step_times_s = {ns(1), ns(123456789), ns(4'000'000'000)};  // 1 ns, 0.12 s, 4 s
      m.controller_time_s = m.step_times_s[0] + m.step_times_s[1] + m.step_times_s[2];
      m.planning_time_s = 2.5e-5;
      m.mean_speed_mps = 0.1 + 0.2;
      m.min_separation_m = std::numeric_limits<double>::infinity();
      m.min_static_clearance_m = -0.0;
      m.collision_speed_mps = 0.05;
      m.controller.steps = {1, 2, 0, 0};
      m.controller.counters = {{"escapes", 4}, {"stops", 0}};
      m.shield_checks = 3;
      m.shield_interventions = 1;
      m.shield_evasions = 1;
      m.replans = 2;
      m.replanning_time_s = 1e-3;
      r.records.push_back(rec);
    }
  }
  return r;
}

void write(const TempDir& dir, const ShardFiles& files) {
  writeFile(dir / kShardRecordsFile, files.records_json);
  writeFile(dir / kShardStepTimesFile, files.step_times);
}

TEST(EvaluationShard, ReadsBackEveryFieldExactly) {
  const TempDir dir;
  const eval::EvaluationResult a = partial();
  write(dir, shardFiles(a));
  const eval::EvaluationResult b = readShardFiles(dir.path());
  EXPECT_EQ(b.scenario, a.scenario);
  EXPECT_EQ(b.runs, a.runs);
  EXPECT_EQ(b.seed, a.seed);
  EXPECT_EQ(b.shard, a.shard);
  EXPECT_EQ(b.barn_score, a.barn_score);
  EXPECT_EQ(b.reacting_groups, a.reacting_groups);
  EXPECT_EQ(b.wall_time_s, a.wall_time_s);
  ASSERT_EQ(b.configs.size(), 2u);
  EXPECT_EQ(b.configs[1].planner, "astar");
  ASSERT_EQ(b.records.size(), a.records.size());
  for (std::size_t i = 0; i < a.records.size(); ++i) {
    const eval::RunRecord& x = a.records[i];
    const eval::RunRecord& y = b.records[i];
    EXPECT_EQ(y.run, x.run);
    EXPECT_EQ(y.run_seed, x.run_seed);
    EXPECT_EQ(y.config, x.config);
    EXPECT_EQ(y.start.y, x.start.y);
    EXPECT_EQ(y.start.yaw, x.start.yaw);
    EXPECT_EQ(y.goal, x.goal);
    EXPECT_EQ(std::isnan(y.optimal_time_s), std::isnan(x.optimal_time_s));
    if (!std::isnan(x.optimal_time_s)) EXPECT_EQ(y.optimal_time_s, x.optimal_time_s);
    EXPECT_EQ(y.run_time_s, x.run_time_s);
    EXPECT_EQ(y.setup_time_s, x.setup_time_s);
    const EpisodeMetrics& m = x.metrics;
    const EpisodeMetrics& n = y.metrics;
    EXPECT_EQ(n.outcome, m.outcome);
    EXPECT_EQ(n.steps, m.steps);
    EXPECT_EQ(n.sim_time_s, m.sim_time_s);
    EXPECT_EQ(n.step_times_s, m.step_times_s);  // to the bit
    EXPECT_EQ(n.controller_time_s, m.controller_time_s);
    EXPECT_EQ(n.mean_speed_mps, m.mean_speed_mps);
    EXPECT_EQ(n.min_separation_m, m.min_separation_m);  // inf
    EXPECT_TRUE(std::signbit(n.min_static_clearance_m));  // -0
    EXPECT_EQ(n.controller.steps, m.controller.steps);
    ASSERT_EQ(n.controller.counters.size(), 2u);
    EXPECT_EQ(n.controller.counter("escapes"), 4u);
    EXPECT_EQ(n.shield_evasions, m.shield_evasions);
    EXPECT_EQ(n.replans, m.replans);
    EXPECT_EQ(n.replanning_time_s, m.replanning_time_s);
  }
}

TEST(EvaluationShard, StepTimesTakeAboutThreeBytesAStep) {
  // LEB128 of nanoseconds: 1 ns is 1 byte, 123456789 ns 4 bytes, 4e9 ns 5 bytes; plus the
  // 8-byte magic and a 1-byte count per record: 8 + 4 * (1 + 1 + 4 + 5) = 52.
  EXPECT_EQ(shardFiles(partial()).step_times.size(), 52u);
}

TEST(EvaluationShard, AWholeResultIsNotAShard) {
  eval::EvaluationResult whole = partial();
  whole.shard.reset();
  EXPECT_THROW(shardFiles(whole), std::invalid_argument);
}

struct Damage {
  const char* name;
  std::string (*records)(std::string);
  std::string (*times)(std::string);
  const char* expected;
};

std::string same(std::string s) { return s; }
std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? s : s.replace(at, from.size(), to);
}

class EvaluationShardDamage : public ::testing::TestWithParam<Damage> {};

TEST_P(EvaluationShardDamage, IsAFormatErrorNamingTheFileAndField) {
  const TempDir dir;
  const ShardFiles files = shardFiles(partial());
  write(dir, {GetParam().records(files.records_json), GetParam().times(files.step_times)});
  const std::string msg = formatErrorOf([&] { readShardFiles(dir.path()); });
  EXPECT_THAT(msg, HasSubstr(GetParam().expected));
}

INSTANTIATE_TEST_SUITE_P(
    Files, EvaluationShardDamage,
    ::testing::Values(
        Damage{"NotJson", [](std::string) { return std::string("{\"format\": "); }, same,
               "records.json: byte"},
        Damage{"NumberOverflow",
               [](std::string s) { return replaced(s, "\"runs\": 4", "\"runs\": 1e3084"); },
               same, "records.json: not readable JSON"},
        Damage{"OtherFormat",
               [](std::string s) { return replaced(s, "ofnav-shard-records", "ofnav-model"); },
               same, "format: expected 'ofnav-shard-records', got 'ofnav-model'"},
        Damage{"UnknownOutcome",
               [](std::string s) { return replaced(s, "\"collision_dynamic\"", "\"crashed\""); },
               same, "records[0].outcome: unknown value 'crashed' (known: success"},
        Damage{"MissingField",
               [](std::string s) { return replaced(s, "\"sim_time_s\"", "\"sim_time\""); }, same,
               "records[0].sim_time_s: missing"},
        Damage{"BadNumber", [](std::string s) { return replaced(s, "\"inf\"", "\"huge\""); },
               same, "records[0].min_separation_m: expected a number"},
        Damage{"ConfigOutOfRange",
               [](std::string s) { return replaced(s, "\"config\": 1", "\"config\": 2"); }, same,
               "records[1].config: expected an index below 2, got 2"},
        Damage{"BadShard",
               [](std::string s) { return replaced(s, "\"index\": 1", "\"index\": 2"); }, same,
               "shard: expected 0 <= index < count, got 2/2"},
        Damage{"WrongMagic", same,
               [](std::string s) { return s.replace(0, 8, "OFNAVXX1"); },
               "step_times.bin: header: expected the magic OFNAVST1"},
        Damage{"CutShort", same, [](std::string s) { return s.substr(0, s.size() - 3); },
               "step_times.bin: record 3 (run 3, configuration 1): cut short at byte 49"},
        Damage{"TrailingBytes", same, [](std::string s) { return s + "x"; },
               "step_times.bin: byte 52: more bytes after the last record"},
        Damage{"CountMismatch",
               [](std::string s) { return replaced(s, "\"step_times\": 3", "\"step_times\": 2"); },
               same, "step_times.bin: record 0 (run 1, configuration 0): 3 step times, but "
                     "records.json says 2"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(EvaluationShard, MissingFilesAreFileAccessErrors) {
  const TempDir dir;
  EXPECT_THROW(readShardFiles(dir.path()), FileAccessError);
  writeFile(dir / kShardRecordsFile, shardFiles(partial()).records_json);
  const std::string msg = formatErrorOf([&] { readShardFiles(dir.path()); });
  EXPECT_THAT(msg, HasSubstr("step_times.bin"));
}

}  // namespace
}  // namespace ofnav::io
