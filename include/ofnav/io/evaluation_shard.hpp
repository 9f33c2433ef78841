// A shard's partial evaluation (eval::EvaluationOptions::shard) as files, so that `ofnav merge`
// can rebuild the whole evaluation on another machine (docs/cluster.md):
//   records.json    every record of the shard, every field, numbers exact (shortest round-trip
//                   text; "inf", "-inf" and "nan" as strings), with the study it belongs to;
//   step_times.bin  every control step's wall-clock time, for the step-time percentiles: the
//                   magic "OFNAVST1", then for each record in records.json order its step count
//                   and each step's time in nanoseconds (the clock's resolution), all unsigned
//                   LEB128.
// Reading them back gives a result equal to the one written, field for field.
#pragma once

#include <filesystem>
#include <string>

#include "ofnav/eval/evaluation.hpp"

namespace ofnav::io {

inline constexpr const char* kShardRecordsFile = "records.json";
inline constexpr const char* kShardStepTimesFile = "step_times.bin";

struct ShardFiles {
  std::string records_json;
  std::string step_times;
};

/// The files of a partial result. Throws std::invalid_argument when `partial` is not one
/// (EvaluationResult::shard unset).
ShardFiles shardFiles(const eval::EvaluationResult& partial);

/// Reads `folder`/records.json and `folder`/step_times.bin back. Throws FormatError naming the
/// file, the field (e.g. "records[12].outcome") and the value at fault, and FileAccessError when
/// a file is missing.
eval::EvaluationResult readShardFiles(const std::filesystem::path& folder);

}  // namespace ofnav::io
