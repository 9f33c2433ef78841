#include "shard_study.hpp"

#include <fmt/core.h>

#include <unistd.h>

#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <map>
#include <set>
#include <string_view>

#include "cli_common.hpp"
#include "ofnav/common/hash.hpp"
#include "ofnav/common/limits.hpp"
#include "ofnav/io/evaluation_shard.hpp"
#include "ofnav/io/format_error.hpp"
#include "ofnav/io/scenario_loader.hpp"

namespace ofnav::cli {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr std::string_view kManifestFormat = "ofnav-shard";
constexpr int kManifestVersion = 1;

std::string hex(std::uint64_t h) { return fmt::format("fnv1a64:{:016x}", h); }

std::string bytesOf(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw io::FormatError(file, "", "cannot open it to compute its checksum");
  return std::string(std::istreambuf_iterator<char>(in), {});
}

template <class T>
std::string_view raw(const T& v) {
  return std::string_view(reinterpret_cast<const char*>(&v), sizeof v);
}

std::string shown(const json& v) {
  return v.dump(-1, ' ', false, json::error_handler_t::replace).substr(0, 80);
}

/// Reads manifest fields, naming the field at fault.
struct ManifestReader {
  fs::path file;
  [[noreturn]] void fail(const std::string& field, const std::string& message) const {
    throw io::FormatError(file, "field '" + field + "'", message);
  }
  const json& at(const json& o, const std::string& key) const {
    const auto it = o.find(key);
    if (it == o.end()) fail(key, "missing");
    return *it;
  }
  std::string text(const json& o, const std::string& key) const {
    const json& v = at(o, key);
    if (!v.is_string()) fail(key, "expected a string, got " + shown(v));
    return v.get<std::string>();
  }
  std::uint64_t whole(const json& o, const std::string& key) const {
    const json& v = at(o, key);
    if (!v.is_number_unsigned()) fail(key, "expected a whole number >= 0, got " + shown(v));
    return v.get<std::uint64_t>();
  }
};

bool isOption(const std::string& token, std::string_view name) {
  return token == name || (token.size() > name.size() && token.compare(0, name.size(), name) == 0 &&
                           token[name.size()] == '=');
}

}  // namespace

std::string scenarioChecksum(const fs::path& file, const Scenario& scenario) {
  std::uint64_t h = fnv1a64(io::resolvedScenarioYaml(file));
  const OccupancyGrid& grid = scenario.map().grid();
  const int width = grid.width(), height = grid.height();
  const double resolution = grid.resolution();
  const Pose2 origin = grid.origin();
  h = fnv1a64(raw(width), h);
  h = fnv1a64(raw(height), h);
  h = fnv1a64(raw(resolution), h);
  h = fnv1a64(raw(origin.x), h);
  h = fnv1a64(raw(origin.y), h);
  h = fnv1a64(raw(origin.yaw), h);
  const auto cells = grid.cells();
  h = fnv1a64(std::string_view(reinterpret_cast<const char*>(cells.data()), cells.size_bytes()), h);
  for (const ObstacleGroupSpec& g : scenario.spec().obstacles) {
    if (g.model == MotionModel::Recorded) h = fnv1a64(bytesOf(g.recorded.file), h);
  }
  return hex(h);
}

std::string fileChecksum(const fs::path& file) { return hex(fnv1a64(bytesOf(file))); }

const std::string& binaryChecksum() {
  static const std::string checksum = [] {
    std::error_code ec;
    const fs::path self = fs::read_symlink("/proc/self/exe", ec);
    return ec ? std::string("unknown") : fileChecksum(self);
  }();
  return checksum;
}

void checkShardSize(const eval::Shard& shard, std::size_t runs, std::size_t configs) {
  const std::size_t records = shard.runsOf(runs).size() * configs;
  if (records > kMaxShardRecords) {
    const std::size_t per_shard = kMaxShardRecords / configs;
    throw InputError(fmt::format(
        "--shard {}/{}: {} runs x {} configurations is {} records per scenario, more than the "
        "{} a shard holds: use --shard K/N with N at least {}",
        shard.index, shard.count, shard.runsOf(runs).size(), configs, records, kMaxShardRecords,
        (runs + per_shard - 1) / per_shard));
  }
}

