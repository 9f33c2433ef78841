// Pixel checks shared by the plot tests: read a PNG back with cairo and test colours.
#pragma once

// cairo is a private dependency of ofnav::plot, so its include folder is not on our path;
// cairo.h only includes its siblings, which resolve relative to it.
#include <cairo/cairo.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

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

/// A file's bytes (to compare two renders).
inline std::string readBytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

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

/// A fresh scratch folder per test (pid and test name in its name: ctest runs tests of one
/// binary in parallel processes), removed afterwards.
class ScratchDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           (std::string("ofnav_plot_") + info->test_suite_name() + "_" +
            std::to_string(::getpid()) + "_" + info->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  std::vector<std::filesystem::path> filesIn(const std::filesystem::path& d) const {
    std::vector<std::filesystem::path> out;
    for (const auto& e : std::filesystem::directory_iterator(d)) out.push_back(e.path());
    return out;
  }

  /// The atomic-write contract every renderer keeps (`render` draws to the given file):
  /// a missing folder is a std::runtime_error naming the file, and nothing is created.
  void expectMissingFolderFails(const std::function<void(const std::filesystem::path&)>& render,
                                const std::string& name = "fig.png") const {
    const std::filesystem::path file = dir_ / "no_such_folder" / name;
    try {
      render(file);
      ADD_FAILURE() << "expected std::runtime_error";
    } catch (const std::invalid_argument& e) {
      ADD_FAILURE() << "not an input error: " << e.what();
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists(file));
    EXPECT_FALSE(std::filesystem::exists(file.parent_path()));
    EXPECT_TRUE(filesIn(dir_).empty());
  }
  /// ... and when the destination is a non-empty folder, the PNG goes to its temporary but the
  /// rename fails: a std::runtime_error naming the file, and no temporary is left behind.
  void expectFailedRenameFails(
      const std::function<void(const std::filesystem::path&)>& render) const {
    const std::filesystem::path file = dir_ / "taken.png";
    std::filesystem::create_directory(file);
    { std::ofstream(file / "keep") << "x"; }
    try {
      render(file);
      ADD_FAILURE() << "expected std::runtime_error";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
    }
    EXPECT_TRUE(std::filesystem::is_directory(file));
    EXPECT_EQ(filesIn(dir_).size(), 1u);  // only the folder, no "taken.png.tmp-*"
  }

  std::filesystem::path dir_;
};

}  // namespace ofnav::plot::test
