// GCC 12 reports a false -Wrestrict in std::operator+(const char*, std::string&&) once inlined
// (GCC bug 105651, fixed in GCC 13); the string building below is ordinary.
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ == 12
#pragma GCC diagnostic ignored "-Wrestrict"
#endif

#include "ofnav/io/evaluation_shard.hpp"

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <cstdint>
#include <limits>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string_view>

#include "file_text.hpp"
#include "ofnav/common/limits.hpp"
#include "ofnav/io/format_error.hpp"

namespace ofnav::io {

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

constexpr std::string_view kRecordsFormat = "ofnav-shard-records";
constexpr int kRecordsVersion = 2;
constexpr char kStepTimesMagic[8] = {'O', 'F', 'N', 'A', 'V', 'S', 'T', '1'};
constexpr std::uint64_t kMaxStepTimeNs = 86'400'000'000'000ULL;  // a day

json number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}

/// Counter names are string_views into the controllers' own literals; read back, they point
/// into this process-wide set (a handful of names, kept for the life of the process).
std::string_view interned(const std::string& name) {
  static std::mutex mutex;
  static std::set<std::string, std::less<>> names;
  std::lock_guard<std::mutex> lock(mutex);
  return *names.insert(name).first;
}

void putLeb128(std::string& out, std::uint64_t v) {
  do {
    unsigned char byte = v & 0x7f;
    v >>= 7;
    if (v != 0) byte |= 0x80;
    out.push_back(static_cast<char>(byte));
  } while (v != 0);
}

/// A file's bytes one at a time, read in blocks.
class ByteStream {
 public:
  explicit ByteStream(const fs::path& file) {
    std::error_code ec;
    if (!fs::exists(file, ec)) throw FileAccessError(file, "cannot open: file does not exist", ENOENT);
    if (fs::is_directory(file, ec)) {
      throw FileAccessError(file, "cannot open: it is a directory, not a file", EISDIR);
    }
    in_.open(file, std::ios::binary);
    if (!in_) {
      const int error = errno;
      throw FileAccessError(file, std::string("cannot open: ") + std::strerror(error), error);
    }
  }
  bool get(unsigned char& byte) {
    if (at_ == size_) {
      in_.read(block_, sizeof block_);
      size_ = static_cast<std::size_t>(in_.gcount());
      at_ = 0;
      if (size_ == 0) return false;
    }
    byte = static_cast<unsigned char>(block_[at_++]);
    ++position_;
    return true;
  }
  /// Bytes read so far.
  std::uint64_t position() const { return position_; }

 private:
  std::ifstream in_;
  char block_[1 << 16];
  std::size_t at_ = 0, size_ = 0;
  std::uint64_t position_ = 0;
};

/// Walks a JSON document, naming the field at fault in every error.
class Fields {
 public:
  explicit Fields(const fs::path& file) : file_(file) {}

  [[noreturn]] void fail(const std::string& where, const std::string& message) const {
    throw FormatError(file_, where, message);
  }
  const json& at(const json& object, const std::string& where, const char* key) const {
    if (!object.is_object()) fail(where, "expected an object");
    const auto it = object.find(key);
    if (it == object.end()) fail(join(where, key), "missing");
    return *it;
  }
  std::uint64_t unsignedAt(const json& object, const std::string& where, const char* key) const {
    const json& v = at(object, where, key);
    if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<std::int64_t>() >= 0)) {
      fail(join(where, key), "expected a whole number >= 0, got " + shown(v));
    }
    return v.get<std::uint64_t>();
  }
  std::size_t sizeAt(const json& object, const std::string& where, const char* key,
                     std::uint64_t max = std::numeric_limits<std::uint32_t>::max()) const {
    const std::uint64_t v = unsignedAt(object, where, key);
    if (v > max) fail(join(where, key), "at most " + std::to_string(max) + ", got " + std::to_string(v));
    return static_cast<std::size_t>(v);
  }
  double doubleAt(const json& object, const std::string& where, const char* key) const {
    return doubleOf(at(object, where, key), join(where, key));
  }
  double doubleOf(const json& v, const std::string& where) const {
    if (v.is_number()) return v.get<double>();
    if (v.is_string()) {
      const std::string& s = v.get_ref<const std::string&>();
      if (s == "inf") return std::numeric_limits<double>::infinity();
      if (s == "-inf") return -std::numeric_limits<double>::infinity();
      if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
    }
    fail(where, "expected a number, \"inf\", \"-inf\" or \"nan\", got " + shown(v));
  }
  bool boolAt(const json& object, const std::string& where, const char* key) const {
    const json& v = at(object, where, key);
    if (!v.is_boolean()) fail(join(where, key), "expected true or false, got " + shown(v));
    return v.get<bool>();
  }
  const std::string& stringAt(const json& object, const std::string& where, const char* key) const {
    const json& v = at(object, where, key);
    if (!v.is_string()) fail(join(where, key), "expected a string, got " + shown(v));
    return v.get_ref<const std::string&>();
  }
  const json& arrayAt(const json& object, const std::string& where, const char* key,
                      std::size_t size = 0) const {
    const json& v = at(object, where, key);
    if (!v.is_array()) fail(join(where, key), "expected an array, got " + shown(v));
    if (size > 0 && v.size() != size) {
      fail(join(where, key), "expected " + std::to_string(size) + " elements, got " +
                                 std::to_string(v.size()));
    }
    return v;
  }
  /// The enumerator of E whose toString() is the field's text (E has `count` enumerators).
  template <class E>
  E enumAt(const json& object, const std::string& where, const char* key, int count) const {
    const std::string& s = stringAt(object, where, key);
    std::string known;
    for (int i = 0; i < count; ++i) {
      const E e = static_cast<E>(i);
      if (toString(e) == s) return e;
      known += (known.empty() ? "" : ", ") + std::string(toString(e));
    }
    fail(join(where, key), "unknown value '" + detail::printable(s, 40) + "' (known: " + known + ")");
  }
  static std::string join(const std::string& where, const char* key) {
    return where.empty() ? std::string(key) : where + "." + key;
  }
  static std::string shown(const json& v) {
    return detail::printable(v.dump(-1, ' ', false, json::error_handler_t::replace), 60);
  }

 private:
  fs::path file_;
};

