// ROS map_server maps: YAML metadata validation, Nav2's pixel → cell rules with PGM images
// (trinary / scale / raw, negate, exact threshold boundaries), origin and row order, and the
// atomic writer.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "io_test_util.hpp"
#include "ofnav/io/format_error.hpp"
#include "ofnav/io/pgm.hpp"
#include "ofnav/io/ros_map.hpp"

namespace ofnav::io {
namespace {

namespace fs = std::filesystem;
using test::formatErrorOf;
using test::TempDir;
using test::writeFile;
using ::testing::AllOf;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

constexpr CellState F = CellState::Free;
constexpr CellState O = CellState::Occupied;
constexpr CellState U = CellState::Unknown;

struct MapOptions {
  std::string mode = "trinary";
  std::string negate = "0";
  std::string occupied_thresh = "0.65";
  std::string free_thresh = "0.25";
  std::string resolution = "0.1";
  std::string origin = "[0.0, 0.0, 0.0]";
};

std::string yamlText(const std::string& image, const MapOptions& o) {
  return "image: " + image + "\nmode: " + o.mode + "\nresolution: " + o.resolution +
         "\norigin: " + o.origin + "\nnegate: " + o.negate +
         "\noccupied_thresh: " + o.occupied_thresh + "\nfree_thresh: " + o.free_thresh + "\n";
}

/// Writes a one-row 8-bit PGM with `pixels` and its YAML; returns the YAML path.
fs::path writeRowMap(const TempDir& dir, const std::vector<std::uint8_t>& pixels,
                     const MapOptions& o = {}) {
  writeFile(dir / "map.pgm", encodePgm(static_cast<int>(pixels.size()), 1, pixels));
  return writeFile(dir / "map.yaml", yamlText("map.pgm", o));
}

std::vector<CellState> row0(const OccupancyGrid& g) {
  std::vector<CellState> r;
  for (int x = 0; x < g.width(); ++x) r.push_back(g.at(Cell{x, 0}));
  return r;
}

// --- Metadata ---------------------------------------------------------------------------------

TEST(RosMapYaml, ReadsEveryField) {
  TempDir dir;
  const auto yaml = writeFile(dir / "m.yaml",
                              "image: maps/m.pgm\nmode: scale\nresolution: 0.05\n"
                              "origin: [-10.5, 2.25, 1.0]\nnegate: 1\n"
                              "occupied_thresh: 0.7\nfree_thresh: 0.2\n");
  const RosMapMetadata m = readRosMapYaml(yaml);
  // Relative image names are resolved against the YAML's folder.
  EXPECT_EQ(m.image, dir.path() / "maps/m.pgm");
  EXPECT_EQ(m.resolution, 0.05);
  EXPECT_EQ(m.origin, (Pose2{-10.5, 2.25, 1.0}));
  EXPECT_TRUE(m.negate);
  EXPECT_EQ(m.occupied_thresh, 0.7);
  EXPECT_EQ(m.free_thresh, 0.2);
  EXPECT_EQ(m.mode, RosMapMode::Scale);
}

TEST(RosMapYaml, ModeDefaultsToTrinaryAndAbsoluteImagePathsAreKept) {
  TempDir dir;
  const auto yaml = writeFile(dir / "m.yaml",
                              "image: /abs/elsewhere/m.png\nresolution: 1\norigin: [0, 0, 0]\n"
                              "negate: false\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const RosMapMetadata m = readRosMapYaml(yaml);
  EXPECT_EQ(m.image, fs::path("/abs/elsewhere/m.png"));
  EXPECT_EQ(m.mode, RosMapMode::Trinary);
  EXPECT_FALSE(m.negate);
  EXPECT_EQ(m.free_thresh, 0.196);
}

TEST(RosMapYaml, NegateAcceptsIntsAndBools) {
  TempDir dir;
  for (const auto& [text, expected] : std::vector<std::pair<std::string, bool>>{
           {"0", false}, {"1", true}, {"true", true}, {"false", false}, {"True", true}}) {
    MapOptions o;
    o.negate = text;
    const auto yaml = writeFile(dir / "m.yaml", yamlText("m.pgm", o));
    EXPECT_EQ(readRosMapYaml(yaml).negate, expected) << "negate: " << text;
  }
}

TEST(RosMapYaml, ReadsModesAndOrigin) {
  TempDir dir;
  MapOptions o;
  o.mode = "raw";
  o.origin = "[2.0, 3.0, 1.0]";
  const RosMapMetadata m = readRosMapYaml(writeFile(dir / "m.yaml", yamlText("m.pgm", o)));
  EXPECT_EQ(m.mode, RosMapMode::Raw);
  EXPECT_EQ(m.origin, (Pose2{2.0, 3.0, 1.0}));
}

// --- Pixel → cell: trinary ---------------------------------------------------------------------

TEST(RosMapTrinary, DefaultThresholdsOnEightBitGray) {
  TempDir dir;
  // occupied_thresh 0.65, free_thresh 0.25, occ = (255 - v) / 255:
  //  v=0   → occ = 1                    → occupied
  //  v=89  → occ = 166/255 = 0.65098 > 0.65 → occupied
  //  v=90  → occ = 165/255 = 0.64706    → unknown
  //  v=191 → occ =  64/255 = 0.25098    → unknown (not < 0.25)
  //  v=192 → occ =  63/255 = 0.24706 < 0.25 → free
  //  v=205 → occ =  50/255 = 0.19608    → free
  //  v=254 → occ =   1/255              → free
  //  v=255 → occ = 0                    → free
  const auto yaml = writeRowMap(dir, {0, 89, 90, 191, 192, 205, 254, 255});
  EXPECT_THAT(row0(loadRosMap(yaml)), ElementsAre(O, O, U, U, F, F, F, F));
}

TEST(RosMapTrinary, ThresholdsAreStrictAtTheirExactValues) {
  // Nav2 compares occupied_thresh < occ and occ < free_thresh (strict) — the ROS wiki's >= / <=
  // is not what the code does. These pixels hit the thresholds exactly in floating point:
  // (255 - 204) / 255 = 51/255 is one correctly rounded division of 1/5, i.e. the same double
  // as the literal 0.2; likewise 153/255 and 0.6.
  ASSERT_EQ((255.0 - 204.0) / 255.0, 0.2);
  ASSERT_EQ((255.0 - 102.0) / 255.0, 0.6);
  TempDir dir;
  MapOptions o;
  o.occupied_thresh = "0.6";
  o.free_thresh = "0.2";
  //  v=101 → occ = 154/255 = 0.60392 > 0.6 → occupied
  //  v=102 → occ = 153/255 = 0.6 exactly, not > 0.6 → unknown
  //  v=204 → occ =  51/255 = 0.2 exactly, not < 0.2 → unknown
  //  v=205 → occ =  50/255 = 0.19608 < 0.2 → free
  const auto yaml = writeRowMap(dir, {101, 102, 204, 205}, o);
  EXPECT_THAT(row0(loadRosMap(yaml)), ElementsAre(O, U, U, F));
}

TEST(RosMapTrinary, NonStandardMaxvalNormalisesByMaxval) {
  TempDir dir;
  // maxval 20: occ = (20 - v) / 20, exact boundaries at the default 0.65 / 0.25:
  //  v=6  → 14/20 = 0.7 > 0.65 → occupied
  //  v=7  → 13/20 = 0.65 exactly (13/20 rounds to the literal 0.65) → unknown
  //  v=15 →  5/20 = 0.25 exactly → not < 0.25 → unknown
  //  v=16 →  4/20 = 0.2 < 0.25 → free
  ASSERT_EQ(13.0 / 20.0, 0.65);
  writeFile(dir / "map.pgm", "P2 4 1 20\n6 7 15 16\n");
  const auto yaml = writeFile(dir / "map.yaml", yamlText("map.pgm", {}));
  EXPECT_THAT(row0(loadRosMap(yaml)), ElementsAre(O, U, U, F));
}

TEST(RosMapTrinary, SixteenBitPgm) {
  TempDir dir;
  // maxval 65535, big-endian: 0x0000 → occ 1 → occupied; 0xFFFF → occ 0 → free;
  // 0x8000 = 32768 → occ = 32767/65535 = 0.49999 → unknown.
  writeFile(dir / "map.pgm", std::string("P5 3 1 65535\n") + std::string("\x00\x00", 2) +
                                 "\xff\xff" + std::string("\x80\x00", 2));
  const auto yaml = writeFile(dir / "map.yaml", yamlText("map.pgm", {}));
  EXPECT_THAT(row0(loadRosMap(yaml)), ElementsAre(O, F, U));
}

TEST(RosMapTrinary, NegateSwapsDarkAndLight) {
  TempDir dir;
  MapOptions o;
  o.negate = "1";
  o.free_thresh = "0.2";
  // negate: occ = shade = v / 255:
  //  v=255 → 1 → occupied;  v=0 → 0 → free;  v=102 → 0.4 → unknown;
  //  v=51  → 51/255 = 0.2 exactly → not < 0.2 → unknown;  v=50 → 0.196 → free
  const auto yaml = writeRowMap(dir, {255, 0, 102, 51, 50}, o);
  EXPECT_THAT(row0(loadRosMap(yaml)), ElementsAre(O, F, U, U, F));

  o.negate = "true";  // the bool spelling means the same
  writeFile(dir / "map.yaml", yamlText("map.pgm", o));
  EXPECT_THAT(row0(loadRosMap(yaml)), ElementsAre(O, F, U, U, F));
}

// --- Scale and raw -----------------------------------------------------------------------------

TEST(RosMapScale, GrayWithoutAlphaUsesTheSameStrictThresholds) {
  TempDir dir;
  MapOptions o;
  o.mode = "scale";
  // Same occ as trinary without alpha. Between the thresholds Nav2 writes a scaled value in
  // 1..99, which the tri-state grid stores as unknown:
  //  v=89 → 0.65098 → occupied;  v=90 → 0.64706 → unknown (Nav2: 99);
  //  v=128 → 127/255 = 0.498 → unknown (Nav2: 62);
  //  v=191 → 0.25098 → unknown (Nav2: rint(0.245) = 0, which its int8 grid reads as free; we
  //  keep every in-between pixel unknown);  v=192 → 0.24706 → free
  const auto yaml = writeRowMap(dir, {89, 90, 128, 191, 192}, o);
  EXPECT_THAT(row0(loadRosMap(yaml)), ElementsAre(O, U, U, U, F));
}

TEST(RosMapRaw, PixelValueIsAnOccupancyPercentage) {
  TempDir dir;
  MapOptions o;
  o.mode = "raw";
  // raw: v = round(shade * 255) = the 8-bit gray value; 0..100 is a percentage p = v / 100,
  // classified with the strict thresholds 0.65 / 0.25; above 100 is unknown:
  //  v=0   → 0.00 → free;      v=24 → 0.24 → free;
  //  v=25  → 0.25 exactly (25/100 == 0.25) → unknown;
  //  v=65  → 0.65 exactly (65/100 rounds to the literal 0.65) → unknown;
  //  v=66  → 0.66 → occupied;  v=100 → 1.00 → occupied;
  //  v=101 → not a percentage → unknown;  v=255 → unknown
  ASSERT_EQ(65.0 / 100.0, 0.65);
  const auto yaml = writeRowMap(dir, {0, 24, 25, 65, 66, 100, 101, 255}, o);
  const std::vector<CellState> expected{F, F, U, U, O, O, U, U};
  EXPECT_EQ(row0(loadRosMap(yaml)), expected);

  // Like Nav2, raw reads the shade directly, so negate changes nothing.
  o.negate = "1";
  writeFile(yaml, yamlText("map.pgm", o));
  EXPECT_EQ(row0(loadRosMap(yaml)), expected);
}

// --- Geometry ----------------------------------------------------------------------------------

TEST(RosMapGeometry, ImageTopRowIsGridTopRow) {
  TempDir dir;
  // 2 x 3 image, top row first:
  //   y=0:   0 254    → grid row 2: O F
  //   y=1: 254 254    → grid row 1: F F
  //   y=2: 205   0    → grid row 0: U O
  // with the writer's free_thresh 0.196, so that 205 (occ 50/255 = 0.19608) is unknown.
  MapOptions o;
  o.free_thresh = "0.196";
  writeFile(dir / "map.pgm", encodePgm(2, 3, {0, 254, 254, 254, 205, 0}));
  const OccupancyGrid g = loadRosMap(writeFile(dir / "map.yaml", yamlText("map.pgm", o)));
  ASSERT_EQ(g.width(), 2);
  ASSERT_EQ(g.height(), 3);
  EXPECT_EQ(g.at(Cell{0, 2}), O);
  EXPECT_EQ(g.at(Cell{1, 2}), F);
  EXPECT_EQ(g.at(Cell{0, 1}), F);
  EXPECT_EQ(g.at(Cell{1, 1}), F);
  EXPECT_EQ(g.at(Cell{0, 0}), U);
  EXPECT_EQ(g.at(Cell{1, 0}), O);
}

TEST(RosMapGeometry, ResolutionAndOriginWithNonzeroYaw) {
  TempDir dir;
  MapOptions o;
  o.resolution = "0.1";
  o.origin = "[2.0, 3.0, 1.0]";  // as in Nav2's own test map
  writeFile(dir / "map.pgm", encodePgm(3, 2, std::vector<std::uint8_t>(6, 254)));
  const OccupancyGrid g = loadRosMap(writeFile(dir / "map.yaml", yamlText("map.pgm", o)));
  EXPECT_EQ(g.resolution(), 0.1);
  EXPECT_EQ(g.origin(), (Pose2{2.0, 3.0, 1.0}));
  // Centre of cell (1, 0): (u, v) = (1.5, 0.5) * 0.1 = (0.15, 0.05) in the map frame, rotated
  // by yaw 1 (cos 1 = 0.5403023058681398, sin 1 = 0.8414709848078965):
  //   x = 2 + 0.15 cos1 - 0.05 sin1 = 2 + 0.0810453 - 0.0420735 = 2.0389718
  //   y = 3 + 0.15 sin1 + 0.05 cos1 = 3 + 0.1262206 + 0.0270151 = 3.1532358
  const Vec2 c = g.cellCenter(Cell{1, 0});
  EXPECT_NEAR(c.x(), 2.038971796639826, 1e-12);
  EXPECT_NEAR(c.y(), 3.1532357630145915, 1e-12);
  // Cell (2, 1): (u, v) = (0.25, 0.15):
  //   x = 2 + 0.25 cos1 - 0.15 sin1 = 2.0088549,  y = 3 + 0.25 sin1 + 0.15 cos1 = 3.2914131
  const Vec2 d = g.cellCenter(Cell{2, 1});
  EXPECT_NEAR(d.x(), 2.0088549287458504, 1e-12);
  EXPECT_NEAR(d.y(), 3.291413092082195, 1e-12);
}

// --- Bad input ---------------------------------------------------------------------------------

struct BadYamlCase {
  const char* name;
  std::string yaml;
  std::vector<std::string> expected;  // substrings of the message besides the YAML's path
};

const std::string kValidTail =
    "mode: trinary\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.25\n";

class BadRosYaml : public ::testing::TestWithParam<BadYamlCase> {};

TEST_P(BadRosYaml, ThrowsFormatErrorNamingFileFieldAndValue) {
  TempDir dir;
  writeFile(dir / "map.pgm", encodePgm(1, 1, {254}));
  const auto yaml = writeFile(dir / "bad.yaml", GetParam().yaml);
  const std::string msg = formatErrorOf([&] { readRosMapYaml(yaml); });
  EXPECT_THAT(msg, HasSubstr(yaml.string()));
  for (const auto& s : GetParam().expected) EXPECT_THAT(msg, HasSubstr(s));
  EXPECT_EQ(formatErrorOf([&] { loadRosMap(yaml); }), msg);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadRosYaml,
    ::testing::Values(
        BadYamlCase{"NonNumericResolution",
                    "image: map.pgm\nresolution: abc\norigin: [0, 0, 0]\n" + kValidTail,
                    {"field 'resolution' (line 2)", "'abc'"}},
        BadYamlCase{"NanResolution",
                    "image: map.pgm\nresolution: .nan\norigin: [0, 0, 0]\n" + kValidTail,
                    {"field 'resolution' (line 2)", "NaN", "'.nan'"}},
        BadYamlCase{"InfiniteResolution",
                    "image: map.pgm\nresolution: .inf\norigin: [0, 0, 0]\n" + kValidTail,
                    {"field 'resolution'", "'.inf'"}},
        BadYamlCase{"ZeroResolution",
                    "image: map.pgm\nresolution: 0\norigin: [0, 0, 0]\n" + kValidTail,
                    {"field 'resolution' (line 2)", "(0, 1000]", "'0'"}},
        BadYamlCase{"HugeResolution",
                    "image: map.pgm\nresolution: 1e308\norigin: [0, 0, 0]\n" + kValidTail,
                    {"field 'resolution' (line 2)", "(0, 1000]", "'1e308'"}},
        BadYamlCase{"HugeOrigin",
                    "image: map.pgm\nresolution: 0.1\norigin: [1e308, 0, 0]\n" + kValidTail,
                    {"field 'origin' (line 3)", "within 1e9 m", "[1e308, 0, 0]"}},
        BadYamlCase{"NegativeResolution",
                    "image: map.pgm\nresolution: -0.05\norigin: [0, 0, 0]\n" + kValidTail,
                    {"field 'resolution'", "'-0.05'"}},
        BadYamlCase{"SequenceResolution",
                    "image: map.pgm\nresolution: [0.05]\norigin: [0, 0, 0]\n" + kValidTail,
                    {"field 'resolution'", "[0.05]"}},
        BadYamlCase{"EmptyResolution",
                    "image: map.pgm\nresolution:\norigin: [0, 0, 0]\n" + kValidTail,
                    {"field 'resolution'", "null"}},
        BadYamlCase{"OriginWithTwoElements",
                    "image: map.pgm\nresolution: 0.1\norigin: [1, 2]\n" + kValidTail,
                    {"field 'origin' (line 3)", "exactly 3", "[1, 2]"}},
        BadYamlCase{"OriginWithFourElements",
                    "image: map.pgm\nresolution: 0.1\norigin: [1, 2, 3, 4]\n" + kValidTail,
                    {"field 'origin'", "[1, 2, 3, 4]"}},
        BadYamlCase{"OriginScalar",
                    "image: map.pgm\nresolution: 0.1\norigin: 5\n" + kValidTail,
                    {"field 'origin'", "'5'"}},
        BadYamlCase{"OriginNonNumeric",
                    "image: map.pgm\nresolution: 0.1\norigin: [0, x, 0]\n" + kValidTail,
                    {"field 'origin'", "'x'", "[0, x, 0]"}},
        BadYamlCase{"OriginNan",
                    "image: map.pgm\nresolution: 0.1\norigin: [0, 0, .nan]\n" + kValidTail,
                    {"field 'origin' (line 3)", "NaN"}},
        BadYamlCase{"OccupiedAboveOne",
                    "image: map.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\n"
                    "occupied_thresh: 1.5\nfree_thresh: 0.25\n",
                    {"field 'occupied_thresh' (line 5)", "[0, 1]", "'1.5'"}},
        BadYamlCase{"FreeBelowZero",
                    "image: map.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\n"
                    "occupied_thresh: 0.65\nfree_thresh: -0.1\n",
                    {"field 'free_thresh' (line 6)", "[0, 1]", "'-0.1'"}},
        BadYamlCase{"FreeAboveOccupied",
                    "image: map.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\n"
                    "occupied_thresh: 0.65\nfree_thresh: 0.7\n",
                    {"field 'free_thresh' (line 6)", "occupied_thresh (0.65)", "'0.7'"}},
        BadYamlCase{"FreeEqualsOccupied",
                    "image: map.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\n"
                    "occupied_thresh: 0.5\nfree_thresh: 0.5\n",
                    {"field 'free_thresh'", "less than occupied_thresh", "'0.5'"}},
        BadYamlCase{"NanThreshold",
                    "image: map.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\n"
                    "occupied_thresh: .NaN\nfree_thresh: 0.25\n",
                    {"field 'occupied_thresh'", "NaN"}},
        BadYamlCase{
            "UnknownKey",
            "image: map.pgm\nresolution: 0.1\norigin: [0, 0, 0]\ncolour: red\n" + kValidTail,
            {"field 'colour' (line 4)", "unknown key 'colour'"}},
        BadYamlCase{
            "DuplicateKey",
            "image: map.pgm\nresolution: 0.1\nresolution: 0.2\norigin: [0, 0, 0]\n" + kValidTail,
            {"field 'resolution' (line 3)", "duplicate"}},
        BadYamlCase{"MissingImage",
                    "resolution: 0.1\norigin: [0, 0, 0]\n" + kValidTail,
                    {"field 'image'", "missing"}},
        BadYamlCase{"MissingFreeThresh",
                    "image: map.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\n"
                    "occupied_thresh: 0.65\n",
                    {"field 'free_thresh'", "missing"}},
        BadYamlCase{"EmptyImageName",
                    "image: ''\nresolution: 0.1\norigin: [0, 0, 0]\n" + kValidTail,
                    {"field 'image' (line 1)", "empty"}},
        BadYamlCase{"NegateTwo",
                    "image: map.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 2\n"
                    "occupied_thresh: 0.65\nfree_thresh: 0.25\n",
                    {"field 'negate' (line 4)", "'2'"}},
        BadYamlCase{"NegateWord",
                    "image: map.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: maybe\n"
                    "occupied_thresh: 0.65\nfree_thresh: 0.25\n",
                    {"field 'negate'", "'maybe'"}},
        BadYamlCase{"UnknownMode",
                    "image: map.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nmode: fancy\nnegate: 0\n"
                    "occupied_thresh: 0.65\nfree_thresh: 0.25\n",
                    {"field 'mode' (line 4)", "trinary, scale or raw", "'fancy'"}},
        BadYamlCase{"SyntaxError",
                    "image: map.pgm\nresolution: [0.1\norigin: [0, 0, 0]\n",
                    {"line ", "invalid YAML"}},
        BadYamlCase{
            "UndefinedAlias", "image: *nowhere\nresolution: 0.1\n", {"line 1", "invalid YAML"}},
        BadYamlCase{"EmptyDocument", "", {"mapping", "empty document"}},
        BadYamlCase{"TopLevelSequence", "- 1\n- 2\n", {"mapping", "[1, 2]"}}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(RosMapErrors, MissingYamlFile) {
  TempDir dir;
  const fs::path yaml = dir / "absent.yaml";
  EXPECT_THAT(formatErrorOf([&] { loadRosMap(yaml); }),
              AllOf(HasSubstr(yaml.string()), HasSubstr("does not exist")));
}

TEST(RosMapErrors, MissingImageNamesYamlAndImage) {
  TempDir dir;
  const auto yaml = writeFile(dir / "map.yaml", yamlText("nothere.pgm", {}));
  EXPECT_THAT(formatErrorOf([&] { loadRosMap(yaml); }),
              AllOf(HasSubstr(yaml.string()), HasSubstr("field 'image'"),
                    HasSubstr((dir / "nothere.pgm").string()), HasSubstr("does not exist")));
}

TEST(RosMapErrors, CorruptImageNamesYamlImageAndProblem) {
  TempDir dir;
  writeFile(dir / "map.pgm", "P5 4 4 255\n\x01\x02");  // 16 bytes needed, 2 present
  const auto yaml = writeFile(dir / "map.yaml", yamlText("map.pgm", {}));
  EXPECT_THAT(formatErrorOf([&] { loadRosMap(yaml); }),
              AllOf(HasSubstr(yaml.string()), HasSubstr((dir / "map.pgm").string()),
                    HasSubstr("truncated")));

  writeFile(dir / "map.pgm", "JUNKJUNK");
  EXPECT_THAT(formatErrorOf([&] { loadRosMap(yaml); }),
              AllOf(HasSubstr((dir / "map.pgm").string()), HasSubstr("JUNKJUNK")));
}

// --- Writer ------------------------------------------------------------------------------------

OccupancyGrid sampleGrid(Pose2 origin) {
  // 4 x 3, every state in several places.
  OccupancyGrid g(4, 3, 0.05, origin, CellState::Free);
  g.set(Cell{0, 0}, O);
  g.set(Cell{3, 0}, U);
  g.set(Cell{1, 1}, O);
  g.set(Cell{2, 1}, U);
  g.set(Cell{0, 2}, U);
  g.set(Cell{3, 2}, O);
  return g;
}

TEST(RosMapWriter, RoundTripKeepsCellsResolutionAndOrigin) {
  TempDir dir;
  // 0.1 + 0.2 = 0.30000000000000004 needs 17 digits: checks shortest round-trip printing.
  const Pose2 origin{-10.5, 3.125, 0.1 + 0.2};
  const OccupancyGrid g = sampleGrid(origin);
  const fs::path yaml = dir / "saved.yaml";
  saveRosMap(g, yaml);

  ASSERT_TRUE(fs::exists(dir / "saved.pgm"));
  const std::string text = test::readFile(yaml);
  EXPECT_THAT(text, HasSubstr("image: saved.pgm\n"));
  EXPECT_THAT(text, HasSubstr("mode: trinary\n"));
  EXPECT_THAT(text, HasSubstr("resolution: 0.05\n"));
  EXPECT_THAT(text, HasSubstr("origin: [-10.5, 3.125, 0.30000000000000004]\n"));
  EXPECT_THAT(text, HasSubstr("negate: 0\n"));
  EXPECT_THAT(text, HasSubstr("occupied_thresh: 0.65\n"));
  EXPECT_THAT(text, HasSubstr("free_thresh: 0.196\n"));

  const OccupancyGrid back = loadRosMap(yaml);
  EXPECT_EQ(back.width(), g.width());
  EXPECT_EQ(back.height(), g.height());
  EXPECT_EQ(back.resolution(), g.resolution());
  EXPECT_EQ(back.origin(), origin);
  EXPECT_TRUE(
      std::equal(back.cells().begin(), back.cells().end(), g.cells().begin(), g.cells().end()));
  // No temporaries left next to the output.
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir.path())) names.push_back(e.path().filename());
  EXPECT_THAT(names, ::testing::UnorderedElementsAre("saved.yaml", "saved.pgm"));
}

TEST(RosMapWriter, PgmUsesNav2ValuesTopRowFirst) {
  TempDir dir;
  saveRosMap(sampleGrid({}), dir / "m.yaml");
  // Grid rows, bottom (0) to top (2):  row 0: O F F U;  row 1: F O U F;  row 2: U F F O.
  // Written top row first with occupied 0, free 254, unknown 205.
  const RasterImage img = readPgm(dir / "m.pgm");
  EXPECT_EQ(test::readFile(dir / "m.pgm").substr(0, 11), "P5\n4 3\n255\n");
  EXPECT_THAT(img.samples, ElementsAre(205, 254, 254, 0,  //
                                       254, 0, 205, 254,  //
                                       0, 254, 254, 205));
}

TEST(RosMapWriter, ReadsBackUnknownAsUnknown) {
  // 205 → occ = 50/255 = 0.19608 > free_thresh 0.196, so not free; < 0.65, so not occupied.
  TempDir dir;
  OccupancyGrid g(1, 1, 1.0, {}, U);
  saveRosMap(g, dir / "u.yaml");
  EXPECT_EQ(loadRosMap(dir / "u.yaml").at(Cell{0, 0}), U);
}

TEST(RosMapWriter, OverwritesExistingFiles) {
  TempDir dir;
  saveRosMap(OccupancyGrid(2, 2, 1.0, {}, O), dir / "m.yaml");
  saveRosMap(OccupancyGrid(3, 1, 0.5, {1, 2, 0}, F), dir / "m.yaml");
  const OccupancyGrid back = loadRosMap(dir / "m.yaml");
  EXPECT_EQ(back.width(), 3);
  EXPECT_EQ(back.counts().free, 3u);
}

TEST(RosMapWriter, NonExistentFolderLeavesNothingBehind) {
  TempDir dir;
  const fs::path yaml = dir / "no" / "such" / "folder" / "m.yaml";
  EXPECT_THAT(formatErrorOf([&] { saveRosMap(sampleGrid({}), yaml); }),
              AllOf(HasSubstr(yaml.string()), HasSubstr("does not exist")));
  EXPECT_FALSE(fs::exists(dir / "no"));
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

TEST(RosMapWriter, RequiresYamlExtension) {
  TempDir dir;
  EXPECT_THAT(formatErrorOf([&] { saveRosMap(sampleGrid({}), dir / "m.yml"); }),
              AllOf(HasSubstr("m.yml"), HasSubstr(".yaml"), HasSubstr("'.yml'")));
  EXPECT_THAT(formatErrorOf([&] { saveRosMap(sampleGrid({}), dir / "m"); }), HasSubstr(".yaml"));
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

TEST(RosMapWriter, QuotesImageNamesYamlWouldMisread) {
  TempDir dir;
  const fs::path yaml = dir / "my map: #1.yaml";
  saveRosMap(sampleGrid({}), yaml);
  EXPECT_THAT(test::readFile(yaml), HasSubstr("image: \"my map: #1.pgm\"\n"));
  EXPECT_EQ(loadRosMap(yaml).counts().occupied, 3u);
}

TEST(RosMapWriter, FailedSaveThenSaveLeavesOnlyTheOutputs) {
  TempDir dir;
  EXPECT_THROW(saveRosMap(sampleGrid({}), dir / "x.txt"), FormatError);
  saveRosMap(sampleGrid({}), dir / "x.yaml");
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir.path())) names.push_back(e.path().filename());
  EXPECT_THAT(names, ::testing::UnorderedElementsAre("x.yaml", "x.pgm"));
}

}  // namespace
}  // namespace ofnav::io
