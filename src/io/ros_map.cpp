#include "ofnav/io/ros_map.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "file_text.hpp"
#include "ofnav/io/atomic_file.hpp"
#include "ofnav/io/format_error.hpp"
#include "ofnav/io/pgm.hpp"
#include "yaml_util.hpp"

namespace ofnav::io {

namespace fs = std::filesystem;
using detail::describe;
using detail::markSuffix;
using detail::parseYamlNumber;

namespace {

constexpr std::array<std::string_view, 7> kKnownKeys = {
    "image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh", "mode"};
constexpr std::array<std::string_view, 6> kRequiredKeys = {
    "image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh"};

class YamlReader {
 public:
  explicit YamlReader(const fs::path& yaml_file) : file_(yaml_file) {}

  [[noreturn]] void fail(std::string_view key, const YAML::Mark& mark,
                         const std::string& message) const {
    throw FormatError(file_, fmt::format("field '{}'{}", key, markSuffix(mark)), message);
  }

  double finiteNumber(std::string_view key, const YAML::Node& node) const {
    if (!node.IsScalar()) fail(key, node.Mark(), "expected a number, got " + describe(node));
    const std::optional<double> v = parseYamlNumber(node.Scalar());
    if (!v) fail(key, node.Mark(), "expected a number, got " + describe(node));
    if (std::isnan(*v)) {
      fail(key, node.Mark(), "expected a finite number, got " + describe(node) + " (NaN)");
    }
    if (!std::isfinite(*v)) {
      fail(key, node.Mark(), "expected a finite number, got " + describe(node) + " (infinity)");
    }
    return *v;
  }

  double threshold(std::string_view key, const YAML::Node& node) const {
    const double v = finiteNumber(key, node);
    if (v < 0.0 || v > 1.0) {
      fail(key, node.Mark(), "must be in [0, 1], got " + describe(node));
    }
    return v;
  }

  bool negate(const YAML::Node& node) const {
    constexpr std::string_view key = "negate";
    const std::string expected = "expected 0 or 1 (or true/false), got " + describe(node);
    if (!node.IsScalar()) fail(key, node.Mark(), expected);
    const std::string& s = node.Scalar();
    // Nav2 reads negate as an int and falls back to a bool; we take the same two spellings but
    // only the int values that mean something.
    if (s == "0") return false;
    if (s == "1") return true;
    bool b = false;
    if (YAML::convert<bool>::decode(node, b)) return b;
    fail(key, node.Mark(), expected);
  }

  RosMapMode mode(const YAML::Node& node) const {
    constexpr std::string_view key = "mode";
    if (node.IsScalar()) {
      // Case-sensitive, like Nav2's map_mode_from_string.
      if (node.Scalar() == "trinary") return RosMapMode::Trinary;
      if (node.Scalar() == "scale") return RosMapMode::Scale;
      if (node.Scalar() == "raw") return RosMapMode::Raw;
    }
    fail(key, node.Mark(), "expected trinary, scale or raw, got " + describe(node));
  }

  Pose2 origin(const YAML::Node& node) const {
    constexpr std::string_view key = "origin";
    if (!node.IsSequence() || node.size() != 3) {
      fail(key, node.Mark(),
           "expected a sequence of exactly 3 numbers [x, y, yaw], got " + describe(node));
    }
    for (std::size_t i = 0; i < 3; ++i) {
      if (!node[i].IsScalar() || !parseYamlNumber(node[i].Scalar())) {
        fail(key, node.Mark(),
             fmt::format("element {} is not a number: {} in {}", i, describe(node[i]),
                         describe(node)));
      }
    }
    Pose2 p;
    p.x = finiteNumber(key, node[0]);
    p.y = finiteNumber(key, node[1]);
    p.yaw = finiteNumber(key, node[2]);
    // 1e308 overflowed every world coordinate computed from it.
    if (!(std::abs(p.x) <= 1e9 && std::abs(p.y) <= 1e9)) {
      fail(key, node.Mark(), "x and y must be within 1e9 m, got " + describe(node));
    }
    return p;
  }

  fs::path image(const YAML::Node& node) const {
    constexpr std::string_view key = "image";
    if (!node.IsScalar()) fail(key, node.Mark(), "expected a file name, got " + describe(node));
    if (node.Scalar().empty()) fail(key, node.Mark(), "the image file name is empty");
    const fs::path image = node.Scalar();
    if (image.is_absolute()) return image;
    return file_.parent_path() / image;
  }

