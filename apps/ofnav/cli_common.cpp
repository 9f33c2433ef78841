#include "cli_common.hpp"

#include <fcntl.h>
#include <fmt/core.h>
#include <signal.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <string_view>
#include <thread>

#include "ofnav/io/model_file.hpp"
#include "ofnav/io/scenario_loader.hpp"

#ifndef OFNAV_GIT_COMMIT
#define OFNAV_GIT_COMMIT "unknown"
#endif

namespace ofnav::cli {

namespace {

bool parseDouble(const std::string& s, double& out) {
  const char* begin = s.data();
  const char* end = s.data() + s.size();
  while (begin < end && *begin == ' ') ++begin;
  while (end > begin && end[-1] == ' ') --end;
  if (begin == end) return false;
  const auto r = std::from_chars(begin, end, out);
  return r.ec == std::errc() && r.ptr == end && std::isfinite(out);
}

std::string& storedCommandLine() {
  static std::string line;
  return line;
}

std::vector<std::string>& storedCommandArgs() {
  static std::vector<std::string> args;
  return args;
}

/// POSIX shell quoting, only where needed, so that the logged command can be pasted back.
std::string shellQuoted(const std::string& arg) {
  const bool plain = !arg.empty() && std::all_of(arg.begin(), arg.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) ||
           std::string_view("+-_./,:=@%").find(c) != std::string_view::npos;
  });
  if (plain) return arg;
  std::string out = "'";
  for (char c : arg) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

CLI::Validator finiteNumber(double lo, bool lo_allowed) {
  const bool bounded = lo > -1e308;
  const std::string what = !bounded ? "a finite number"
                                    : (lo_allowed ? "a finite number >= " : "a finite number > ") +
                                          fmt::format("{}", lo);
  return CLI::Validator(
      [lo, lo_allowed, what](std::string& value) -> std::string {
        double v = 0.0;
        if (!parseDouble(value, v) || v < lo || (!lo_allowed && v == lo)) {
          return "expected " + what + ", got '" + value + "'";
        }
        return {};
      },
      bounded ? (lo_allowed ? "NONNEGATIVE" : "POSITIVE") : "FINITE");
}

CLI::Validator notNegative() {
  return CLI::Validator(
      [](std::string& value) -> std::string {
        const auto first = value.find_first_not_of(' ');
        if (first != std::string::npos && value[first] == '-') {
          return "expected a non-negative integer, got '" + value + "'";
        }
        // CLI11 would clamp a value beyond 2^64 - 1 to it, and read '' as 0, without a word.
        const auto last = value.find_last_not_of(' ');
        std::uint64_t parsed = 0;
        const char* begin = first == std::string::npos ? value.data() : value.data() + first;
        const char* end = first == std::string::npos ? begin : value.data() + last + 1;
        const auto [ptr, ec] = std::from_chars(begin, end, parsed);
        // A leading 0 too: CLI11 reads 010 as octal (8), so it would run another seed.
        if (begin == end || ec != std::errc() || ptr != end || (end - begin > 1 && *begin == '0')) {
          return "expected a non-negative decimal integer up to 18446744073709551615 (no "
                 "leading zeros), got '" +
                 value + "'";
        }
        return {};
      },
      "NONNEGATIVE");
}

Vec2 parsePair(const std::string& text, const std::string& option) {
  const auto comma = text.find(',');
  double x = 0.0, y = 0.0;
  if (comma == std::string::npos || !parseDouble(text.substr(0, comma), x) ||
      !parseDouble(text.substr(comma + 1), y)) {
    throw InputError(option + ": expected two finite numbers X,Y in metres, got '" + text + "'");
  }
  return {x, y};
}

Cell parseCellPair(const std::string& text, const std::string& option) {
  const Vec2 v = parsePair(text, option);
  if (v.x() != std::floor(v.x()) || v.y() != std::floor(v.y()) || std::abs(v.x()) > 1e9 ||
      std::abs(v.y()) > 1e9) {
    throw InputError(option + ": expected two integers C,R, got '" + text + "'");
  }
  return Cell{static_cast<int>(v.x()), static_cast<int>(v.y())};
}

std::shared_ptr<const ResidualMlp> modelFor(const std::vector<eval::RunConfig>& configs,
                                            const std::string& file) {
  if (!eval::needsModel(configs)) return nullptr;
  return std::make_shared<const ResidualMlp>(io::loadResidualModel(file));
}

int printScenarioConfig(const std::filesystem::path& file) {
  const std::string yaml = io::resolvedScenarioYaml(file);
  fmt::print("# the resolved configuration of {}\n{}", file.string(), yaml);
  return kExitOk;
}

std::filesystem::path resolveScenario(const std::string& name, const std::filesystem::path& root,
                                      const std::string& option) {
  namespace fs = std::filesystem;
  const fs::path given = name;
  const bool is_path = name.find('/') != std::string::npos || given.extension() == ".yaml" ||
                       given.extension() == ".yml";
  const fs::path file = is_path ? given : root / "scenarios" / (name + ".yaml");
  std::error_code ec;
  if (!name.empty() && fs::is_regular_file(file, ec)) return file;
  if (is_path) throw InputError(fmt::format("{}: no scenario file '{}'", option, name));
  std::vector<std::string> known;
  for (const auto& e : fs::directory_iterator(root / "scenarios", ec)) {
    if (e.path().extension() == ".yaml") known.push_back(e.path().stem().string());
  }
  std::sort(known.begin(), known.end());
  std::string list;
  for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
  throw InputError(fmt::format(
      "{}: unknown scenario '{}': no file {}{}", option, name, file.string(),
      known.empty() ? std::string()
                    : " (scenarios under " + (root / "scenarios").string() + ": " + list + ")"));
}

void drawProgress(std::size_t done, std::size_t total) {
  constexpr int kWidth = 40;
  const int filled = static_cast<int>(kWidth * done / std::max<std::size_t>(total, 1));
  fmt::print(stderr, "\r[{}{}] {}/{} episodes", std::string(filled, '#'),
             std::string(kWidth - filled, '.'), done, total);
  if (done == total) fmt::print(stderr, "\n");
  std::fflush(stderr);
}

std::string today() {
  const std::time_t t = std::time(nullptr);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M UTC", std::gmtime(&t));
  return buf;
}

std::string machine() {
  std::string cpu = "unknown CPU";
  std::ifstream info("/proc/cpuinfo");
  for (std::string line; std::getline(info, line);) {
    if (line.rfind("model name", 0) == 0) {
      cpu = line.substr(line.find(':') + 2);
      break;
    }
  }
  utsname u{};
  uname(&u);
  return fmt::format("{}, {} hardware threads, {} {}", cpu, sysconf(_SC_NPROCESSORS_ONLN),
                     u.sysname, u.release);
}

std::string gitCommit() {
  return OFNAV_GIT_COMMIT;
}

void setCommandLine(int argc, const char* const* argv) {
  setCommandLine(std::vector<std::string>(argv + std::min(argc, 1), argv + argc));
}

void setCommandLine(const std::vector<std::string>& args) {
  std::string line = "ofnav";  // not argv[0]: the build folder's path says nothing
  for (const std::string& a : args) line += " " + shellQuoted(a);
  storedCommandLine() = line;
  storedCommandArgs() = args;
}

const std::string& commandLine() {
  return storedCommandLine();
}

const std::vector<std::string>& commandArgs() {
  return storedCommandArgs();
}

void parseRecordedCommand(const std::vector<std::string>& args,
                          const std::function<void(CLI::App*)>& add) {
  if (args.empty()) throw InputError("merge: the shards recorded no command");
  CLI::App app;
  add(app.add_subcommand(args.front()));
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them reversed
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    throw InputError("merge: the shards' command `" + commandLine() +
                     "` does not parse here: " + e.what());
  }
}

