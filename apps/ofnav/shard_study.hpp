// Sharded studies (docs/cluster.md): the manifest a shard of `ofnav eval` or `ofnav compare`
// writes next to its partial results, and the checks `ofnav merge` makes before it merges the
// shards of one study into exactly what the unsharded command writes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "ofnav/eval/evaluation.hpp"

namespace ofnav::cli {

inline constexpr const char* kShardManifestFile = "manifest.json";

/// One scenario of a study: the folder its results go to ("." for `ofnav eval`), its file as
/// the command resolved it, and the checksum of its content (scenarioChecksum).
struct StudyScenario {
  std::string folder;
  std::string file;
  std::string checksum;
};

/// What a shard records about itself (manifest.json).
struct ShardManifest {
  std::string subcommand;         ///< "eval" or "compare"
  std::vector<std::string> args;  ///< the arguments after the subcommand, as given
  std::string command;            ///< the whole command line, for people
  std::string commit;             ///< the commit the binary was built from
  std::string binary;             ///< binaryChecksum() of the binary that ran the shard
  eval::Shard shard;
  std::size_t runs = 0;  ///< the whole study's
  std::uint64_t seed = 0;
  std::vector<std::size_t> run_indices;  ///< the runs this shard covers
  std::vector<StudyScenario> scenarios;
  std::string model_file;      ///< empty when no configuration uses a model
  std::string model_checksum;  ///< fileChecksum of model_file
  // Provenance, not compared: where, how fast and when the shard ran.
  std::string host;
  int threads = 0;
  std::string finished_utc;
  double wall_time_s = 0.0;
};

/// "fnv1a64:" and 16 hex digits (common/hash.hpp) of a scenario as it runs: its resolved
/// configuration (what --print-config prints: every value, `base:` merged, file names
/// absolute), its map's cells and geometry, and the bytes of its recorded-traffic files.
std::string scenarioChecksum(const std::filesystem::path& file, const Scenario& scenario);
/// The same of a file's bytes. Throws io::FormatError naming the file when it cannot be read.
std::string fileChecksum(const std::filesystem::path& file);
/// fileChecksum of this process's own binary ("unknown" when /proc/self/exe cannot be read):
/// the commit is taken when the build is configured, so it cannot tell two builds apart.
const std::string& binaryChecksum();

/// Throws InputError when the shard would hold more records per scenario than a shard file may
/// (kMaxShardRecords), naming the N that would do: checked before anything runs.
void checkShardSize(const eval::Shard& shard, std::size_t runs, std::size_t configs);

/// The manifest of the shard this process ran: the command from commandArgs() (its first
/// argument is the subcommand), the commit, the shard's runs, and the model's checksum when
/// `model_file` is not empty.
ShardManifest shardManifest(const eval::Shard& shard, std::size_t runs, std::uint64_t seed,
                            std::vector<StudyScenario> scenarios, const std::string& model_file,
                            int threads, double wall_time_s);

std::string manifestJson(const ShardManifest& manifest);
/// Reads `folder`/manifest.json. Throws io::FormatError naming the file, the field and the value.
ShardManifest readManifest(const std::filesystem::path& folder);

/// The arguments that define the study: `args` without --shard, --out, --threads and --quiet
/// (where the results go, and how many threads compute them, do not change them).
std::vector<std::string> studyArgs(const std::vector<std::string>& args);

/// The shards of one study, checked (`ofnav merge`).
class ShardedStudy {
 public:
  /// Reads every folder's manifest and checks that they are the shards of one study: the same
  /// subcommand, study arguments (studyArgs), commit, binary, scenario and model checksums and
  /// shard count, each shard once and none missing; and that this binary is of their commit.
  /// Throws InputError naming the folder at fault, io::FormatError for a missing or malformed
  /// manifest.
  explicit ShardedStudy(const std::vector<std::string>& folders);

  const ShardManifest& first() const { return manifests_.front(); }
  std::size_t count() const { return manifests_.size(); }
  /// The shards' wall times added [s].
  double wallTime() const;
  /// The arguments of the unsharded command the merge stands for: shard 0's, without --shard,
  /// with `out` as --out.
  std::vector<std::string> mergedArgs(const std::string& out) const;

  /// Checks that the scenarios the merged command loads are the ones the shards ran on (the
  /// same folders, files and checksums). Throws InputError naming the file that changed.
  void checkScenarios(const std::vector<StudyScenario>& now) const;
  /// Checks that `checksum` of `file` is the model the shards ran with.
  void checkModel(const std::string& file, const std::string& checksum) const;
  /// The whole evaluation of the scenario in `folder` (eval::mergeShards of every shard's
  /// FOLDER/records.json and step_times.bin). Throws InputError naming the shard folder whose
  /// records do not fit, io::FormatError for a malformed file.
  eval::EvaluationResult merged(const std::string& folder) const;

 private:
  std::vector<std::string> folders_;      ///< by shard index
  std::vector<ShardManifest> manifests_;  ///< by shard index
};

}  // namespace ofnav::cli
