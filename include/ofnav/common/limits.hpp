// Every limit on what an input may ask for, in one place (docs/robustness.md lists them with the
// errors they give). They keep a broken or hostile file from exhausting the machine: each is
// checked before the memory it bounds is allocated, and a refusal names the limit.
#pragma once

#include <cstddef>

namespace ofnav {

/// Bytes of one input file (a map, image, scenario, recording, model or configuration): 2^28,
/// 256 MiB. Devices and pipes are read up to it too.
inline constexpr std::size_t kMaxInputFileBytes = std::size_t{1} << 28;

/// Cells of one map, loaded or generated: 2^25 = 33,554,432, a 290 m square at 0.05 m. At about
/// 27 bytes a cell for the grid, its distance field and planning map, under 1 GB.
inline constexpr std::size_t kMaxGridCells = std::size_t{1} << 25;

/// Steps of one episode (a scenario's or a learning episode's max_steps): 10^6, 14 h at 20 Hz.
inline constexpr int kMaxEpisodeSteps = 1'000'000;

/// Dynamic obstacles of one scenario, every group's together (a recorded group counts the
/// tracks it replays).
inline constexpr std::size_t kMaxScenarioObstacles = 10'000;

/// Rows of one recording (samples of all its tracks together): 2^22 = 4,194,304, about 400
/// times ETH's largest sequence.
inline constexpr std::size_t kMaxRecordedRows = std::size_t{1} << 22;

/// Runs of one evaluation (`--runs`), and so shards of one study (`--shard K/N`): 10^6.
inline constexpr std::size_t kMaxEvaluationRuns = 1'000'000;

/// (run, configuration) records of one shard's scenario (records.json, about 1 kB each): 200,000,
/// so that the file stays under kMaxInputFileBytes. A larger study takes more shards.
inline constexpr std::size_t kMaxShardRecords = 200'000;

/// Obstacle states a traced episode keeps (max_steps x obstacles): 2^24, 800 MB.
inline constexpr std::size_t kMaxTracedObstacleStates = std::size_t{1} << 24;

}  // namespace ofnav