eval::Shard parseShardOption(const std::string& text) {
  try {
    return eval::parseShard(text);
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("--shard: ") + e.what());
  }
}

io::OutputFolder outputFolder(const std::string& out) {
  if (out.empty()) throw InputError("--out: expected a folder, got ''");
  try {
    return io::OutputFolder(out,
                            "`" + commandLine() + "` (ofnav " + gitCommit() + ", " + today() + ")");
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("--out: ") + e.what());
  }
}

namespace {
std::stop_source& interruptSource() {
  static std::stop_source source;
  return source;
}
std::atomic<bool> g_accept_interrupts{false};
std::atomic<int> g_interrupt_signal{0};
int g_wake_pipe[2] = {-1, -1};  // the handler writes a byte; the watcher thread requests the stop

// Async-signal-safe: atomics, signal(), raise(), write(). Threads started by libraries before
// main (OpenBLAS starts its pool when loaded) may take the signal too, hence a handler rather
// than a blocked mask and sigwait.
void onInterrupt(int sig) {
  int expected = 0;
  if (!g_accept_interrupts.load() || !g_interrupt_signal.compare_exchange_strong(expected, sig)) {
    std::signal(sig, SIG_DFL);  // a second signal, or a command that cannot stop cleanly
    std::raise(sig);            // delivered when the handler returns: the default action
    return;
  }
  const char byte = 1;
  [[maybe_unused]] const ssize_t n = ::write(g_wake_pipe[1], &byte, 1);
}
}  // namespace

void installInterruptHandling() {
  if (::pipe2(g_wake_pipe, O_CLOEXEC) != 0) return;  // no clean stop: signals keep their default
  std::thread([] {
    char byte = 0;
    for (;;) {
      const ssize_t n = ::read(g_wake_pipe[0], &byte, 1);
      if (n == 1) interruptSource().request_stop();
      if (n == 0 || (n < 0 && errno != EINTR)) return;
    }
  }).detach();
  for (const int sig : {SIGINT, SIGTERM}) {
    struct sigaction old {};
    if (::sigaction(sig, nullptr, &old) != 0 || old.sa_handler == SIG_IGN) continue;  // nohup, &
    struct sigaction sa {};
    sa.sa_handler = onInterrupt;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    ::sigaction(sig, &sa, nullptr);
  }
}

void acceptInterrupts() {
  g_accept_interrupts.store(true);
}

std::stop_token interruptToken() {
  return interruptSource().get_token();
}

int interruptSignal() {
  return g_interrupt_signal.load();
}

}  // namespace ofnav::cli
