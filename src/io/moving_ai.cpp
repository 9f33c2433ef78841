#include "ofnav/io/moving_ai.hpp"

#include <fmt/format.h>

#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <system_error>

#include "file_text.hpp"
#include "ofnav/io/format_error.hpp"

namespace ofnav::io {

namespace fs = std::filesystem;

namespace {

// The largest Moving AI benchmark maps are a few thousand cells on a side; the limit only
// stops a corrupt header from describing an absurd grid.
constexpr long long kMaxSide = 1 << 16;

/// The file's lines without their terminator: LF or CRLF, the last one possibly unterminated.
std::vector<std::string_view> splitLines(std::string_view text) {
  std::vector<std::string_view> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back(line);
    start = end + 1;
  }
  return lines;
}

bool isBlankLine(std::string_view line) {
  return detail::splitFields(line).empty();
}

std::string lineLocation(std::size_t index) {
  return fmt::format("line {}", index + 1);
}

std::optional<long long> parseInteger(std::string_view s) {
  long long v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

std::optional<double> parseReal(std::string_view s) {
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

}  // namespace

OccupancyGrid loadMovingAiMap(const fs::path& file, double resolution) {
  if (!(std::isfinite(resolution) && resolution > 0.0)) {
    throw std::invalid_argument(
        fmt::format("loadMovingAiMap: resolution must be positive and finite, got {}", resolution));
  }
  const std::string text = detail::readWholeFile(file);
  const std::vector<std::string_view> lines = splitLines(text);

  // Header: "type octile", "height H", "width W" (in any order), then "map".
  std::optional<int> height;
  std::optional<int> width;
  bool have_type = false;
  std::size_t i = 0;
  for (;; ++i) {
    if (i == lines.size()) {
      throw FormatError(file, lineLocation(i),
                        "the file ends before the 'map' line that starts the grid");
    }
    const std::vector<std::string_view> f = detail::splitFields(lines[i]);
    if (f.empty()) continue;
    if (f.size() == 1 && f[0] == "map") break;
    const std::string loc = lineLocation(i);
    if (f[0] == "type") {
      if (f.size() != 2 || f[1] != "octile") {
        throw FormatError(
            file, loc,
            fmt::format("expected 'type octile', got '{}'", detail::printable(lines[i], 40)));
      }
      have_type = true;
    } else if (f[0] == "height" || f[0] == "width") {
      std::optional<int>& target = f[0] == "height" ? height : width;
      if (target) throw FormatError(file, loc, fmt::format("duplicate '{}' header", f[0]));
      if (f.size() != 2) {
        throw FormatError(file, loc,
                          fmt::format("field '{}': expected '{} <number>', got '{}'", f[0], f[0],
                                      detail::printable(lines[i], 40)));
      }
      const std::optional<long long> v = parseInteger(f[1]);
      if (!v) {
        throw FormatError(file, loc,
                          fmt::format("field '{}': expected a positive integer, got '{}'", f[0],
                                      detail::printable(f[1], 40)));
      }
      if (*v < 1 || *v > kMaxSide) {
        throw FormatError(file, loc,
                          fmt::format("field '{}': must be in 1..{}, got {}", f[0], kMaxSide, *v));
      }
      target = static_cast<int>(*v);
    } else {
      throw FormatError(file, loc,
                        fmt::format("unexpected header line '{}' (expected 'type octile', "
                                    "'height H', 'width W' or 'map')",
                                    detail::printable(lines[i], 40)));
    }
  }
  const std::size_t map_line = i;
  for (const auto& [name, present] :
       {std::pair{"type", have_type}, std::pair{"height", height.has_value()},
        std::pair{"width", width.has_value()}}) {
    if (!present) {
      throw FormatError(file, lineLocation(map_line),
                        fmt::format("missing header field '{}' before 'map'", name));
    }
  }
  const int h = *height;
  const int w = *width;
  if (static_cast<std::size_t>(h) * static_cast<std::size_t>(w) > kMaxGridCells) {
    throw FormatError(file, lineLocation(map_line),
                      fmt::format("height {} x width {} = {} cells exceeds the limit of {} cells",
                                  h, w, static_cast<std::size_t>(h) * w, kMaxGridCells));
  }

  // Check the shape of the whole grid before allocating it, so the allocation is bounded by
  // the file's size whatever the header claims.
  const std::size_t first_row = map_line + 1;
  std::size_t content_end = lines.size();  // one past the last non-blank line
  while (content_end > first_row && isBlankLine(lines[content_end - 1])) --content_end;
  for (int y = 0; y < h; ++y) {
    const std::size_t li = first_row + static_cast<std::size_t>(y);
    if (li >= content_end) {
      throw FormatError(file, lineLocation(li),
                        fmt::format("expected {} map rows after 'map' (line {}), found only {}", h,
                                    map_line + 1, y));
    }
    if (lines[li].size() != static_cast<std::size_t>(w)) {
      throw FormatError(
          file, lineLocation(li),
          fmt::format("map row {} has {} characters, expected width {}", y, lines[li].size(), w));
    }
  }
  for (std::size_t li = first_row + static_cast<std::size_t>(h); li < lines.size(); ++li) {
    if (!isBlankLine(lines[li])) {
      throw FormatError(file, lineLocation(li),
                        fmt::format("unexpected content after the {} map rows: '{}'", h,
                                    detail::printable(lines[li], 40)));
    }
  }

  OccupancyGrid grid(w, h, resolution, Pose2{}, CellState::Free);
  for (int y = 0; y < h; ++y) {
    const std::size_t li = first_row + static_cast<std::size_t>(y);
    const std::string_view row = lines[li];
    for (int x = 0; x < w; ++x) {
      const char c = row[static_cast<std::size_t>(x)];
      CellState s = CellState::Free;
      switch (c) {
        case '.':
        case 'G':
        case 'S':
          s = CellState::Free;
          break;
        case '@':
        case 'O':
        case 'T':
        case 'W':
          s = CellState::Occupied;
          break;
        default:
          throw FormatError(file, fmt::format("line {}, column {}", li + 1, x + 1),
                            fmt::format("unexpected map character '{}' (passable: . G S; "
                                        "blocked: @ O T W)",
                                        detail::printable(std::string_view(&c, 1), 40)));
      }
      grid.set(movingAiCell(x, y, h), s);
    }
  }
  return grid;
}

std::vector<MovingAiQuery> loadMovingAiScenario(const fs::path& file) {
  const std::string text = detail::readWholeFile(file);
  const std::vector<std::string_view> lines = splitLines(text);

  std::size_t i = 0;
  while (i < lines.size() && isBlankLine(lines[i])) ++i;
  if (i == lines.size()) {
    throw FormatError(file, lineLocation(i), "the file is empty, expected a 'version 1' header");
  }
  {
    const std::vector<std::string_view> f = detail::splitFields(lines[i]);
    if (f.size() != 2 || f[0] != "version" || (f[1] != "1" && f[1] != "1.0")) {
      throw FormatError(file, lineLocation(i),
                        fmt::format("expected the header 'version 1', got '{}'",
                                    detail::printable(lines[i], 40)));
    }
  }

  static constexpr std::array<const char*, 9> kFields = {"bucket",     "map",     "map_width",
                                                         "map_height", "start_x", "start_y",
                                                         "goal_x",     "goal_y",  "optimal_length"};

  std::vector<MovingAiQuery> queries;
  for (++i; i < lines.size(); ++i) {
    const std::vector<std::string_view> f = detail::splitFields(lines[i]);
    if (f.empty()) continue;
    const std::string loc = lineLocation(i);
    if (f.size() != kFields.size()) {
      throw FormatError(file, loc,
                        fmt::format("expected {} fields (bucket map width height start_x start_y "
                                    "goal_x goal_y optimal_length), got {}: '{}'",
                                    kFields.size(), f.size(), detail::printable(lines[i], 40)));
    }
    auto integer = [&](std::size_t k, long long min) {
      const std::optional<long long> v = parseInteger(f[k]);
      if (!v) {
        throw FormatError(file, loc,
                          fmt::format("field '{}': expected an integer, got '{}'", kFields[k],
                                      detail::printable(f[k], 40)));
      }
      if (*v < min || *v > kMaxSide) {
        throw FormatError(
            file, loc,
            fmt::format("field '{}': must be in {}..{}, got {}", kFields[k], min, kMaxSide, *v));
      }
      return static_cast<int>(*v);
    };
    MovingAiQuery q;
    q.line = static_cast<int>(i + 1);
    q.bucket = integer(0, 0);
    q.map = std::string(f[1]);
    q.map_width = integer(2, 1);
    q.map_height = integer(3, 1);
    q.start_x = integer(4, 0);
    q.start_y = integer(5, 0);
    q.goal_x = integer(6, 0);
    q.goal_y = integer(7, 0);
    // A query outside its own map cannot be planned; report it here rather than as an
    // out-of-range cell deep inside a planner.
    auto inside = [&](std::size_t k, int v, int limit, const char* limit_name) {
      if (v >= limit) {
        throw FormatError(file, loc,
                          fmt::format("field '{}': {} is outside the map ({} {})", kFields[k], v,
                                      limit_name, limit));
      }
    };
    inside(4, q.start_x, q.map_width, "map_width");
    inside(5, q.start_y, q.map_height, "map_height");
    inside(6, q.goal_x, q.map_width, "map_width");
    inside(7, q.goal_y, q.map_height, "map_height");
    const std::optional<double> len = parseReal(f[8]);
    if (!len || !std::isfinite(*len) || *len < 0.0) {
      throw FormatError(file, loc,
                        fmt::format("field 'optimal_length': expected a non-negative number, "
                                    "got '{}'",
                                    detail::printable(f[8], 40)));
    }
    q.optimal_length = *len;
    queries.push_back(std::move(q));
  }
  return queries;
}

}  // namespace ofnav::io
