// Every limit of ofnav/common/limits.hpp, hit through the loaders the CLI uses: each refusal is
// a FormatError naming the file and the limit, given before the memory it bounds is allocated
// (docs/robustness.md). Also YAML nested deeper than any parser stack should take.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "io_test_util.hpp"
#include "ofnav/common/limits.hpp"
#include "ofnav/io/map_loader.hpp"
#include "ofnav/io/moving_ai.hpp"
#include "ofnav/io/recorded_trajectories.hpp"
#include "ofnav/io/scenario_loader.hpp"

namespace ofnav::io {
namespace {

using test::formatErrorOf;
using test::TempDir;
using test::writeFile;
using ::testing::HasSubstr;

const std::string kRosYaml =
    "resolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\n"
    "free_thresh: 0.196\n";
const std::string kScenarioHead =
    "name: t\nmap: {generator: {kind: random, width_m: 10, height_m: 8, resolution: 0.1}}\n"
    "start_goal: {mode: fixed, start: [1, 1, 0], goal: [9, 7]}\n";

TEST(InputLimits, AFileLargerThanTheByteLimitIsRefusedBeforeItIsRead) {
  TempDir dir;
  const auto file = dir / "huge.map";
  // Sparse: 256 MiB + 1 byte on the file system's books, no data written.
  { std::ofstream(file, std::ios::binary); }
  std::filesystem::resize_file(file, kMaxInputFileBytes + 1);
  const std::string msg = formatErrorOf([&] { loadMap(file); });
  EXPECT_THAT(msg, HasSubstr(file.string() + ": "));
  EXPECT_THAT(msg, HasSubstr("larger than the limit of 268435456 bytes on an input file"));
}

TEST(InputLimits, ADeviceWithoutEndIsReadOnlyUpToTheByteLimit) {
  // /dev/zero has no size to check: the reader stops one block past the limit.
  TempDir dir;
  const std::string msg =
      formatErrorOf([&] { loadMap(writeFile(dir / "m.yaml", "image: /dev/zero\n" + kRosYaml)); });
  EXPECT_THAT(msg, HasSubstr("/dev/zero: larger than the limit of 268435456 bytes"));
}

TEST(InputLimits, AnImageHeaderClaimingMoreCellsThanTheLimitIsRefused) {
  TempDir dir;
  writeFile(dir / "m.yaml", "image: m.pgm\n" + kRosYaml);
  // 100000 x 100000 = 10^10 pixels, and 5793 x 5793 = 33,558,849: just over 2^25 = 33,554,432.
  for (const std::string side : {"100000", "5793"}) {
    writeFile(dir / "m.pgm", "P5\n" + side + " " + side + "\n255\n");
    const std::string msg = formatErrorOf([&] { loadMap(dir / "m.yaml"); });
    EXPECT_THAT(msg, HasSubstr("m.pgm: header: " + side + " x " + side +
                               " pixels exceeds the limit "
                               "of 33554432 pixels"));
  }
  // 5792 x 5792 = 33,547,264 is allowed, and then the missing pixel data is what is wrong.
  writeFile(dir / "m.pgm", "P5\n5792 5792\n255\n");
  EXPECT_THAT(formatErrorOf([&] { loadMap(dir / "m.yaml"); }), HasSubstr("truncated"));
}

TEST(InputLimits, AMovingAiHeaderClaimingAHugeGridIsRefusedBeforeTheRows) {
  TempDir dir;
  EXPECT_THAT(formatErrorOf([&] {
                loadMap(writeFile(dir / "a.map", "type octile\nheight 2000000000\nwidth 4\nmap\n"));
              }),
              HasSubstr("a.map: line 2: field 'height': must be in 1..65536, got 2000000000"));
  // Each side within its limit, the grid not: 65536 x 65536 = 2^32 cells.
  EXPECT_THAT(formatErrorOf([&] {
                loadMap(writeFile(dir / "b.map", "type octile\nheight 65536\nwidth 65536\nmap\n"));
              }),
              HasSubstr("b.map: line 4: height 65536 x width 65536 = 4294967296 cells exceeds "
                        "the limit of 33554432 cells"));
}

TEST(InputLimits, AGeneratedMapLargerThanTheCellLimitIsRefused) {
  TempDir dir;
  // 1000 m / 0.1 m squared: 10^8 cells.
  const std::string msg = formatErrorOf([&] {
    loadScenario(writeFile(dir / "s.yaml",
                           "name: t\nmap: {generator: {kind: random, width_m: 1000, height_m: "
                           "1000, resolution: 0.1}}\nstart_goal: {mode: fixed, start: [1, 1, 0], "
                           "goal: [9, 7]}\n"));
  });
  EXPECT_THAT(msg, HasSubstr("s.yaml: "));
  EXPECT_THAT(msg, HasSubstr("= 100000000 cells exceeds the limit of 33554432 cells"));
}

TEST(InputLimits, AScenarioMayNotAskForMoreStepsOrObstaclesThanTheLimits) {
  TempDir dir;
  EXPECT_THAT(formatErrorOf([&] {
                loadScenario(writeFile(dir / "a.yaml", kScenarioHead + "max_steps: 1000001\n"));
              }),
              HasSubstr("a.yaml: field 'max_steps' (line 4): '1000001' is outside the allowed "
                        "range [1, 1e+06]"));
  // Two groups within the per-group limit, 12000 discs together.
  const std::string group = "    model: random_walk\n    count: 6000\n    speed_mps: [0.2, 0.4]\n";
  EXPECT_THAT(formatErrorOf([&] {
                loadScenario(writeFile(dir / "b.yaml", kScenarioHead + "obstacles:\n  - name: a\n" +
                                                           group + "  - name: b\n" + group));
              }),
              HasSubstr("b.yaml: obstacles: 12000 obstacles in all exceed the limit of 10000"));
}

TEST(InputLimits, ARecordingWithMoreRowsThanTheLimitIsRefusedAtTheFirstRowTooMany) {
  TempDir dir;
  const auto file = dir / "t.txt";
  {
    std::ofstream out(file);
    for (std::size_t i = 0; i <= kMaxRecordedRows; ++i) out << i << " 1 0 0\n";
  }
  const std::string msg = formatErrorOf([&] { loadRecordedTrajectories(file, 0.4); });
  EXPECT_THAT(msg, HasSubstr("t.txt: line 4194305: more than 4194304 rows"));
}

TEST(InputLimits, YamlNestedTooDeepIsAFormatErrorNotAStackOverflow) {
  TempDir dir;
  // yaml-cpp stops at depth 2000 (its DepthGuard); 100,000 levels must be refused cleanly, and
  // 1,000 levels, which parse, must be refused for their type.
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  const std::string nested = std::string(1000, '[') + std::string(1000, ']');
  for (const std::string& doc : {deep, nested}) {
    const std::string s = formatErrorOf(
        [&] { loadScenario(writeFile(dir / "s.yaml", kScenarioHead + "dt: " + doc)); });
    EXPECT_THAT(s, HasSubstr("s.yaml: ")) << doc.size();
    const std::string m = formatErrorOf(
        [&] { loadMap(writeFile(dir / "m.yaml", "image: " + doc + "\n" + kRosYaml)); });
    EXPECT_THAT(m, HasSubstr("m.yaml: ")) << doc.size();
    const std::string k =
        formatErrorOf([&] { loadScenario(writeFile(dir / "k.yaml", "name: " + doc + "\n")); });
    EXPECT_THAT(k, HasSubstr("k.yaml: ")) << doc.size();
  }
}

}  // namespace
}  // namespace ofnav::io
