// Moving AI .map and .scen files, written by hand in LF, CRLF and no-final-newline variants.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "io_test_util.hpp"
#include "ofnav/io/format_error.hpp"
#include "ofnav/io/moving_ai.hpp"

namespace ofnav::io {
namespace {

namespace fs = std::filesystem;
using test::formatErrorOf;
using test::TempDir;
using test::writeFile;
using ::testing::AllOf;
using ::testing::HasSubstr;

constexpr CellState F = CellState::Free;
constexpr CellState O = CellState::Occupied;

std::string crlf(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '\n') out += '\r';
    out += c;
  }
  return out;
}

// Lines 1-4 header, 5-7 rows. Moving AI y counts from the top.
const std::string kMap =
    "type octile\n"
    "height 3\n"
    "width 4\n"
    "map\n"
    ".@GT\n"   // y = 0 → grid row 2
    "S.O.\n"   // y = 1 → grid row 1
    "W..@\n";  // y = 2 → grid row 0

void expectSampleMap(const OccupancyGrid& g) {
  ASSERT_EQ(g.width(), 4);
  ASSERT_EQ(g.height(), 3);
  // Expected[y][x] in Moving AI coordinates: '.', 'G', 'S' free; '@', 'O', 'T', 'W' blocked.
  const CellState expected[3][4] = {
      {F, O, F, O},  // . @ G T
      {F, F, O, F},  // S . O .
      {O, F, F, O},  // W . . @
  };
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 4; ++x) {
      const Cell c = movingAiCell(x, y, 3);
      EXPECT_EQ(c, (Cell{x, 2 - y}));
      EXPECT_EQ(g.at(c), expected[y][x]) << "Moving AI (" << x << ", " << y << ")";
    }
  }
}

TEST(MovingAiMap, LoadsEveryCellWithRowsFlipped) {
  TempDir dir;
  const OccupancyGrid g = loadMovingAiMap(writeFile(dir / "m.map", kMap));
  expectSampleMap(g);
  // Spot checks in ofnav cells: top-left '.' is Cell{0, 2}; bottom-left 'W' is Cell{0, 0}.
  EXPECT_EQ(g.at(Cell{0, 2}), F);
  EXPECT_EQ(g.at(Cell{0, 0}), O);
  EXPECT_EQ(g.at(Cell{3, 2}), O);  // 'T' at (3, 0)
  EXPECT_EQ(g.resolution(), 1.0);
  EXPECT_EQ(g.origin(), Pose2{});
}

TEST(MovingAiMap, AcceptsCrlfAndMissingFinalNewline) {
  TempDir dir;
  expectSampleMap(loadMovingAiMap(writeFile(dir / "crlf.map", crlf(kMap))));
  const std::string no_newline = kMap.substr(0, kMap.size() - 1);
  expectSampleMap(loadMovingAiMap(writeFile(dir / "nonl.map", no_newline)));
  expectSampleMap(loadMovingAiMap(writeFile(dir / "both.map", crlf(no_newline))));
  // Trailing blank lines are harmless.
  expectSampleMap(loadMovingAiMap(writeFile(dir / "blank.map", kMap + "\n\r\n")));
}

TEST(MovingAiMap, ResolutionScalesCellsAndOriginIsZero) {
  TempDir dir;
  const OccupancyGrid g = loadMovingAiMap(writeFile(dir / "m.map", kMap), 0.5);
  EXPECT_EQ(g.resolution(), 0.5);
  EXPECT_EQ(g.origin(), Pose2{});
  // Cell (1, 2) centre: ((1 + 0.5) * 0.5, (2 + 0.5) * 0.5) = (0.75, 1.25).
  const Vec2 c = g.cellCenter(Cell{1, 2});
  EXPECT_DOUBLE_EQ(c.x(), 0.75);
  EXPECT_DOUBLE_EQ(c.y(), 1.25);
  EXPECT_THROW(loadMovingAiMap(dir / "m.map", 0.0), std::invalid_argument);
}

struct BadMapCase {
  const char* name;
  std::string content;
  std::vector<std::string> expected;
};

class BadMovingAiMap : public ::testing::TestWithParam<BadMapCase> {};

