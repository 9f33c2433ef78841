// Reads recorded trajectories in the plain ETH/UCY format: whitespace-separated rows
// `frame_id track_id x y` (blank lines are skipped). See sim/recorded_trajectories.hpp for how
// they are replayed.
#pragma once

#include <filesystem>
#include <vector>

#include "ofnav/world/recorded_trajectories.hpp"

namespace ofnav::io {

/// Tracks sorted by id, samples by time. Time = (frame_id - first frame_id in the file) *
/// seconds_per_frame_id; positions go through `transform`. Throws FormatError naming the file,
/// the line and the field for a non-numeric or non-finite value, a wrong field count, a repeated
/// (frame, track) pair, more than kMaxRecordedRows rows, or an empty file;
/// std::invalid_argument for seconds_per_frame_id <= 0.
std::vector<RecordedTrack> loadRecordedTrajectories(const std::filesystem::path& file,
                                                    double seconds_per_frame_id,
                                                    const RecordedTransform& transform = {});

}  // namespace ofnav::io