ShardManifest shardManifest(const eval::Shard& shard, std::size_t runs, std::uint64_t seed,
                            std::vector<StudyScenario> scenarios, const std::string& model_file,
                            int threads, double wall_time_s) {
  ShardManifest m;
  const std::vector<std::string>& args = commandArgs();
  m.subcommand = args.empty() ? std::string() : args.front();
  m.args.assign(args.begin() + (args.empty() ? 0 : 1), args.end());
  m.command = commandLine();
  m.commit = gitCommit();
  m.binary = binaryChecksum();
  m.shard = shard;
  m.runs = runs;
  m.seed = seed;
  m.run_indices = shard.runsOf(runs);
  m.scenarios = std::move(scenarios);
  if (!model_file.empty()) {
    m.model_file = model_file;
    m.model_checksum = fileChecksum(model_file);
  }
  char host[256] = {};
  m.host = gethostname(host, sizeof host - 1) == 0 ? host : "unknown";
  m.threads = threads;
  m.finished_utc = today();
  m.wall_time_s = wall_time_s;
  return m;
}

std::string manifestJson(const ShardManifest& m) {
  json j;
  j["format"] = kManifestFormat;
  j["version"] = kManifestVersion;
  j["subcommand"] = m.subcommand;
  j["args"] = m.args;
  j["command"] = m.command;
  j["commit"] = m.commit;
  j["binary"] = m.binary;
  j["shard"] = {{"index", m.shard.index}, {"count", m.shard.count}};
  j["runs"] = m.runs;
  j["seed"] = m.seed;
  j["run_indices"] = m.run_indices;
  j["scenarios"] = json::array();
  for (const StudyScenario& s : m.scenarios) {
    j["scenarios"].push_back({{"folder", s.folder}, {"file", s.file}, {"checksum", s.checksum}});
  }
  j["model"] = m.model_file.empty()
                   ? json(nullptr)
                   : json{{"file", m.model_file}, {"checksum", m.model_checksum}};
  j["host"] = m.host;
  j["threads"] = m.threads;
  j["finished_utc"] = m.finished_utc;
  j["wall_time_s"] = m.wall_time_s;
  return j.dump(2) + "\n";
}

ShardManifest readManifest(const fs::path& folder) {
  const fs::path file = folder / kShardManifestFile;
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    throw io::FileAccessError(folder, "not a shard folder: no such folder", ENOENT);
  }
  if (!fs::exists(file, ec)) {
    throw io::FileAccessError(file,
                              "not a shard folder: no manifest.json (was the shard run with "
                              "--shard, and did it finish?)",
                              ENOENT);
  }
  json j;
  try {
    j = json::parse(bytesOf(file));
  } catch (const json::parse_error& e) {
    throw io::FormatError(file, "byte " + std::to_string(e.byte), std::string("not JSON: ") + e.what());
  } catch (const json::exception& e) {  // a number out of range
    throw io::FormatError(file, "", std::string("not readable JSON: ") + e.what());
  }
  const ManifestReader r{file};
  if (!j.is_object()) r.fail("format", "expected a JSON object");
  if (r.text(j, "format") != kManifestFormat) {
    r.fail("format", "expected '" + std::string(kManifestFormat) + "', got '" + r.text(j, "format") + "'");
  }
  if (r.whole(j, "version") != kManifestVersion) {
    r.fail("version", fmt::format("this build reads version {}, got {}", kManifestVersion,
                                  r.whole(j, "version")));
  }
  ShardManifest m;
  m.subcommand = r.text(j, "subcommand");
  if (m.subcommand != "eval" && m.subcommand != "compare") {
    r.fail("subcommand", "expected 'eval' or 'compare', got '" + m.subcommand + "'");
  }
  const json& args = r.at(j, "args");
  if (!args.is_array()) r.fail("args", "expected an array of strings");
  for (const json& a : args) {
    if (!a.is_string()) r.fail("args", "expected an array of strings, got " + shown(a));
    m.args.push_back(a.get<std::string>());
  }
  m.command = r.text(j, "command");
  m.commit = r.text(j, "commit");
  m.binary = r.text(j, "binary");
  const json& shard = r.at(j, "shard");
  m.shard = {r.whole(shard, "index"), r.whole(shard, "count")};
  if (m.shard.count == 0 || m.shard.index >= m.shard.count || m.shard.count > kMaxEvaluationRuns) {
    r.fail("shard", fmt::format("expected 0 <= index < count, got {}/{}", m.shard.index, m.shard.count));
  }
  m.runs = r.whole(j, "runs");
  if (m.runs > kMaxEvaluationRuns) {
    r.fail("runs", fmt::format("at most {}, got {}", kMaxEvaluationRuns, m.runs));
  }
  m.seed = r.whole(j, "seed");
  const json& indices = r.at(j, "run_indices");
  if (!indices.is_array()) r.fail("run_indices", "expected an array");
  for (const json& i : indices) {
    if (!i.is_number_unsigned()) r.fail("run_indices", "expected whole numbers, got " + shown(i));
    m.run_indices.push_back(i.get<std::size_t>());
  }
  if (m.run_indices != m.shard.runsOf(m.runs)) {
    r.fail("run_indices", fmt::format("not the runs i mod {} = {} of {} runs", m.shard.count,
                                      m.shard.index, m.runs));
  }
  const json& scenarios = r.at(j, "scenarios");
  if (!scenarios.is_array() || scenarios.empty()) r.fail("scenarios", "expected a non-empty array");
  for (const json& s : scenarios) {
    if (!s.is_object()) r.fail("scenarios", "expected objects, got " + shown(s));
    m.scenarios.push_back({r.text(s, "folder"), r.text(s, "file"), r.text(s, "checksum")});
  }
  const json& model = r.at(j, "model");
  if (!model.is_null()) {
    if (!model.is_object()) r.fail("model", "expected null or {file, checksum}");
    m.model_file = r.text(model, "file");
    m.model_checksum = r.text(model, "checksum");
  }
  m.host = r.text(j, "host");
  m.finished_utc = r.text(j, "finished_utc");
  const json& threads = r.at(j, "threads");
  if (!threads.is_number_integer()) r.fail("threads", "expected a whole number");
  m.threads = threads.get<int>();
  const json& wall = r.at(j, "wall_time_s");
  if (!wall.is_number()) r.fail("wall_time_s", "expected a number");
  m.wall_time_s = wall.get<double>();
  return m;
}