TEST_P(BadMovingAiMap, ThrowsFormatErrorNamingFileAndLine) {
  TempDir dir;
  const auto file = writeFile(dir / "bad.map", GetParam().content);
  const std::string msg = formatErrorOf([&] { loadMovingAiMap(file); });
  EXPECT_THAT(msg, HasSubstr(file.string()));
  for (const auto& s : GetParam().expected) EXPECT_THAT(msg, HasSubstr(s));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadMovingAiMap,
    ::testing::Values(
        // 'X' is row y = 1 (line 6), x = 2 (column 3).
        BadMapCase{"UnknownCharacter",
                   "type octile\nheight 3\nwidth 4\nmap\n.@GT\nS.X.\nW..@\n",
                   {"line 6, column 3", "'X'"}},
        BadMapCase{"SpaceInRow",
                   "type octile\nheight 1\nwidth 3\nmap\n. .\n",
                   {"line 5, column 2", "' '"}},
        BadMapCase{"ShortRow",
                   "type octile\nheight 3\nwidth 4\nmap\n.@GT\nS.O\nW..@\n",
                   {"line 6", "3 characters", "width 4"}},
        BadMapCase{"LongRow",
                   "type octile\nheight 3\nwidth 4\nmap\n.@GT.\nS.O.\nW..@\n",
                   {"line 5", "5 characters", "width 4"}},
        BadMapCase{"TooFewRows",
                   "type octile\nheight 3\nwidth 4\nmap\n.@GT\nS.O.\n",
                   {"line 7", "expected 3 map rows", "found only 2"}},
        BadMapCase{"TooManyRows",
                   "type octile\nheight 2\nwidth 4\nmap\n.@GT\nS.O.\nW..@\n",
                   {"line 7", "after the 2 map rows", "W..@"}},
        BadMapCase{"MissingWidth",
                   "type octile\nheight 3\nmap\n.@GT\n",
                   {"line 3", "missing header field 'width'"}},
        BadMapCase{"MissingType",
                   "height 1\nwidth 1\nmap\n.\n",
                   {"line 3", "missing header field 'type'"}},
        BadMapCase{"NonNumericHeight",
                   "type octile\nheight abc\nwidth 4\nmap\n",
                   {"line 2", "field 'height'", "'abc'"}},
        BadMapCase{"ZeroWidth",
                   "type octile\nheight 1\nwidth 0\nmap\n\n",
                   {"line 3", "field 'width'", "got 0"}},
        BadMapCase{"AbsurdHeight",
                   "type octile\nheight 99999999\nwidth 1\nmap\n.\n",
                   {"line 2", "field 'height'", "99999999"}},
        BadMapCase{"WrongType",
                   "type tile\nheight 1\nwidth 1\nmap\n.\n",
                   {"line 1", "type octile", "type tile"}},
        BadMapCase{"NoMapLine", "type octile\nheight 1\nwidth 1\n", {"line 4", "'map'"}},
        BadMapCase{"UnknownHeaderLine",
                   "type octile\nheight 1\nwidth 1\ndepth 3\nmap\n.\n",
                   {"line 4", "depth 3"}},
        BadMapCase{"Empty", "", {"line 1", "'map'"}}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(MovingAiMap, MissingFile) {
  TempDir dir;
  EXPECT_THAT(formatErrorOf([&] { loadMovingAiMap(dir / "none.map"); }),
              AllOf(HasSubstr("none.map"), HasSubstr("does not exist")));
}

// --- Scenarios ---------------------------------------------------------------------------------

const std::string kScen =
    "version 1\n"
    "0\tmaps/m.map\t4\t3\t0\t0\t3\t2\t4.24264069\n"
    "\n"  // blank lines are skipped, but still counted
    "1\tmaps/m.map\t4\t3\t1\t2\t2\t0\t2.41421356\n";

void expectSampleScenario(const std::vector<MovingAiQuery>& q) {
  ASSERT_EQ(q.size(), 2u);
  EXPECT_EQ(q[0].bucket, 0);
  EXPECT_EQ(q[0].map, "maps/m.map");
  EXPECT_EQ(q[0].map_width, 4);
  EXPECT_EQ(q[0].map_height, 3);
  EXPECT_EQ(q[0].start_x, 0);
  EXPECT_EQ(q[0].start_y, 0);
  EXPECT_EQ(q[0].goal_x, 3);
  EXPECT_EQ(q[0].goal_y, 2);
  EXPECT_DOUBLE_EQ(q[0].optimal_length, 4.24264069);
  EXPECT_EQ(q[0].line, 2);
  EXPECT_EQ(q[1].bucket, 1);
  EXPECT_EQ(q[1].start_x, 1);
  EXPECT_EQ(q[1].start_y, 2);
  EXPECT_EQ(q[1].goal_x, 2);
  EXPECT_EQ(q[1].goal_y, 0);
  EXPECT_DOUBLE_EQ(q[1].optimal_length, 2.41421356);
  EXPECT_EQ(q[1].line, 4);
}

TEST(MovingAiScenario, ParsesTabSeparatedQueriesWithLineNumbers) {
  TempDir dir;
  expectSampleScenario(loadMovingAiScenario(writeFile(dir / "m.map.scen", kScen)));
}

TEST(MovingAiScenario, AcceptsCrlfSpacesVersionOneDotZeroAndNoFinalNewline) {
  TempDir dir;
  expectSampleScenario(loadMovingAiScenario(writeFile(dir / "crlf.scen", crlf(kScen))));
  std::string spaced =
      "version 1.0\n"
      "0 maps/m.map  4 3 0 0 3 2 4.24264069\n"
      "   \n"
      "1 maps/m.map 4 3 1 2 2 0 2.41421356";
  expectSampleScenario(loadMovingAiScenario(writeFile(dir / "spaced.scen", spaced)));
}

TEST(MovingAiScenario, QueryCoordinatesMapToGridCells) {
  TempDir dir;
  const OccupancyGrid g = loadMovingAiMap(writeFile(dir / "m.map", kMap));
  const auto q = loadMovingAiScenario(writeFile(dir / "m.scen", kScen));
  // Query 0: start (0, 0) is the '.' at the top-left → Cell{0, 2}; goal (3, 2) is the '@' at the
  // bottom-right → Cell{3, 0}.
  EXPECT_EQ(movingAiCell(q[0].start_x, q[0].start_y, g.height()), (Cell{0, 2}));
  EXPECT_EQ(movingAiCell(q[0].goal_x, q[0].goal_y, g.height()), (Cell{3, 0}));
  EXPECT_EQ(g.at(Cell{0, 2}), F);
  EXPECT_EQ(g.at(Cell{3, 0}), O);
}

TEST(MovingAiScenario, EmptyScenarioIsJustTheHeader) {
  TempDir dir;
  EXPECT_TRUE(loadMovingAiScenario(writeFile(dir / "e.scen", "version 1\n")).empty());
}

struct BadScenCase {
  const char* name;
  std::string content;
  std::vector<std::string> expected;
};

class BadMovingAiScen : public ::testing::TestWithParam<BadScenCase> {};

TEST_P(BadMovingAiScen, ThrowsFormatErrorNamingLineFieldAndValue) {
  TempDir dir;
  const auto file = writeFile(dir / "bad.scen", GetParam().content);
  const std::string msg = formatErrorOf([&] { loadMovingAiScenario(file); });
  EXPECT_THAT(msg, HasSubstr(file.string()));
  for (const auto& s : GetParam().expected) EXPECT_THAT(msg, HasSubstr(s));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadMovingAiScen,
    ::testing::Values(
        BadScenCase{"MissingVersion", "0\tm.map\t4\t3\t0\t0\t3\t2\t4.2\n", {"line 1", "version 1"}},
        BadScenCase{"WrongVersion", "version 2\n", {"line 1", "'version 2'"}},
        BadScenCase{"Empty", "", {"line 1", "empty"}},
        BadScenCase{"TooFewFields",
                    "version 1\n0\tm.map\t4\t3\t0\t0\t3\t2\n",
                    {"line 2", "expected 9 fields", "got 8"}},
        BadScenCase{"TooManyFields",
                    "version 1\n0\tm.map\t4\t3\t0\t0\t3\t2\t4.2\t9\n",
                    {"line 2", "got 10"}},
        BadScenCase{"NonNumericStartX",
                    "version 1\n0\tm.map\t4\t3\tabc\t0\t3\t2\t4.2\n",
                    {"line 2", "field 'start_x'", "'abc'"}},
        BadScenCase{"FractionalGoalY",
                    "version 1\n0\tm.map\t4\t3\t0\t0\t3\t1.5\t4.2\n",
                    {"line 2", "field 'goal_y'", "'1.5'"}},
        BadScenCase{"NonNumericLength",
                    "version 1\n\n0\tm.map\t4\t3\t0\t0\t3\t2\tfar\n",
                    {"line 3", "field 'optimal_length'", "'far'"}},
        BadScenCase{"NegativeBucket",
                    "version 1\n-1\tm.map\t4\t3\t0\t0\t3\t2\t4.2\n",
                    {"line 2", "field 'bucket'", "-1"}},
        BadScenCase{"StartOutsideMap",
                    "version 1\n0\tm.map\t4\t3\t4\t0\t3\t2\t4.2\n",
                    {"line 2", "field 'start_x'", "4 is outside", "map_width 4"}},
        BadScenCase{"GoalOutsideMap",
                    "version 1\n0\tm.map\t4\t3\t0\t0\t3\t3\t4.2\n",
                    {"line 2", "field 'goal_y'", "map_height 3"}}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(MovingAiScenario, MissingFile) {
  TempDir dir;
  EXPECT_THAT(formatErrorOf([&] { loadMovingAiScenario(dir / "none.scen"); }),
              AllOf(HasSubstr("none.scen"), HasSubstr("does not exist")));
}

}  // namespace
}  // namespace ofnav::io
