// `ofnav merge`: the shards of a sharded `ofnav eval` or `ofnav compare` (--shard K/N, run as a
// cluster's job array) into exactly what the unsharded command writes (docs/cluster.md).
#include <fmt/core.h>

#include <algorithm>
#include <filesystem>

#include "cli_common.hpp"
#include "shard_study.hpp"

namespace ofnav::cli {

namespace {

namespace fs = std::filesystem;

struct MergeArgs {
  std::string out;
  std::vector<std::string> shards;
};

int mergeCommand(const MergeArgs& m) {
  // Everything is checked before anything is written: the manifests here, the scenarios, model
  // and records in the command, which stages its output until it is complete.
  const ShardedStudy study(m.shards);
  // The output replaces --out as a whole: it must not be, or hold, a shard folder.
  const auto normal = [](const std::string& p) {
    std::error_code ec;
    const fs::path c = fs::weakly_canonical(fs::absolute(p), ec);
    return ec ? fs::absolute(p).lexically_normal() : c;
  };
  const fs::path out = normal(m.out);
  for (const std::string& shard : m.shards) {
    const fs::path s = normal(shard);
    const auto [end, rest] = std::mismatch(out.begin(), out.end(), s.begin(), s.end());
    if (end == out.end()) {
      throw InputError("--out '" + m.out + "' is or holds the shard folder '" + shard +
                       "', which the merged output would replace");
    }
  }
  const std::vector<std::string> args = study.mergedArgs(m.out);
  setCommandLine(args);  // the outputs' provenance: the unsharded command this stands for
  fmt::print(stderr, "ofnav merge: {} shards of `{}`\n", study.count(), commandLine());
  return study.first().subcommand == "eval" ? mergeEvalStudy(args, study)
                                            : mergeCompareStudy(args, study);
}

}  // namespace

void registerMergeCommand(CLI::App& app, Action& action) {
  auto a = std::make_shared<MergeArgs>();
  CLI::App* c = app.add_subcommand(
      "merge",
      "Merge the shard folders of one `ofnav eval` or `ofnav compare --shard K/N` study into the "
      "outputs the unsharded command writes (runs.csv byte-identical; docs/cluster.md). A "
      "missing, duplicated or foreign shard is bad input (exit 2, nothing written).");
  c->add_option("--out", a->out, "Output folder, as the unsharded command's --out")->required();
  c->add_option("shards", a->shards, "The shard folders (each holds a manifest.json), all N")
      ->required();
  c->callback([a, &action] { action = [a] { return mergeCommand(*a); }; });
}

}  // namespace ofnav::cli