std::vector<std::string> studyArgs(const std::vector<std::string>& args) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    bool dropped = false;
    for (const char* option : {"--shard", "--out", "--threads"}) {
      if (a == option) {
        ++i;  // and its value
        dropped = true;
      } else if (isOption(a, option)) {
        dropped = true;
      }
    }
    if (isOption(a, "--quiet")) dropped = true;
    if (!dropped) out.push_back(a);
  }
  return out;
}

ShardedStudy::ShardedStudy(const std::vector<std::string>& folders) {
  if (folders.empty()) throw InputError("merge: no shard folders given");
  std::vector<ShardManifest> read;
  std::set<fs::path> seen;
  for (const std::string& f : folders) {
    read.push_back(readManifest(f));
    std::error_code ec;
    const fs::path canonical = fs::weakly_canonical(f, ec);
    if (!seen.insert(ec ? fs::path(f) : canonical).second) {
      throw InputError("merge: shard folder '" + f + "' is given twice");
    }
  }
  const ShardManifest& a = read.front();
  const std::vector<std::string> a_args = studyArgs(a.args);
  const auto quoted = [](const std::vector<std::string>& args) {
    std::string s;
    for (const auto& x : args) s += (s.empty() ? "" : " ") + x;
    return s;
  };
  const auto scenarioList = [](const ShardManifest& m) {
    std::string s;
    for (const StudyScenario& x : m.scenarios)
      s += (s.empty() ? "" : ", ") + x.folder + " " + x.checksum;
    return s;
  };
  const std::size_t n = a.shard.count;
  std::map<std::size_t, std::size_t> by_index;  // shard index -> position in `folders`
  for (std::size_t k = 0; k < read.size(); ++k) {
    const ShardManifest& b = read[k];
    const auto foreign = [&](const std::string& what, const std::string& theirs,
                             const std::string& ours) {
      return InputError(fmt::format(
          "merge: shard folder '{}' belongs to another study than '{}': {} '{}', not '{}'",
          folders[k], folders[0], what, theirs, ours));
    };
    if (b.subcommand != a.subcommand) throw foreign("subcommand", b.subcommand, a.subcommand);
    if (studyArgs(b.args) != a_args) {
      throw foreign("arguments (apart from --shard, --out, --threads, --quiet)",
                    quoted(studyArgs(b.args)), quoted(a_args));
    }
    if (b.commit != a.commit) throw foreign("commit", b.commit, a.commit);
    if (b.binary != a.binary) throw foreign("ofnav binary", b.binary, a.binary);
    if (b.shard.count != n) {
      throw foreign("shard count", std::to_string(b.shard.count), std::to_string(n));
    }
    if (b.seed != a.seed) throw foreign("seed", std::to_string(b.seed), std::to_string(a.seed));
    if (b.runs != a.runs) throw foreign("runs", std::to_string(b.runs), std::to_string(a.runs));
    if (scenarioList(b) != scenarioList(a)) {
      throw foreign("scenario checksums", scenarioList(b), scenarioList(a));
    }
    if (b.model_checksum != a.model_checksum) {
      throw foreign("model checksum", b.model_checksum, a.model_checksum);
    }
    const auto [at, inserted] = by_index.emplace(b.shard.index, k);
    if (!inserted) {
      throw InputError(fmt::format("merge: shard folders '{}' and '{}' are both shard {}/{}",
                                   folders[at->second], folders[k], b.shard.index, n));
    }
  }
  for (std::size_t index = 0; index < n; ++index) {
    if (!by_index.count(index)) {
      throw InputError(fmt::format(
          "merge: shard {}/{} is missing (run it with --shard {}/{}, or pass its folder): got "
          "{} of {} shard folders",
          index, n, index, n, read.size(), n));
    }
  }
  // The merge re-runs the figures' episodes: with the shards' code.
  if (a.commit != gitCommit()) {
    throw InputError(fmt::format(
        "merge: the shards were run by ofnav at commit {}, this is ofnav at commit {}: merge "
        "with a build of the shards' commit",
        a.commit, gitCommit()));
  }
  for (const auto& [index, k] : by_index) {
    folders_.push_back(folders[k]);
    manifests_.push_back(std::move(read[k]));
  }
}