 private:
  const fs::path& file_;
};

RosMapMetadata parseMetadata(const fs::path& yaml_file, const YAML::Node& doc) {
  const YamlReader reader(yaml_file);
  if (!doc.IsMap()) {
    const std::string what =
        doc.IsNull() || !doc.IsDefined() ? std::string("an empty document") : describe(doc);
    throw FormatError(yaml_file, "",
                      "expected a mapping with keys image, resolution, origin, negate, "
                      "occupied_thresh, free_thresh (and optionally mode), got " +
                          what);
  }

  // Collect the keys in document order, so that the first problem in the file is reported.
  std::map<std::string, YAML::Node> fields;
  for (const auto& kv : doc) {
    if (!kv.first.IsScalar()) {
      throw FormatError(yaml_file, "document" + markSuffix(kv.first.Mark()),
                        "keys must be plain names, got " + describe(kv.first));
    }
    const std::string key = kv.first.Scalar();
    bool known = false;
    for (std::string_view k : kKnownKeys) known = known || k == key;
    if (!known) {
      reader.fail(key, kv.first.Mark(),
                  "unknown key '" + key +
                      "' (allowed: image, resolution, origin, negate, occupied_thresh, "
                      "free_thresh, mode)");
    }
    if (fields.count(key) != 0) reader.fail(key, kv.first.Mark(), "duplicate key '" + key + "'");
    fields.emplace(key, kv.second);
  }
  for (std::string_view k : kRequiredKeys) {
    if (fields.count(std::string(k)) == 0) {
      throw FormatError(yaml_file, fmt::format("field '{}'", k), "missing required field");
    }
  }

  RosMapMetadata meta;
  meta.image = reader.image(fields.at("image"));
  const YAML::Node& res = fields.at("resolution");
  meta.resolution = reader.finiteNumber("resolution", res);
  // Upper bound: 1e308 m/cell made the map's extent infinite (accepted, then every plan on it
  // failed with a message naming nothing). No real map has cells larger than a kilometre.
  if (!(meta.resolution > 0.0 && meta.resolution <= 1000.0)) {
    reader.fail("resolution", res.Mark(), "must be in (0, 1000] [m/cell], got " + describe(res));
  }
  meta.origin = reader.origin(fields.at("origin"));
  meta.negate = reader.negate(fields.at("negate"));
  meta.occupied_thresh = reader.threshold("occupied_thresh", fields.at("occupied_thresh"));
  const YAML::Node& free_node = fields.at("free_thresh");
  meta.free_thresh = reader.threshold("free_thresh", free_node);
  if (!(meta.free_thresh < meta.occupied_thresh)) {
    reader.fail("free_thresh", free_node.Mark(),
                fmt::format("must be less than occupied_thresh ({}), got {}", meta.occupied_thresh,
                            describe(free_node)));
  }
  if (const auto it = fields.find("mode"); it != fields.end()) meta.mode = reader.mode(it->second);
  return meta;
}

/// Nav2's per-pixel conversion (map_io.cpp, loadMapFromFile), on our tri-state cells.
///
/// Two deliberate details:
///  - occ is computed as (n*max - sum) / (n*max) instead of 1 - sum / (n*max). Both are the
///    same number in exact arithmetic, but the first is a single correctly rounded division,
///    so a pixel whose exact occupancy equals a threshold compares equal to the threshold
///    written in the YAML (with 1 - 204/255 = 0.19999999999999996 pixel 204 would count as
///    below free_thresh 0.2 although 51/255 is exactly 0.2).
///  - Nav2 compares with strict inequalities (occupied_thresh < occ, occ < free_thresh) in its
///    code, while the ROS wiki describes >= and <=; we follow the code, so an occupancy exactly
///    at a threshold is unknown.
class PixelClassifier {
 public:
  PixelClassifier(const RosMapMetadata& meta, const RasterImage& img) : meta_(meta), img_(img) {}

  CellState operator()(int x, int y) const {
    const bool alpha = img_.hasAlpha();
    const int color_channels = img_.channels >= 3 ? 3 : 1;
    double rgb_sum = 0.0;  // R + G + B, exact: at most 3 * 65535
    if (color_channels == 3) {
      rgb_sum =
          static_cast<double>(img_.sample(x, y, 0)) + img_.sample(x, y, 1) + img_.sample(x, y, 2);
    } else {
      rgb_sum = 3.0 * img_.sample(x, y, 0);  // gray: R = G = B
    }
    const double max = img_.max_value;
    const double opacity = alpha ? img_.sample(x, y, img_.channels - 1) : max;

    switch (meta_.mode) {
      case RosMapMode::Trinary: {
        // Nav2 averages the alpha channel in with the colours in trinary mode only (as
        // MaxRGB - alphaQuantum, i.e. opacity, 255 = opaque), to preserve ROS 1 behaviour.
        const double n = alpha ? 4.0 : 3.0;
        const double sum = alpha ? rgb_sum + opacity : rgb_sum;
        return classify(occupancy(sum, n * max));
      }
      case RosMapMode::Scale:
        // Any transparency makes the cell unknown. Between the thresholds Nav2 writes
        // rint(100 * (occ - free) / (occupied - free)), a graded occupancy; our grid is
        // tri-state, so every in-between pixel is unknown (even the ones whose graded value
        // rounds to 0 or 100).
        if (alpha && opacity != max) return CellState::Unknown;
        return classify(occupancy(rgb_sum, 3.0 * max));
      case RosMapMode::Raw: {
        // Nav2 stores round(shade * 255) directly as the occupancy value: 0..100 is a
        // percentage and anything above is unknown (-1). Like Nav2 this uses the shade, not
        // occ, so negate does not apply, and alpha is ignored. We classify the percentage with
        // the same strict thresholds, so with the defaults 0 is free and 100 is occupied.
        const double v = std::round(rgb_sum * 255.0 / (3.0 * max));
        if (v < 0.0 || v > 100.0) return CellState::Unknown;
        return classify(v / 100.0);
      }
    }
    return CellState::Unknown;
  }

