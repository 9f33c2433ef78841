// PNG reading through stb (8/16 bit; gray, gray+alpha, RGB, RGBA) and how ROS maps with PNG
// images — colour and alpha — turn into cells. The PNG fixtures are written by the minimal
// encoder in io_test_util.hpp.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "io_test_util.hpp"
#include "ofnav/io/format_error.hpp"
#include "ofnav/io/pgm.hpp"
#include "ofnav/io/ros_map.hpp"

namespace ofnav::io {
namespace {

using test::encodePalettePng;
using test::encodePng;
using test::formatErrorOf;
using test::PngColor;
using test::TempDir;
using test::writeFile;
using ::testing::AllOf;
using ::testing::ElementsAre;
using ::testing::ElementsAreArray;
using ::testing::HasSubstr;

constexpr CellState F = CellState::Free;
constexpr CellState O = CellState::Occupied;
constexpr CellState U = CellState::Unknown;

TEST(Png, ReadsGray8) {
  TempDir dir;
  const auto file =
      writeFile(dir / "g.png", encodePng(3, 2, PngColor::Gray, 8, {0, 1, 2, 3, 4, 255}));
  const RasterImage img = readPng(file);
  EXPECT_EQ(img.width, 3);
  EXPECT_EQ(img.height, 2);
  EXPECT_EQ(img.channels, 1);
  EXPECT_EQ(img.max_value, 255u);
  EXPECT_THAT(img.samples, ElementsAre(0, 1, 2, 3, 4, 255));
}

TEST(Png, ReadsGrayAlpha8) {
  TempDir dir;
  const auto file =
      writeFile(dir / "ga.png", encodePng(2, 1, PngColor::GrayAlpha, 8, {10, 255, 20, 0}));
  const RasterImage img = readPng(file);
  EXPECT_EQ(img.channels, 2);
  EXPECT_TRUE(img.hasAlpha());
  EXPECT_THAT(img.samples, ElementsAre(10, 255, 20, 0));
}

TEST(Png, ReadsRgb8AndRgba8) {
  TempDir dir;
  const RasterImage rgb =
      readPng(writeFile(dir / "rgb.png", encodePng(2, 1, PngColor::Rgb, 8, {1, 2, 3, 4, 5, 6})));
  EXPECT_EQ(rgb.channels, 3);
  EXPECT_FALSE(rgb.hasAlpha());
  EXPECT_THAT(rgb.samples, ElementsAre(1, 2, 3, 4, 5, 6));
  EXPECT_EQ(rgb.sample(1, 0, 2), 6);

  const RasterImage rgba = readPng(
      writeFile(dir / "rgba.png", encodePng(1, 2, PngColor::Rgba, 8, {1, 2, 3, 4, 5, 6, 7, 8})));
  EXPECT_EQ(rgba.channels, 4);
  EXPECT_TRUE(rgba.hasAlpha());
  EXPECT_EQ(rgba.sample(0, 1, 3), 8);
  EXPECT_THAT(rgba.samples, ElementsAre(1, 2, 3, 4, 5, 6, 7, 8));
}

TEST(Png, ExpandsAnIndexedImageThroughItsPalette) {
  TempDir dir;
  // Palette: 0 = (10, 20, 30), 1 = (200, 100, 0), 2 = (0x5a, 0xa5, 0): the last is the colour
  // the reader's out-of-range check uses first, so it must still read as itself here.
  const RasterImage img = readPng(writeFile(
      dir / "p.png", encodePalettePng(3, 1, {10, 20, 30, 200, 100, 0, 0x5a, 0xa5, 0}, {1, 0, 2})));
  EXPECT_EQ(img.channels, 3);
  EXPECT_THAT(img.samples, ElementsAre(200, 100, 0, 10, 20, 30, 0x5a, 0xa5, 0));

  // With a tRNS chunk stb adds alpha: entry 0 half transparent, entry 1 opaque (no tRNS entry).
  const RasterImage alpha = readPng(writeFile(
      dir / "pa.png", encodePalettePng(2, 1, {10, 20, 30, 200, 100, 0}, {0, 1}, {128})));
  EXPECT_EQ(alpha.channels, 4);
  EXPECT_THAT(alpha.samples, ElementsAre(10, 20, 30, 128, 200, 100, 0, 255));
}

TEST(Png, AnIndexBeyondThePaletteIsAFormatErrorNamingThePixel) {
  TempDir dir;
  // Two palette entries; the pixel in column 1 of row 1 (the second row) uses index 7. stb
  // would expand it from uninitialised memory; libpng flags it ("palette index exceeding num_palette").
  const auto file = writeFile(
      dir / "bad_index.png", encodePalettePng(2, 2, {0, 0, 0, 255, 255, 255}, {0, 1, 1, 7}));
  EXPECT_THAT(formatErrorOf([&] { readPng(file); }),
              AllOf(HasSubstr("bad_index.png"), HasSubstr("column 1, row 1"),
                    HasSubstr("beyond the palette's 2 entries")));
  // The same image with a full 256-entry palette is valid.
  std::vector<std::uint8_t> full(256 * 3, 0);
  full[7 * 3] = 99;
  const RasterImage ok =
      readPng(writeFile(dir / "full.png", encodePalettePng(2, 2, full, {0, 1, 1, 7})));
  EXPECT_EQ(ok.sample(1, 1, 0), 99);
}

TEST(Png, PaletteChecksHoldWithTransparencyAndBelowEightBits) {
  TempDir dir;
  // With a tRNS chunk (4 channels): index 2 of a 2-entry palette, pixel (column 2, row 0).
  const auto alpha = writeFile(dir / "alpha.png",
                               encodePalettePng(3, 1, {0, 0, 0, 9, 9, 9}, {0, 1, 2}, {255, 0}));
  EXPECT_THAT(formatErrorOf([&] { readPng(alpha); }),
              AllOf(HasSubstr("column 2, row 0"), HasSubstr("beyond the palette's 2 entries")));
  // 4 bits a pixel: indices 0 and 1 read through the palette, 15 is beyond its 2 entries.
  const RasterImage four = readPng(
      writeFile(dir / "four.png", encodePalettePng(3, 1, {1, 2, 3, 4, 5, 6}, {1, 0, 1}, {}, 4)));
  EXPECT_THAT(four.samples, ElementsAre(4, 5, 6, 1, 2, 3, 4, 5, 6));
  const auto bad4 = writeFile(dir / "bad4.png",
                              encodePalettePng(3, 1, {1, 2, 3, 4, 5, 6}, {1, 15, 0}, {}, 4));
  EXPECT_THAT(formatErrorOf([&] { readPng(bad4); }), HasSubstr("column 1, row 0"));
}

TEST(Png, InvalidPaletteChunksAreFormatErrors) {
  TempDir dir;
  // Two PLTE chunks (the PNG specification allows one).
  const auto twice = writeFile(
      dir / "twice.png", encodePalettePng(2, 1, {0, 0, 0, 9, 9, 9}, {0, 1}, {}, 8, 2));
  EXPECT_THAT(formatErrorOf([&] { readPng(twice); }),
              AllOf(HasSubstr("twice.png"), HasSubstr("more than one PLTE chunk")));
  // A tRNS chunk with more entries than the palette: stb's own check still reports it.
  const auto trns = writeFile(
      dir / "trns.png", encodePalettePng(2, 1, {0, 0, 0, 9, 9, 9}, {0, 1}, {255, 255, 255}));
  EXPECT_THAT(formatErrorOf([&] { readPng(trns); }), HasSubstr("trns.png"));
}

TEST(Png, Reads16BitWithoutLosingPrecision) {
  TempDir dir;
  // 258 = 0x0102 would become 1 if stb reduced it to 8 bits.
  const RasterImage gray =
      readPng(writeFile(dir / "g16.png", encodePng(3, 1, PngColor::Gray, 16, {258, 65535, 0})));
  EXPECT_EQ(gray.max_value, 65535u);
  EXPECT_THAT(gray.samples, ElementsAre(258, 65535, 0));

  const RasterImage rgba = readPng(writeFile(
      dir / "rgba16.png", encodePng(1, 1, PngColor::Rgba, 16, {1000, 2000, 3000, 65535})));
  EXPECT_EQ(rgba.channels, 4);
  EXPECT_EQ(rgba.max_value, 65535u);
  EXPECT_THAT(rgba.samples, ElementsAre(1000, 2000, 3000, 65535));
}

TEST(Png, LargerThanOneDeflateBlock) {
  TempDir dir;
  // 300 x 300 gray = 90300 raw bytes with the filter bytes: two stored deflate blocks.
  std::vector<std::uint16_t> samples(300 * 300);
  for (std::size_t i = 0; i < samples.size(); ++i) samples[i] = static_cast<std::uint16_t>(i % 251);
  const RasterImage img =
      readPng(writeFile(dir / "big.png", encodePng(300, 300, PngColor::Gray, 8, samples)));
  EXPECT_THAT(img.samples, ElementsAreArray(samples));
}

TEST(Png, CorruptTruncatedOrNonPngDataIsAFormatError) {
  TempDir dir;
  const std::string good = encodePng(4, 4, PngColor::Rgb, 8, std::vector<std::uint16_t>(48, 7));

  const auto garbage =
      writeFile(dir / "garbage.png", std::string("\x89PNG\r\n\x1a\n", 8) + "garbage");
  EXPECT_THAT(formatErrorOf([&] { readPng(garbage); }),
              AllOf(HasSubstr(garbage.string()), HasSubstr("corrupt")));

  // Cut inside the IDAT chunk: the header decodes, the pixels do not.
  const auto truncated = writeFile(dir / "truncated.png", good.substr(0, good.size() - 30));
  EXPECT_THAT(formatErrorOf([&] { readPng(truncated); }),
              AllOf(HasSubstr(truncated.string()), HasSubstr("PNG")));
  EXPECT_THAT(formatErrorOf([&] { readImage(truncated); }), HasSubstr(truncated.string()));

  const auto pgm = writeFile(dir / "not_png.png", "P5 1 1 255\n\x01");
  EXPECT_THAT(formatErrorOf([&] { readPng(pgm); }),
              AllOf(HasSubstr(pgm.string()), HasSubstr("not a PNG")));

  EXPECT_THAT(formatErrorOf([&] { readPng(dir / "missing.png"); }),
              AllOf(HasSubstr("missing.png"), HasSubstr("does not exist")));
}

// --- PNG images in ROS maps ------------------------------------------------------------------

std::filesystem::path writePngMap(const TempDir& dir, const std::string& png,
                                  const std::string& mode, double free_thresh = 0.25,
                                  int negate = 0) {
  writeFile(dir / "map.png", png);
  return writeFile(dir / "map.yaml",
                   "image: map.png\nresolution: 0.1\norigin: [0, 0, 0]\n"
                   "occupied_thresh: 0.65\nfree_thresh: " +
                       std::to_string(free_thresh) + "\nnegate: " + std::to_string(negate) +
                       "\nmode: " + mode + "\n");
}

std::vector<CellState> bottomRow(const OccupancyGrid& g) {
  std::vector<CellState> row;
  for (int x = 0; x < g.width(); ++x) row.push_back(g.at(Cell{x, 0}));
  return row;
}

TEST(PngRosMap, TrinaryRgbAveragesTheThreeChannels) {
  TempDir dir;
  // Thresholds 0.65 / 0.25. occ = (765 - (R+G+B)) / 765:
  //  (255,0,0):     sum 255 → occ = 510/765 = 0.6667 > 0.65  → occupied
  //  (255,255,0):   sum 510 → occ = 255/765 = 0.3333          → unknown
  //  (255,255,204): sum 714 → occ =  51/765 = 0.0667 < 0.25   → free
  //  (0,0,0):       sum 0   → occ = 1                         → occupied
  const auto yaml = writePngMap(
      dir, encodePng(4, 1, PngColor::Rgb, 8, {255, 0, 0, 255, 255, 0, 255, 255, 204, 0, 0, 0}),
      "trinary");
  EXPECT_THAT(bottomRow(loadRosMap(yaml)), ElementsAre(O, U, F, O));
}

TEST(PngRosMap, TrinaryAveragesOpacityInLikeNav2) {
  TempDir dir;
  // Trinary with alpha: occ = (1020 - (R+G+B+A)) / 1020, A = opacity (255 opaque).
  //  black opaque (0,0,0,255):       sum  255 → occ = 765/1020 = 0.75 > 0.65   → occupied
  //  white transparent (255,..,0):   sum  765 → occ = 255/1020 = 0.25, exactly representable,
  //                                  not < free_thresh 0.25 (strict)         → unknown
  //  white opaque (255,..,255):      sum 1020 → occ = 0                        → free
  //  black transparent (0,0,0,0):    sum    0 → occ = 1                        → occupied
  //  white half (255,255,255,128):   sum  893 → occ = 127/1020 = 0.1245 < 0.25 → free
  const auto yaml = writePngMap(
      dir, encodePng(5, 1, PngColor::Rgba, 8, {0,   0,   0, 255, 255, 255, 255, 0,   255, 255,
                                               255, 255, 0, 0,   0,   0,   255, 255, 255, 128}),
      "trinary");
  EXPECT_THAT(bottomRow(loadRosMap(yaml)), ElementsAre(O, U, F, O, F));
}

TEST(PngRosMap, TrinaryGrayAlphaCountsGrayThreeTimes) {
  TempDir dir;
  // Gray + alpha: R = G = B = gray, so sum = 3*gray + alpha over 4*255 = 1020.
  //  (0, 255):   sum 255 → occ = 765/1020 = 0.75 → occupied
  //  (255, 0):   sum 765 → occ = 0.25 → not < 0.25 → unknown
  //  (255, 255): sum 1020 → occ 0 → free
  const auto yaml = writePngMap(
      dir, encodePng(3, 1, PngColor::GrayAlpha, 8, {0, 255, 255, 0, 255, 255}), "trinary");
  EXPECT_THAT(bottomRow(loadRosMap(yaml)), ElementsAre(O, U, F));
}

TEST(PngRosMap, ScaleMakesAnyTransparencyUnknownAndIgnoresAlphaOtherwise) {
  TempDir dir;
  // Scale: alpha != 255 → unknown; else occ = (765 - (R+G+B)) / 765 without alpha.
  //  black opaque           → occ 1 → occupied
  //  black transparent (0)  → unknown (trinary would say occupied, see above)
  //  white alpha 254        → unknown (not fully opaque)
  //  white opaque           → occ 0 → free
  //  gray 128 opaque        → occ = 381/765 = 0.498: between the thresholds; Nav2 writes a
  //                           scaled 1..99 value there, our tri-state grid says unknown
  const auto yaml = writePngMap(
      dir, encodePng(5, 1, PngColor::Rgba, 8, {0,   0,   0,   255, 0,   0,   0,   0,   255, 255,
                                               255, 254, 255, 255, 255, 255, 128, 128, 128, 255}),
      "scale");
  EXPECT_THAT(bottomRow(loadRosMap(yaml)), ElementsAre(O, U, U, F, U));
}

TEST(PngRosMap, RawIgnoresAlpha) {
  TempDir dir;
  // Raw: v = round((R+G+B)/3) for 8 bit; alpha plays no part.
  //  (0,0,0,0)       → v = 0   → 0.00 < 0.25 → free
  //  (100,100,100,0) → v = 100 → 1.00 > 0.65 → occupied
  //  (30,30,30,255)  → v = 30  → 0.30        → unknown
  const auto yaml = writePngMap(
      dir, encodePng(3, 1, PngColor::Rgba, 8, {0, 0, 0, 0, 100, 100, 100, 0, 30, 30, 30, 255}),
      "raw");
  EXPECT_THAT(bottomRow(loadRosMap(yaml)), ElementsAre(F, O, U));
}

TEST(PngRosMap, SixteenBitGrayIsNormalisedBy65535) {
  TempDir dir;
  // occ = (65535 - v) / 65535:
  //  v = 22937 → 42598/65535 = 0.6500038 > 0.65 → occupied
  //  v = 22938 → 42597/65535 = 0.6499886       → unknown
  //  v = 49152 → 16383/65535 = 0.2499886 < 0.25 → free
  //  v = 49151 → 16384/65535 = 0.2500038       → unknown
  const auto yaml = writePngMap(
      dir, encodePng(4, 1, PngColor::Gray, 16, {22937, 22938, 49152, 49151}), "trinary");
  EXPECT_THAT(bottomRow(loadRosMap(yaml)), ElementsAre(O, U, F, U));
}

TEST(PngRosMap, NegateWithRgba) {
  TempDir dir;
  // negate: occ = shade = (R+G+B+A)/1020.
  //  white opaque: 1020/1020 = 1 → occupied;  black opaque: 255/1020 = 0.25 → unknown;
  //  black transparent: 0 → free.
  const auto yaml = writePngMap(
      dir, encodePng(3, 1, PngColor::Rgba, 8, {255, 255, 255, 255, 0, 0, 0, 255, 0, 0, 0, 0}),
      "trinary", 0.25, 1);
  EXPECT_THAT(bottomRow(loadRosMap(yaml)), ElementsAre(O, U, F));
}

TEST(PngRosMap, IndexedImagesMapThroughTheirPalette) {
  TempDir dir;
  // Trinary, thresholds 0.65 / 0.25: black (occ 1) occupied, white (occ 0) free, gray 128
  // (occ = (765 - 384) / 765 = 0.498) unknown.
  const auto yaml = writePngMap(
      dir, encodePalettePng(4, 1, {0, 0, 0, 255, 255, 255, 128, 128, 128}, {1, 0, 2, 1}),
      "trinary");
  EXPECT_THAT(bottomRow(loadRosMap(yaml)), ElementsAre(F, O, U, F));
}

TEST(PngRosMap, CorruptPngNamesYamlAndImage) {
  TempDir dir;
  const std::string good = encodePng(4, 4, PngColor::Gray, 8, std::vector<std::uint16_t>(16, 0));
  const auto yaml = writePngMap(dir, good.substr(0, 40), "trinary");
  EXPECT_THAT(formatErrorOf([&] { loadRosMap(yaml); }),
              AllOf(HasSubstr(yaml.string()), HasSubstr("field 'image'"),
                    HasSubstr((dir / "map.png").string())));
}

}  // namespace
}  // namespace ofnav::io