double ShardedStudy::wallTime() const {
  double s = 0.0;
  for (const ShardManifest& m : manifests_) s += m.wall_time_s;
  return s;
}

std::vector<std::string> ShardedStudy::mergedArgs(const std::string& out) const {
  std::vector<std::string> args = {first().subcommand};
  for (const std::string& a : studyArgs(first().args)) args.push_back(a);
  args.push_back("--out");
  args.push_back(out);
  return args;
}

void ShardedStudy::checkScenarios(const std::vector<StudyScenario>& now) const {
  const std::vector<StudyScenario>& ran = first().scenarios;
  for (const StudyScenario& s : now) {
    const StudyScenario* match = nullptr;
    for (const StudyScenario& r : ran) {
      if (r.folder == s.folder) match = &r;
    }
    if (!match) {
      throw InputError("merge: the shards did not run scenario '" + s.folder + "' (" + s.file + ")");
    }
    if (match->checksum != s.checksum) {
      throw InputError(fmt::format(
          "merge: {}: the scenario has changed since the shards ran (checksum {}, the shards' {}): "
          "its figures would show other episodes than its runs",
          s.file, s.checksum, match->checksum));
    }
  }
  if (now.size() != ran.size()) {
    throw InputError(fmt::format("merge: the shards ran {} scenarios, the command now loads {}",
                                 ran.size(), now.size()));
  }
}

void ShardedStudy::checkModel(const std::string& file, const std::string& checksum) const {
  if (checksum != first().model_checksum) {
    throw InputError(fmt::format(
        "merge: {}: the model has changed since the shards ran (checksum {}, the shards' {})", file,
        checksum.empty() ? "none" : checksum,
        first().model_checksum.empty() ? "none" : first().model_checksum));
  }
}

eval::EvaluationResult ShardedStudy::merged(const std::string& folder) const {
  std::vector<eval::EvaluationResult> parts;
  for (std::size_t k = 0; k < folders_.size(); ++k) {
    eval::EvaluationResult part = io::readShardFiles(fs::path(folders_[k]) / folder);
    if (part.shard != manifests_[k].shard || part.runs != manifests_[k].runs ||
        part.seed != manifests_[k].seed) {
      throw InputError(fmt::format(
          "merge: {}: the records are of shard {}/{} ({} runs, seed {}), the manifest's of {}/{} "
          "({} runs, seed {})",
          (fs::path(folders_[k]) / folder / io::kShardRecordsFile).string(),
          part.shard ? part.shard->index : 0, part.shard ? part.shard->count : 0, part.runs,
          part.seed, manifests_[k].shard.index, manifests_[k].shard.count, manifests_[k].runs,
          manifests_[k].seed));
    }
    parts.push_back(std::move(part));
  }
  try {
    return eval::mergeShards(std::move(parts));
  } catch (const std::invalid_argument& e) {
    std::string list;
    for (std::size_t k = 0; k < folders_.size(); ++k) {
      list += fmt::format("{}{}: {}", list.empty() ? "" : ", ", k, folders_[k]);
    }
    throw InputError(fmt::format("merge: {}: {} (shard folders {})", folder, e.what(), list));
  }
}

}  // namespace ofnav::cli
