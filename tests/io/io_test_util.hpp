// Test helpers for the io tests: a per-test scratch folder and a minimal PNG encoder (stored
// deflate blocks, no filtering), so PNG fixtures of any bit depth and colour type can be
// written without depending on an encoder library.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "ofnav/io/format_error.hpp"

namespace ofnav::io::test {

/// A fresh folder per test, removed afterwards. The name includes the test name and the pid
/// because ctest runs the tests of one binary in parallel processes.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = "ofnav_io_";
    if (info != nullptr) name += std::string(info->test_suite_name()) + "_" + info->name();
    for (char& c : name) {
      if (c == '/') c = '_';
    }
    path_ = std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

inline std::filesystem::path writeFile(const std::filesystem::path& file,
                                       const std::string& content) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(content.data(), static_cast<std::streamsize>(content.size()));
  out.close();
  EXPECT_TRUE(out.good()) << "cannot write test fixture " << file;
  return file;
}

/// The message of the FormatError that `fn` throws; a test failure when it throws anything else
/// or nothing.
template <typename Fn>
std::string formatErrorOf(Fn&& fn) {
  try {
    fn();
  } catch (const FormatError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected FormatError, got another exception: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected FormatError, nothing was thrown";
  return {};
}

inline std::string readFile(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

namespace png_detail {

inline std::uint32_t crc32(const std::string& data) {
  std::uint32_t crc = 0xffffffffu;
  for (unsigned char byte : data) {
    crc ^= byte;
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
  }
  return crc ^ 0xffffffffu;
}

inline void put32(std::string& s, std::uint32_t v) {
  s += static_cast<char>(v >> 24);
  s += static_cast<char>(v >> 16);
  s += static_cast<char>(v >> 8);
  s += static_cast<char>(v);
}

inline void chunk(std::string& png, const char* type, const std::string& data) {
  put32(png, static_cast<std::uint32_t>(data.size()));
  const std::string body = std::string(type, 4) + data;
  png += body;
  put32(png, crc32(body));
}

/// A PNG file around `raw` scanlines: IHDR, the `before_idat` chunks, IDAT, IEND.
inline std::string pngFile(int width, int height, std::uint8_t color, int bit_depth,
                           const std::string& raw, const std::string& before_idat) {
  // zlib stream of stored (uncompressed) deflate blocks.
  std::string z = "\x78\x01";
  std::size_t pos = 0;
  do {
    const std::size_t n = std::min<std::size_t>(65535, raw.size() - pos);
    const bool last = pos + n == raw.size();
    z += static_cast<char>(last ? 1 : 0);
    z += static_cast<char>(n & 0xff);
    z += static_cast<char>(n >> 8);
    z += static_cast<char>(~n & 0xff);
    z += static_cast<char>((~n >> 8) & 0xff);
    z += raw.substr(pos, n);
    pos += n;
  } while (pos < raw.size());
  std::uint32_t a = 1;
  std::uint32_t b = 0;
  for (unsigned char c : raw) {
    a = (a + c) % 65521;
    b = (b + a) % 65521;
  }
  put32(z, (b << 16) | a);

  std::string png("\x89PNG\r\n\x1a\n", 8);
  std::string ihdr;
  put32(ihdr, static_cast<std::uint32_t>(width));
  put32(ihdr, static_cast<std::uint32_t>(height));
  ihdr += static_cast<char>(bit_depth);
  ihdr += static_cast<char>(color);
  ihdr += std::string(3, '\0');  // compression, filter, interlace
  chunk(png, "IHDR", ihdr);
  png += before_idat;
  chunk(png, "IDAT", z);
  chunk(png, "IEND", "");
  return png;
}

}  // namespace png_detail

/// PNG colour types.
enum class PngColor : std::uint8_t { Gray = 0, Rgb = 2, Palette = 3, GrayAlpha = 4, Rgba = 6 };

inline int pngChannels(PngColor c) {
  switch (c) {
    case PngColor::Gray:
    case PngColor::Palette:  // one index per pixel
      return 1;
    case PngColor::Rgb:
      return 3;
    case PngColor::GrayAlpha:
      return 2;
    case PngColor::Rgba:
      return 4;
  }
  return 1;
}

/// Encodes row-major, top-row-first samples (`channels` per pixel) as an 8- or 16-bit PNG.
inline std::string encodePng(int width, int height, PngColor color, int bit_depth,
                             const std::vector<std::uint16_t>& samples) {
  using namespace png_detail;
  const int channels = pngChannels(color);
  EXPECT_EQ(samples.size(), static_cast<std::size_t>(width * height * channels));
  // Raw scanlines: filter byte 0 (None), then big-endian samples.
  std::string raw;
  for (int y = 0; y < height; ++y) {
    raw += '\0';
    for (int i = 0; i < width * channels; ++i) {
      const std::uint16_t v = samples[static_cast<std::size_t>(y * width * channels + i)];
      if (bit_depth == 16) raw += static_cast<char>(v >> 8);
      raw += static_cast<char>(v & 0xff);
    }
  }
  return png_detail::pngFile(width, height, static_cast<std::uint8_t>(color), bit_depth, raw, "");
}

/// Encodes an indexed PNG (bit depth 1, 2, 4 or 8): `palette` holds RGB triples (PLTE),
/// `indices` one per pixel (row-major, top row first; they may point beyond the palette, which
/// is invalid PNG), `alphas` the optional tRNS chunk; `plte_copies` > 1 repeats the PLTE chunk
/// (invalid PNG).
inline std::string encodePalettePng(int width, int height,
                                    const std::vector<std::uint8_t>& palette,
                                    const std::vector<std::uint8_t>& indices,
                                    const std::vector<std::uint8_t>& alphas = {},
                                    int bit_depth = 8, int plte_copies = 1) {
  using namespace png_detail;
  EXPECT_EQ(indices.size(), static_cast<std::size_t>(width * height));
  std::string raw;
  for (int y = 0; y < height; ++y) {
    raw += '\0';
    // Pixels packed most significant bits first; a row ends on a byte boundary.
    unsigned acc = 0;
    int bits = 0;
    for (int x = 0; x < width; ++x) {
      acc = (acc << bit_depth) | indices[static_cast<std::size_t>(y * width + x)];
      bits += bit_depth;
      if (bits == 8) {
        raw += static_cast<char>(acc);
        acc = 0;
        bits = 0;
      }
    }
    if (bits > 0) raw += static_cast<char>(acc << (8 - bits));
  }
  std::string chunks;
  for (int i = 0; i < plte_copies; ++i) {
    chunk(chunks, "PLTE", std::string(palette.begin(), palette.end()));
  }
  if (!alphas.empty()) chunk(chunks, "tRNS", std::string(alphas.begin(), alphas.end()));
  return pngFile(width, height, static_cast<std::uint8_t>(PngColor::Palette), bit_depth, raw,
                 chunks);
}

}  // namespace ofnav::io::test
