// PGM reading (P5 and P2, 8 and 16 bit), the P5 encoder, and magic-byte dispatch in readImage.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "io_test_util.hpp"
#include "ofnav/io/format_error.hpp"
#include "ofnav/io/pgm.hpp"

namespace ofnav::io {
namespace {

using test::formatErrorOf;
using test::TempDir;
using test::writeFile;
using ::testing::AllOf;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

std::string bytes(std::initializer_list<int> values) {
  std::string s;
  for (int v : values) s += static_cast<char>(v);
  return s;
}

// Runs `fn` expecting a FormatError and returns its message (empty, with a failure, if none).

TEST(Pgm, ReadsBinaryP5WithCommentsEverywhereInTheHeader) {
  TempDir dir;
  const auto file = writeFile(dir / "a.pgm",
                              "P5 # magic\n# a full-line comment\n3 # width\n2\n"
                              "# before maxval\n255\n" +
                                  bytes({0, 1, 2, 253, 254, 255}));
  const RasterImage img = readPgm(file);
  EXPECT_EQ(img.width, 3);
  EXPECT_EQ(img.height, 2);
  EXPECT_EQ(img.channels, 1);
  EXPECT_EQ(img.max_value, 255u);
  EXPECT_FALSE(img.hasAlpha());
  // Row-major, top row first, exactly as stored.
  EXPECT_THAT(img.samples, ElementsAre(0, 1, 2, 253, 254, 255));
  EXPECT_EQ(img.sample(2, 0, 0), 2);
  EXPECT_EQ(img.sample(0, 1, 0), 253);
}

TEST(Pgm, ReadsAsciiP2WithArbitraryWhitespaceAndSmallMaxval) {
  TempDir dir;
  const auto file =
      writeFile(dir / "a.pgm", "P2\n# made by hand\n2 3\n15\n0  15\n\t7 8 # comment\n1\r\n2");
  const RasterImage img = readPgm(file);
  EXPECT_EQ(img.width, 2);
  EXPECT_EQ(img.height, 3);
  EXPECT_EQ(img.max_value, 15u);  // kept, so callers normalise by 15, not 255
  EXPECT_THAT(img.samples, ElementsAre(0, 15, 7, 8, 1, 2));
}

TEST(Pgm, Reads16BitP5AsBigEndian) {
  TempDir dir;
  // 0x0102 = 258, 0xFFFF = 65535, 0x1000 = 4096 — big-endian: high byte first.
  const auto file =
      writeFile(dir / "a.pgm", "P5\n3 1\n65535\n" + bytes({0x01, 0x02, 0xff, 0xff, 0x10, 0x00}));
  const RasterImage img = readPgm(file);
  EXPECT_EQ(img.max_value, 65535u);
  EXPECT_THAT(img.samples, ElementsAre(258, 65535, 4096));
}

TEST(Pgm, MaxvalAbove255MeansTwoBytesPerSample) {
  TempDir dir;
  // maxval 1000 > 255, so two bytes per sample: 0x03E8 = 1000, 0x0000 = 0.
  const auto file = writeFile(dir / "a.pgm", "P5 2 1 1000\n" + bytes({0x03, 0xe8, 0x00, 0x00}));
  const RasterImage img = readPgm(file);
  EXPECT_EQ(img.max_value, 1000u);
  EXPECT_THAT(img.samples, ElementsAre(1000, 0));
}

TEST(Pgm, Reads16BitP2) {
  TempDir dir;
  const auto file = writeFile(dir / "a.pgm", "P2 2 1 65535 65535 300\n");
  EXPECT_THAT(readPgm(file).samples, ElementsAre(65535, 300));
}

TEST(Pgm, TrailingBytesAfterABinaryRasterAreIgnored) {
  TempDir dir;
  // Netpbm files may hold several images back to back; we read the first.
  const auto file = writeFile(dir / "a.pgm", "P5 1 1 255\n" + bytes({7, 10}));
  EXPECT_THAT(readPgm(file).samples, ElementsAre(7));
}

TEST(Pgm, EncodePgmWritesP5HeaderAndRawBytes) {
  const std::string pgm = encodePgm(2, 2, {0, 205, 254, 255});
  EXPECT_EQ(pgm, "P5\n2 2\n255\n" + bytes({0, 205, 254, 255}));
  TempDir dir;
  const RasterImage img = readPgm(writeFile(dir / "e.pgm", pgm));
  EXPECT_EQ(img.width, 2);
  EXPECT_EQ(img.height, 2);
  EXPECT_THAT(img.samples, ElementsAre(0, 205, 254, 255));
}

TEST(Pgm, EncodePgmRejectsInconsistentSizes) {
  EXPECT_THROW(encodePgm(2, 2, {0, 1, 2}), std::invalid_argument);
  EXPECT_THROW(encodePgm(0, 2, {}), std::invalid_argument);
}

struct BadPgmCase {
  const char* name;
  std::string content;
  std::vector<std::string> expected;  // substrings of the message, besides the file name
};

class BadPgm : public ::testing::TestWithParam<BadPgmCase> {};

TEST_P(BadPgm, ThrowsFormatErrorNamingFileAndProblem) {
  TempDir dir;
  const auto file = writeFile(dir / "bad.pgm", GetParam().content);
  const std::string msg = formatErrorOf([&] { readPgm(file); });
  EXPECT_THAT(msg, HasSubstr(file.string()));
  for (const auto& s : GetParam().expected) EXPECT_THAT(msg, HasSubstr(s));
  // readImage dispatches to the same decoder and must report the same problem.
  EXPECT_EQ(formatErrorOf([&] { readImage(file); }), msg);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadPgm,
    ::testing::Values(
        BadPgmCase{"ColourPpm", "P6 1 1 255\n" + bytes({1, 2, 3}), {"header", "'P6'", "P5"}},
        BadPgmCase{"BitmapPbm", "P1 1 1\n1\n", {"header", "'P1'"}},
        BadPgmCase{"MagicNotFollowedBySpace", "P5x 1 1 255\n", {"header", "bad magic", "P5x"}},
        BadPgmCase{"ZeroWidth", "P5 0 2 255\n", {"header field 'width'", "got 0"}},
        BadPgmCase{"ZeroHeight", "P2 2 0 255\n", {"header field 'height'", "got 0"}},
        BadPgmCase{"NonNumericWidth", "P5 abc 2 255\n", {"header field 'width'", "'abc'"}},
        BadPgmCase{"NegativeHeight", "P5 2 -3 255\n", {"header field 'height'", "'-3'"}},
        BadPgmCase{"NonNumericMaxval", "P5 2 2 2.5\n", {"header field 'maxval'", "'2.5'"}},
        BadPgmCase{"ZeroMaxval", "P5 1 1 0\n" + bytes({0}), {"header field 'maxval'", "got 0"}},
        BadPgmCase{"MaxvalTooLarge",
                   "P5 1 1 65536\n" + bytes({0, 0}),
                   {"header field 'maxval'", "65536", "65535"}},
        BadPgmCase{"AbsurdWidth",
                   "P5 99999999999 1 255\n",
                   {"header field 'width'", "99999999999", "maximum"}},
        BadPgmCase{"AbsurdPixelCount",
                   "P5 1000000 1000000 255\n",
                   {"header", "1000000 x 1000000", "exceeds"}},
        BadPgmCase{"HeaderEndsEarly", "P5 3 ", {"header field 'height'", "missing"}},
        BadPgmCase{"HeaderEndsAfterMaxval", "P5 1 1 255", {"pixel data", "truncated"}},
        BadPgmCase{"MaxvalFollowedByComment",
                   "P5 1 1 255#c\n" + bytes({0}),
                   {"header field 'maxval'", "single whitespace"}},
        // 3 x 2 at one byte each needs 6 bytes; 4 follow.
        BadPgmCase{"TruncatedP5",
                   "P5 3 2 255\n" + bytes({1, 2, 3, 4}),
                   {"pixel data", "truncated", "6 bytes", "only 4"}},
        // 2 x 1 at two bytes each (maxval 65535) needs 4 bytes; 3 follow.
        BadPgmCase{"Truncated16BitP5",
                   "P5 2 1 65535\n" + bytes({1, 2, 3}),
                   {"pixel data", "truncated", "4 bytes", "only 3"}},
        // Pixel (1, 0) holds 200 but maxval is 100.
        BadPgmCase{"P5SampleAboveMaxval",
                   "P5 2 1 100\n" + bytes({100, 200}),
                   {"pixel (1, 0)", "200", "maxval 100"}},
        // 16-bit: 0x0400 = 1024 > maxval 1000 at pixel (0, 1).
        BadPgmCase{"P5Sample16AboveMaxval",
                   "P5 1 2 1000\n" + bytes({0, 1, 0x04, 0x00}),
                   {"pixel (0, 1)", "1024", "maxval 1000"}},
        BadPgmCase{"P2SampleAboveMaxval", "P2 2 2 15\n1 2\n3 16\n", {"pixel (1, 1)", "16"}},
        BadPgmCase{"P2NonNumericSample", "P2 2 1 255\n1 x7\n", {"pixel (1, 0)", "'x7'"}},
        BadPgmCase{"P2TooFewSamples",
                   "P2 2 2 255\n1 2 3\n",
                   {"pixel data", "truncated", "4 samples", "only 3"}},
        BadPgmCase{"P2TooManySamples",
                   "P2 2 1 255\n1 2 3\n",
                   {"pixel data", "more samples than 2 x 1", "'3'"}}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(Pgm, BadMagicNamesTheBytesFound) {
  TempDir dir;
  const auto file = writeFile(dir / "bad.pgm", "XY 1 1 255\n");
  EXPECT_THAT(formatErrorOf([&] { readPgm(file); }),
              AllOf(HasSubstr(file.string()), HasSubstr("bad magic 'XY'")));
}

TEST(Pgm, MissingFileAndDirectoryAreFormatErrors) {
  TempDir dir;
  EXPECT_THAT(formatErrorOf([&] { readPgm(dir / "none.pgm"); }),
              AllOf(HasSubstr((dir / "none.pgm").string()), HasSubstr("does not exist")));
  EXPECT_THAT(formatErrorOf([&] { readImage(dir.path()); }), HasSubstr("directory"));
}

TEST(ReadImage, DispatchesOnMagicBytesNotExtension) {
  TempDir dir;
  // A PGM named .png and a PNG named .pgm are both read by their content.
  const auto pgm = writeFile(dir / "really_pgm.png", "P5 1 1 255\n" + bytes({42}));
  EXPECT_THAT(readImage(pgm).samples, ElementsAre(42));
  const auto png =
      writeFile(dir / "really_png.pgm", test::encodePng(1, 1, test::PngColor::Gray, 8, {17}));
  const RasterImage img = readImage(png);
  EXPECT_THAT(img.samples, ElementsAre(17));
  EXPECT_EQ(img.max_value, 255u);
}

TEST(ReadImage, UnknownFormatNamesFileAndMagic) {
  TempDir dir;
  const auto gif = writeFile(dir / "map.gif", "GIF89a\x01\x00\x01\x00");
  EXPECT_THAT(
      formatErrorOf([&] { readImage(gif); }),
      AllOf(HasSubstr(gif.string()), HasSubstr("header"), HasSubstr("GIF89a"), HasSubstr("PNG")));
  const auto empty = writeFile(dir / "empty.pgm", "");
  EXPECT_THAT(formatErrorOf([&] { readImage(empty); }),
              AllOf(HasSubstr(empty.string()), HasSubstr("empty")));
}

}  // namespace
}  // namespace ofnav::io
