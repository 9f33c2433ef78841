// loadMap: dispatch on the file extension.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "io_test_util.hpp"
#include "ofnav/io/format_error.hpp"
#include "ofnav/io/map_loader.hpp"
#include "ofnav/io/pgm.hpp"

namespace ofnav::io {
namespace {

using test::TempDir;
using test::writeFile;
using ::testing::AllOf;
using ::testing::HasSubstr;

const std::string kYaml =
    "image: m.pgm\nresolution: 0.25\norigin: [1, 2, 0]\nnegate: 0\n"
    "occupied_thresh: 0.65\nfree_thresh: 0.196\n";

TEST(MapLoader, YamlAndYmlAreRosMaps) {
  TempDir dir;
  writeFile(dir / "m.pgm", encodePgm(2, 1, {0, 254}));  // occupied, free
  for (const char* name : {"m.yaml", "m.yml", "M.YAML"}) {
    const OccupancyGrid g = loadMap(writeFile(dir / name, kYaml));
    EXPECT_EQ(g.resolution(), 0.25) << name;
    EXPECT_EQ(g.origin(), (Pose2{1, 2, 0})) << name;
    EXPECT_EQ(g.at(Cell{0, 0}), CellState::Occupied) << name;
    EXPECT_EQ(g.at(Cell{1, 0}), CellState::Free) << name;
  }
}

TEST(MapLoader, MapIsMovingAiAtOneMetrePerCell) {
  TempDir dir;
  const OccupancyGrid g =
      loadMap(writeFile(dir / "m.map", "type octile\nheight 2\nwidth 1\nmap\n@\n.\n"));
  EXPECT_EQ(g.resolution(), 1.0);
  EXPECT_EQ(g.origin(), Pose2{});
  EXPECT_EQ(g.at(Cell{0, 1}), CellState::Occupied);  // top row '@'
  EXPECT_EQ(g.at(Cell{0, 0}), CellState::Free);
}

TEST(MapLoader, UnknownOrMissingExtensionIsAFormatError) {
  TempDir dir;
  const auto txt = writeFile(dir / "m.txt", kYaml);
  try {
    loadMap(txt);
    FAIL() << "expected FormatError";
  } catch (const FormatError& e) {
    EXPECT_EQ(e.file(), txt);
    EXPECT_THAT(e.what(), AllOf(HasSubstr(txt.string()), HasSubstr("'.txt'")));
  }
  EXPECT_THROW(loadMap(writeFile(dir / "noext", kYaml)), FormatError);
}

TEST(MapLoader, ErrorsOfTheFormatsPassThrough) {
  TempDir dir;
  EXPECT_THROW(loadMap(dir / "absent.yaml"), FormatError);
  EXPECT_THROW(loadMap(dir / "absent.map"), FormatError);
}

}  // namespace
}  // namespace ofnav::io