json recordJson(const eval::RunRecord& r) {
  const EpisodeMetrics& m = r.metrics;
  json steps = json::object(), counters = json::array();
  for (std::size_t i = 0; i < kControlStatusCount; ++i) {
    steps[std::string(toString(static_cast<ControlStatus>(i)))] = m.controller.steps[i];
  }
  // [name, value] pairs, in the controller's order.
  for (const ControllerCounter& c : m.controller.counters) {
    counters.push_back({std::string(c.name), c.value});
  }
  return {{"run", r.run},
          {"run_seed", r.run_seed},
          {"config", r.config},
          {"start", {number(r.start.x), number(r.start.y), number(r.start.yaw)}},
          {"goal", {number(r.goal.x()), number(r.goal.y())}},
          {"optimal_time_s", number(r.optimal_time_s)},
          {"run_time_s", number(r.run_time_s)},
          {"setup_time_s", number(r.setup_time_s)},
          {"outcome", std::string(toString(m.outcome))},
          {"plan_status", std::string(toString(m.plan_status))},
          {"steps", m.steps},
          {"sim_time_s", number(m.sim_time_s)},
          {"planning_time_s", number(m.planning_time_s)},
          {"controller_time_s", number(m.controller_time_s)},
          {"step_times", m.step_times_s.size()},
          {"mean_speed_mps", number(m.mean_speed_mps)},
          {"path_length_m", number(m.path_length_m)},
          {"tracking_error_m", number(m.tracking_error_m)},
          {"min_separation_m", number(m.min_separation_m)},
          {"min_static_clearance_m", number(m.min_static_clearance_m)},
          {"collision_speed_mps", number(m.collision_speed_mps)},
          {"controller_steps", std::move(steps)},
          {"controller_counters", std::move(counters)},
          {"shield_checks", m.shield_checks},
          {"shield_interventions", m.shield_interventions},
          {"shield_evasions", m.shield_evasions},
          {"replans", m.replans},
          {"replanning_time_s", number(m.replanning_time_s)}};
}

}  // namespace

ShardFiles shardFiles(const eval::EvaluationResult& partial) {
  if (!partial.shard) {
    throw std::invalid_argument("shardFiles: the evaluation of '" + partial.scenario +
                                "' is not a shard's partial result");
  }
  json j;
  j["format"] = kRecordsFormat;
  j["version"] = kRecordsVersion;
  j["scenario"] = partial.scenario;
  j["runs"] = partial.runs;
  j["seed"] = partial.seed;
  j["shard"] = {{"index", partial.shard->index}, {"count", partial.shard->count}};
  j["configs"] = json::array();
  for (const eval::RunConfig& c : partial.configs) {
    j["configs"].push_back({{"name", c.name}, {"planner", c.planner}, {"controller", c.controller}});
  }
  j["barn_score"] = partial.barn_score;
  j["recovery"] = partial.recovery;
  j["reacting_groups"] = partial.reacting_groups;
  j["wall_time_s"] = number(partial.wall_time_s);
  j["records"] = json::array();
  ShardFiles files;
  files.step_times.assign(kStepTimesMagic, sizeof kStepTimesMagic);
  for (const eval::RunRecord& r : partial.records) {
    j["records"].push_back(recordJson(r));
    putLeb128(files.step_times, r.metrics.step_times_s.size());
    for (double t : r.metrics.step_times_s) {
      // Measured as std::chrono::duration<double>(steady_clock nanoseconds), so the nearest
      // whole nanosecond is exact and reads back to the same double.
      const double ns = std::round(t * 1e9);
      putLeb128(files.step_times, ns > 0 ? static_cast<std::uint64_t>(ns) : 0);
    }
  }
  files.records_json = j.dump(1) + "\n";
  return files;
}