 private:
  // sum / denominator is the shade (1 = white); occ = 1 - shade unless negated.
  double occupancy(double sum, double denominator) const {
    return meta_.negate ? sum / denominator : (denominator - sum) / denominator;
  }

  CellState classify(double occ) const {
    if (meta_.occupied_thresh < occ) return CellState::Occupied;
    if (occ < meta_.free_thresh) return CellState::Free;
    return CellState::Unknown;
  }

  const RosMapMetadata& meta_;
  const RasterImage& img_;
};

// Image names the writer can emit as a plain YAML scalar; anything else is double-quoted.
bool isPlainSafe(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '.' || c == '-' || c == '+';
    if (!ok) return false;
  }
  return s.front() != '-' && s.front() != '.';
}

std::string yamlQuoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (u < 0x20 || u == 0x7f) {
      out += fmt::format("\\x{:02x}", u);
    } else {
      out += c;
    }
  }
  return out + "\"";
}

}  // namespace

RosMapMetadata readRosMapYaml(const fs::path& yaml_file) {
  const std::string text = detail::readWholeFile(yaml_file);
  try {
    return parseMetadata(yaml_file, YAML::Load(text));
  } catch (const YAML::Exception& e) {
    // Syntax errors, and anything yaml-cpp throws while we walk the tree.
    const std::string location =
        e.mark.is_null() ? std::string()
                         : fmt::format("line {}, column {}", e.mark.line + 1, e.mark.column + 1);
    throw FormatError(yaml_file, location, "invalid YAML: " + e.msg);
  }
}

OccupancyGrid loadRosMap(const fs::path& yaml_file) {
  const RosMapMetadata meta = readRosMapYaml(yaml_file);
  RasterImage img;
  try {
    img = readImage(meta.image);
  } catch (const FormatError& e) {
    // Name both files: the YAML that was asked for and the image that is broken.
    throw FormatError(yaml_file, "field 'image'", e.what());
  }
  OccupancyGrid grid(img.width, img.height, meta.resolution, meta.origin, CellState::Unknown);
  const PixelClassifier classify(meta, img);
  for (int y = 0; y < img.height; ++y) {
    // The image's top row is the map's top row; grid row 0 is the bottom.
    const int row = img.height - 1 - y;
    for (int x = 0; x < img.width; ++x) grid.set(Cell{x, row}, classify(x, y));
  }
  return grid;
}

void saveRosMap(const OccupancyGrid& grid, const fs::path& yaml_file) {
  if (yaml_file.extension() != ".yaml") {
    throw FormatError(yaml_file, "",
                      fmt::format("cannot save a ROS map: the YAML file name must end in .yaml, "
                                  "got extension '{}'",
                                  yaml_file.extension().string()));
  }
  if (grid.width() <= 0 || grid.height() <= 0) {
    throw FormatError(yaml_file, "", "cannot save an empty grid");
  }
  fs::path image_file = yaml_file;
  image_file.replace_extension(".pgm");

  // Nav2 map_saver's trinary values: 0 occupied, 254 free, 205 unknown.
  std::vector<std::uint8_t> gray(grid.cellCount());
  std::size_t i = 0;
  for (int y = 0; y < grid.height(); ++y) {
    const int row = grid.height() - 1 - y;  // PGM is written top row first
    for (int x = 0; x < grid.width(); ++x) {
      switch (grid.at(Cell{x, row})) {
        case CellState::Free:
          gray[i] = 254;
          break;
        case CellState::Occupied:
          gray[i] = 0;
          break;
        case CellState::Unknown:
          gray[i] = 205;
          break;
      }
      ++i;
    }
  }

  // free_thresh 0.196 < occ(205) = 50/255 = 0.19608, so unknown cells read back as unknown;
  // "{}" prints the shortest representation that round-trips, so the metadata reads back exactly.
  const std::string name = image_file.filename().string();
  const Pose2& o = grid.origin();
  const std::string yaml = fmt::format(
      "image: {}\n"
      "mode: trinary\n"
      "resolution: {}\n"
      "origin: [{}, {}, {}]\n"
      "negate: 0\n"
      "occupied_thresh: 0.65\n"
      "free_thresh: 0.196\n",
      isPlainSafe(name) ? name : yamlQuoted(name), grid.resolution(), o.x, o.y, o.yaw);

  try {
    AtomicOutputGroup out;
    out.write(image_file, encodePgm(grid.width(), grid.height(), gray));
    out.write(yaml_file, yaml);
    out.commit();
  } catch (const std::runtime_error& e) {
    throw FormatError(yaml_file, "", std::string("cannot save the map: ") + e.what());
  }
}

}  // namespace ofnav::io
