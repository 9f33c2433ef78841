// Grayscale/colour raster images for map files: PGM (P5 binary and P2 ASCII, 8 or 16 bit) read
// and written by hand, PNG read through stb_image.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace ofnav::io {

/// An image with samples normalised by the format's maximum value.
struct RasterImage {
  int width = 0;
  int height = 0;
  int channels = 1;               ///< 1 gray, 2 gray+alpha, 3 RGB, 4 RGBA
  std::uint32_t max_value = 255;  ///< 255 for 8-bit data, 65535 for 16-bit PNG, PGM's maxval
  /// Row-major, top row first, `channels` samples per pixel, each in [0, max_value].
  std::vector<std::uint16_t> samples;

  bool hasAlpha() const { return channels == 2 || channels == 4; }
  std::uint16_t sample(int x, int y, int channel) const {
    return samples[(static_cast<std::size_t>(y) * width + x) * channels + channel];
  }
};

/// Reads P5 or P2 PGM. Throws FormatError naming the file and the header field or pixel.
RasterImage readPgm(const std::filesystem::path& file);
/// Reads PNG (any bit depth and colour type stb supports). Throws FormatError.
RasterImage readPng(const std::filesystem::path& file);
/// Dispatches on the file's magic bytes (not its extension). Throws FormatError.
RasterImage readImage(const std::filesystem::path& file);

/// Encodes an 8-bit single-channel image as binary P5 PGM (maxval 255).
std::string encodePgm(int width, int height, const std::vector<std::uint8_t>& gray);

}  // namespace ofnav::io
