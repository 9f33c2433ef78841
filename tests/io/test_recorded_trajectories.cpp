// Reading ETH/UCY-style `frame_id track_id x y` files.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io_test_util.hpp"
#include "ofnav/io/recorded_trajectories.hpp"

using ofnav::io::FormatError;
using ofnav::io::loadRecordedTrajectories;
using ofnav::io::test::formatErrorOf;
using ofnav::io::test::TempDir;
using ofnav::io::test::writeFile;
using ::testing::HasSubstr;

TEST(RecordedTrajectories, TimesAreFramesFromTheFirstFrameTimesTheFramePeriod) {
  TempDir dir;
  // ETH-style: frame ids in steps of 10 at 0.04 s per frame id = 0.4 s per row; tabs and
  // spaces mixed, rows out of order, a blank line, no final newline.
  const auto file = writeFile(dir / "biwi.txt",
                              "780\t1\t8.46\t3.59\n"
                              "790 1 9.57 3.79\n"
                              "\n"
                              "800\t2\t1.0\t2.0\n"
                              "780\t2\t0.5\t2.0");
  const auto tracks = loadRecordedTrajectories(file, 0.04);
  ASSERT_EQ(tracks.size(), 2u);
  EXPECT_EQ(tracks[0].id, 1);
  ASSERT_EQ(tracks[0].samples.size(), 2u);
  EXPECT_DOUBLE_EQ(tracks[0].samples[0].t, 0.0);    // (780 - 780) * 0.04
  EXPECT_NEAR(tracks[0].samples[1].t, 0.4, 1e-12);  // (790 - 780) * 0.04
  EXPECT_DOUBLE_EQ(tracks[0].samples[1].position.x(), 9.57);
  EXPECT_EQ(tracks[1].id, 2);
  EXPECT_NEAR(tracks[1].samples[1].t, 0.8, 1e-12);  // sorted by time: 780, then 800
  EXPECT_DOUBLE_EQ(tracks[1].samples[0].position.x(), 0.5);
}

TEST(RecordedTrajectories, TransformApplies) {
  TempDir dir;
  const auto file = writeFile(dir / "t.txt", "0 1 1.0 0.0\n10 1 2.0 0.0\n");
  const ofnav::RecordedTransform tr{{10.0, 0.0}, 0.0, 0.5};
  const auto tracks = loadRecordedTrajectories(file, 0.1, tr);
  EXPECT_DOUBLE_EQ(tracks[0].samples[0].position.x(), 10.5);  // 10 + 0.5 * 1
  EXPECT_DOUBLE_EQ(tracks[0].samples[1].position.x(), 11.0);  // 10 + 0.5 * 2
}

TEST(RecordedTrajectories, ARowTheTransformTakesOutOfRangeIsNamed) {
  // Each row is finite, but offset 1e308 + 1e308 overflows to inf in the map frame.
  TempDir dir;
  const auto file = writeFile(dir / "t.txt", "0 1 -1e308 5\n10 1 1e308 5\n");
  const ofnav::RecordedTransform tr{{1e308, 0.0}, 0.0, 1.0};
  const std::string msg = formatErrorOf([&] { loadRecordedTrajectories(file, 0.1, tr); });
  EXPECT_THAT(msg, HasSubstr(file.string() + ": line 2: the row maps to t = 1 s, (x, y) = (inf, "
                                             "5) m in the map frame"));
}

TEST(RecordedTrajectories, BadInputNamesFileLineAndField) {
  TempDir dir;
  auto msg = formatErrorOf([&] {
    loadRecordedTrajectories(writeFile(dir / "a.txt", "0 1 1.0 0.0\n10 1 x 0.0\n"), 0.1);
  });
  EXPECT_THAT(msg, HasSubstr("a.txt"));
  EXPECT_THAT(msg, HasSubstr("line 2"));
  EXPECT_THAT(msg, HasSubstr("'x'"));
  msg =
      formatErrorOf([&] { loadRecordedTrajectories(writeFile(dir / "b.txt", "0 1 1.0\n"), 0.1); });
  EXPECT_THAT(msg, HasSubstr("line 1"));
  EXPECT_THAT(msg, HasSubstr("4 fields"));
  msg = formatErrorOf(
      [&] { loadRecordedTrajectories(writeFile(dir / "c.txt", "0 1.5 1 1\n"), 0.1); });
  EXPECT_THAT(msg, HasSubstr("track_id"));
  msg = formatErrorOf(
      [&] { loadRecordedTrajectories(writeFile(dir / "d.txt", "0 1 nan 1\n"), 0.1); });
  EXPECT_THAT(msg, HasSubstr("'nan'"));
  msg = formatErrorOf(
      [&] { loadRecordedTrajectories(writeFile(dir / "e.txt", "0 1 1 1\n0 1 2 2\n"), 0.1); });
  EXPECT_THAT(msg, HasSubstr("line 2"));
  EXPECT_THAT(msg, HasSubstr("same frame"));
  msg = formatErrorOf([&] { loadRecordedTrajectories(writeFile(dir / "f.txt", "\n\n"), 0.1); });
  EXPECT_THAT(msg, HasSubstr("no trajectory rows"));
  msg = formatErrorOf([&] { loadRecordedTrajectories(dir / "missing.txt", 0.1); });
  EXPECT_THAT(msg, HasSubstr("missing.txt"));
  EXPECT_THROW(loadRecordedTrajectories(writeFile(dir / "g.txt", "0 1 1 1\n"), 0.0),
               std::invalid_argument);
}
