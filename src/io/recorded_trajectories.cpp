#include "ofnav/io/recorded_trajectories.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string_view>

#include "file_text.hpp"
#include "ofnav/common/limits.hpp"
#include "ofnav/io/format_error.hpp"

namespace ofnav::io {

std::vector<RecordedTrack> loadRecordedTrajectories(const std::filesystem::path& file,
                                                    double seconds_per_frame_id,
                                                    const RecordedTransform& transform) {
  if (!(std::isfinite(seconds_per_frame_id) && seconds_per_frame_id > 0.0)) {
    throw std::invalid_argument(fmt::format(
        "seconds_per_frame_id must be positive and finite, got {}", seconds_per_frame_id));
  }
  const std::string text = detail::readWholeFile(file);
  struct Row {
    double frame;
    int track;
    Vec2 p;
    int line;
  };
  std::vector<Row> rows;
  static constexpr const char* kFields[4] = {"frame_id", "track_id", "x", "y"};
  std::size_t start = 0;
  int line_no = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::string_view line(text.data() + start, end - start);
    start = end + 1;
    ++line_no;
    const auto f = detail::splitFields(line);
    if (f.empty()) continue;
    const std::string where = fmt::format("line {}", line_no);
    if (rows.size() == kMaxRecordedRows) {
      throw FormatError(file, where,
                        fmt::format("more than {} rows: the limit on a recording's samples",
                                    kMaxRecordedRows));
    }
    if (f.size() != 4) {
      throw FormatError(file, where,
                        fmt::format("expected 4 fields (frame_id track_id x y), got {}", f.size()));
    }
    double v[4];
    for (int k = 0; k < 4; ++k) {
      const auto r = std::from_chars(f[k].data(), f[k].data() + f[k].size(), v[k]);
      if (r.ec != std::errc() || r.ptr != f[k].data() + f[k].size() || !std::isfinite(v[k])) {
        throw FormatError(file, where,
                          fmt::format("field '{}': expected a finite number, got '{}'", kFields[k],
                                      detail::printable(f[k], 40)));
      }
    }
    if (v[1] != std::floor(v[1]) || std::abs(v[1]) > 1e9) {
      throw FormatError(file, where,
                        fmt::format("field 'track_id': expected an integer, got '{}'",
                                    detail::printable(f[1], 40)));
    }
    rows.push_back({v[0], static_cast<int>(v[1]), Vec2(v[2], v[3]), line_no});
  }
  if (rows.empty()) throw FormatError(file, "", "no trajectory rows");
  double first = rows.front().frame;
  for (const Row& r : rows) first = std::min(first, r.frame);
  std::map<int, std::vector<std::pair<TrajectorySample, int>>> by_track;
  for (const Row& r : rows) {
    const TrajectorySample sample{(r.frame - first) * seconds_per_frame_id, transform.apply(r.p)};
    // Finite rows can still overflow once scaled, rotated and offset (1e308 + an offset).
    if (!(std::isfinite(sample.t) && std::abs(sample.position.x()) <= 1e9 &&
          std::abs(sample.position.y()) <= 1e9)) {
      throw FormatError(file, fmt::format("line {}", r.line),
                        fmt::format("the row maps to t = {} s, (x, y) = ({}, {}) m in the map "
                                    "frame: expected finite, within 1e9 m",
                                    sample.t, sample.position.x(), sample.position.y()));
    }
    by_track[r.track].push_back({sample, r.line});
  }
  std::vector<RecordedTrack> tracks;
  for (auto& [id, samples] : by_track) {
    std::stable_sort(samples.begin(), samples.end(),
                     [](const auto& a, const auto& b) { return a.first.t < b.first.t; });
    RecordedTrack track;
    track.id = id;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      if (i > 0 && samples[i].first.t == samples[i - 1].first.t) {
        throw FormatError(file, fmt::format("line {}", samples[i].second),
                          fmt::format("track {} has two rows for the same frame (also line {})", id,
                                      samples[i - 1].second));
      }
      track.samples.push_back(samples[i].first);
    }
    tracks.push_back(std::move(track));
  }
  return tracks;
}

}  // namespace ofnav::io