eval::EvaluationResult readShardFiles(const fs::path& folder) {
  const fs::path records_file = folder / kShardRecordsFile;
  const fs::path times_file = folder / kShardStepTimesFile;
  const std::string text = detail::readWholeFile(records_file);
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw FormatError(records_file, "byte " + std::to_string(e.byte), std::string("not JSON: ") + e.what());
  } catch (const json::exception& e) {  // a number out of range
    throw FormatError(records_file, "", std::string("not readable JSON: ") + e.what());
  }
  const Fields f(records_file);
  if (!j.is_object()) f.fail("", "expected a JSON object");
  if (f.stringAt(j, "", "format") != kRecordsFormat) {
    f.fail("format", "expected '" + std::string(kRecordsFormat) + "', got '" +
                         detail::printable(f.stringAt(j, "", "format"), 40) + "'");
  }
  if (f.unsignedAt(j, "", "version") != kRecordsVersion) {
    f.fail("version", "this build reads version " + std::to_string(kRecordsVersion) + ", got " +
                          std::to_string(f.unsignedAt(j, "", "version")));
  }
  eval::EvaluationResult r;
  r.scenario = f.stringAt(j, "", "scenario");
  r.runs = f.sizeAt(j, "", "runs", kMaxEvaluationRuns);
  r.seed = f.unsignedAt(j, "", "seed");
  const json& shard = f.at(j, "", "shard");
  eval::Shard s{f.sizeAt(shard, "shard", "index", kMaxEvaluationRuns),
                f.sizeAt(shard, "shard", "count", kMaxEvaluationRuns)};
  if (s.count == 0 || s.index >= s.count) {
    f.fail("shard", "expected 0 <= index < count, got " + std::to_string(s.index) + "/" +
                        std::to_string(s.count));
  }
  r.shard = s;
  const json& configs = f.arrayAt(j, "", "configs");
  for (std::size_t i = 0; i < configs.size(); ++i) {
    const std::string where = "configs[" + std::to_string(i) + "]";
    r.configs.push_back({f.stringAt(configs[i], where, "name"),
                         f.stringAt(configs[i], where, "planner"),
                         f.stringAt(configs[i], where, "controller")});
  }
  if (r.configs.empty()) f.fail("configs", "no configurations");
  r.barn_score = f.boolAt(j, "", "barn_score");
  r.recovery = f.boolAt(j, "", "recovery");
  const json& reacting = f.arrayAt(j, "", "reacting_groups");
  for (std::size_t i = 0; i < reacting.size(); ++i) {
    if (!reacting[i].is_string()) f.fail("reacting_groups[" + std::to_string(i) + "]", "expected a string");
    r.reacting_groups.push_back(reacting[i].get<std::string>());
  }
  r.wall_time_s = f.doubleAt(j, "", "wall_time_s");

  // Read as a stream: the step times of a large shard can be larger than an input file may be
  // (kMaxInputFileBytes), and memory then grows with what the file holds, as the unsharded
  // evaluation's does.
  ByteStream times(times_file);
  char magic[sizeof kStepTimesMagic];
  for (char& c : magic) {
    unsigned char byte = 0;
    c = times.get(byte) ? static_cast<char>(byte) : '\0';
  }
  if (std::memcmp(magic, kStepTimesMagic, sizeof magic) != 0) {
    throw FormatError(times_file, "header", "expected the magic OFNAVST1");
  }
  const auto leb128 = [&](const std::string& what) {
    std::uint64_t v = 0;
    for (int shift = 0;; shift += 7) {
      unsigned char byte = 0;
      if (!times.get(byte)) {
        throw FormatError(times_file, what, "cut short at byte " + std::to_string(times.position()));
      }
      if (shift == 63 && byte > 1) throw FormatError(times_file, what, "number too large");
      v |= static_cast<std::uint64_t>(byte & 0x7f) << shift;
      if (!(byte & 0x80)) return v;
    }
  };

  const json& records = f.arrayAt(j, "", "records");
  if (records.size() > kMaxShardRecords) {
    f.fail("records", std::to_string(records.size()) + " records, more than the limit of " +
                          std::to_string(kMaxShardRecords) + " a shard's scenario holds");
  }
  for (std::size_t i = 0; i < records.size(); ++i) {
    const json& o = records[i];
    const std::string w = "records[" + std::to_string(i) + "]";
    eval::RunRecord rec;
    rec.run = f.sizeAt(o, w, "run");
    rec.run_seed = f.unsignedAt(o, w, "run_seed");
    rec.config = f.sizeAt(o, w, "config");
    if (rec.config >= r.configs.size()) {
      f.fail(w + ".config", "expected an index below " + std::to_string(r.configs.size()) +
                                ", got " + std::to_string(rec.config));
    }
    const json& start = f.arrayAt(o, w, "start", 3);
    const json& goal = f.arrayAt(o, w, "goal", 2);
    rec.start = Pose2{f.doubleOf(start[0], w + ".start[0]"), f.doubleOf(start[1], w + ".start[1]"),
                      f.doubleOf(start[2], w + ".start[2]")};
    rec.goal = Vec2(f.doubleOf(goal[0], w + ".goal[0]"), f.doubleOf(goal[1], w + ".goal[1]"));
    rec.optimal_time_s = f.doubleAt(o, w, "optimal_time_s");
    rec.run_time_s = f.doubleAt(o, w, "run_time_s");
    rec.setup_time_s = f.doubleAt(o, w, "setup_time_s");
    EpisodeMetrics& m = rec.metrics;
    m.outcome = f.enumAt<EpisodeOutcome>(o, w, "outcome", 5);
    m.plan_status = f.enumAt<PlanStatus>(o, w, "plan_status", 9);
    m.steps = static_cast<int>(f.sizeAt(o, w, "steps", kMaxEpisodeSteps));
    m.sim_time_s = f.doubleAt(o, w, "sim_time_s");
    m.planning_time_s = f.doubleAt(o, w, "planning_time_s");
    m.controller_time_s = f.doubleAt(o, w, "controller_time_s");
    const std::size_t step_times = f.sizeAt(o, w, "step_times", kMaxEpisodeSteps);
    m.mean_speed_mps = f.doubleAt(o, w, "mean_speed_mps");
    m.path_length_m = f.doubleAt(o, w, "path_length_m");
    m.tracking_error_m = f.doubleAt(o, w, "tracking_error_m");
    m.min_separation_m = f.doubleAt(o, w, "min_separation_m");
    m.min_static_clearance_m = f.doubleAt(o, w, "min_static_clearance_m");
    m.collision_speed_mps = f.doubleAt(o, w, "collision_speed_mps");
    const json& steps = f.at(o, w, "controller_steps");
    for (std::size_t k = 0; k < kControlStatusCount; ++k) {
      const std::string status(toString(static_cast<ControlStatus>(k)));
      m.controller.steps[k] = f.sizeAt(steps, w + ".controller_steps", status.c_str(), kMaxEpisodeSteps);
    }
    const json& counters = f.arrayAt(o, w, "controller_counters");
    for (std::size_t k = 0; k < counters.size(); ++k) {
      const std::string where = w + ".controller_counters[" + std::to_string(k) + "]";
      const json& c = counters[k];
      if (!c.is_array() || c.size() != 2 || !c[0].is_string() || !c[1].is_number_unsigned()) {
        f.fail(where, "expected [name, count], got " + Fields::shown(c));
      }
      m.controller.counters.push_back({interned(c[0].get<std::string>()), c[1].get<std::size_t>()});
    }
    m.shield_checks = f.sizeAt(o, w, "shield_checks", kMaxEpisodeSteps);
    m.shield_interventions = f.sizeAt(o, w, "shield_interventions", kMaxEpisodeSteps);
    m.shield_evasions = f.sizeAt(o, w, "shield_evasions", kMaxEpisodeSteps);
    m.replans = static_cast<int>(f.sizeAt(o, w, "replans", kMaxEpisodeSteps));
    m.replanning_time_s = f.doubleAt(o, w, "replanning_time_s");

    const std::string where = "record " + std::to_string(i) + " (run " + std::to_string(rec.run) +
                              ", configuration " + std::to_string(rec.config) + ")";
    const std::uint64_t count = leb128(where);
    if (count != step_times) {
      throw FormatError(times_file, where,
                        std::to_string(count) + " step times, but " + records_file.filename().string() +
                            " says " + std::to_string(step_times));
    }
    m.step_times_s.reserve(count);
    for (std::uint64_t k = 0; k < count; ++k) {
      const std::uint64_t ns = leb128(where);
      if (ns > kMaxStepTimeNs) {
        throw FormatError(times_file, where, "step time of " + std::to_string(ns) +
                                                 " ns, above the limit of a day");
      }
      m.step_times_s.push_back(std::chrono::duration<double>(
                                   std::chrono::nanoseconds(static_cast<std::int64_t>(ns)))
                                   .count());
    }
    r.records.push_back(std::move(rec));
  }
  if (unsigned char extra = 0; times.get(extra)) {
    throw FormatError(times_file, "byte " + std::to_string(times.position() - 1),
                      "more bytes after the last record");
  }
  return r;
}

}  // namespace ofnav::io
