// Pixel checks shared by the plot tests: read a PNG back with cairo and test colours.
#pragma once

// cairo is a private dependency of ofnav::plot, so its include folder is not on our path;
// cairo.h only includes its siblings, which resolve relative to it.
#include <cairo/cairo.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>

namespace ofnav::plot::test {

struct Rgb {
  int r = 0, g = 0, b = 0;
};

/// A PNG read back with cairo; ok() is false when cairo cannot read it.
class Png {
 public:
  explicit Png(const std::filesystem::path& file)
      : surface_(cairo_image_surface_create_from_png(file.c_str())) {}
  ~Png() { cairo_surface_destroy(surface_); }
  Png(const Png&) = delete;
  Png& operator=(const Png&) = delete;

  bool ok() const { return cairo_surface_status(surface_) == CAIRO_STATUS_SUCCESS; }
  int width() const { return cairo_image_surface_get_width(surface_); }
  int height() const { return cairo_image_surface_get_height(surface_); }
  Rgb at(int x, int y) const {
    const unsigned char* data = cairo_image_surface_get_data(surface_);
    const int stride = cairo_image_surface_get_stride(surface_);
    const auto v = *reinterpret_cast<const std::uint32_t*>(data + y * stride + 4 * x);
    return {int((v >> 16) & 0xFF), int((v >> 8) & 0xFF), int(v & 0xFF)};
  }

 private:
  cairo_surface_t* surface_;
};

inline ::testing::AssertionResult isWhite(const Rgb& c) {
  if (c.r >= 0xF5 && c.g >= 0xF5 && c.b >= 0xF5) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "rgb(" << c.r << "," << c.g << "," << c.b << ") is not white";
}
inline ::testing::AssertionResult isDark(const Rgb& c) {
  if (c.r < 0x40 && c.g < 0x40 && c.b < 0x40) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "rgb(" << c.r << "," << c.g << "," << c.b << ") is not dark";
}

}  // namespace ofnav::plot::test
