// ofnav: command-line front end of the ofnav navigation library.
#include <fmt/core.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>

#include "cli_common.hpp"
#include "ofnav/common/cancellation.hpp"
#include "ofnav/io/format_error.hpp"
#ifdef OFNAV_HAVE_OMPL
#include "ofnav/ompl/rrt_star.hpp"
#endif
#ifdef OFNAV_HAVE_TORCH
#include "ofnav/train/kernels.hpp"
#endif

namespace {

/// `ofnav train ...` and `ofnav reproduce ... --train`.
bool trainsAModel(int argc, char** argv) {
  if (argc < 2) return false;
  if (std::strcmp(argv[1], "train") == 0) return true;
  if (std::strcmp(argv[1], "reproduce") != 0) return false;
  for (int i = 2; i < argc; ++i) {
    if (std::strcmp(argv[i], "--train") == 0) return true;
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace ofnav::cli;
#ifdef OFNAV_HAVE_TORCH
  // Training runs on pinned kernels, so that a seed gives the same model on any machine
  // (train/kernels.hpp): they are set before libtorch and OpenBLAS do any work, by re-executing.
  if (trainsAModel(argc, argv)) {
    std::string why;
    ofnav::train::pinKernelsAndReexec(argv, why);
    if (!why.empty()) fmt::print(stderr, "ofnav: warning: {}\n", why);
  }
#endif
  installInterruptHandling();
  CLI::App app{
      "ofnav: safe, fast navigation among moving obstacles.\n"
      "Improved A* global planning (Safety Distance Matrix + key turning nodes) on ROS\n"
      "map_server and Moving AI maps. Units: metres, seconds, radians unless stated.\n"
      "Exit status: 0 success, 1 valid request that failed (no path, mismatch), 2 bad input,\n"
      "130 or 143 stopped by SIGINT or SIGTERM (nothing written)."};
  // The adapters' planners first: the commands list plannerNames() in their help and checks.
#ifdef OFNAV_HAVE_OMPL
  ofnav::ompl::registerPlanners();
#endif
  app.require_subcommand(1);
  app.set_version_flag("--version", "ofnav 0.1.0");
  Action action;
  registerMapCommands(app, action);
  registerPlanCommand(app, action);
  registerRunCommands(app, action);
  registerTrainCommand(app, action);
  registerReproduceCommand(app, action);
  registerCompareCommand(app, action);
  registerParamsCommand(app, action);
  registerMergeCommand(app, action);
  setCommandLine(argc, argv);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }
  try {
    const int status = action ? action() : kExitBadInput;
    // Tables and JSON go to stdout: a full disk or closed file there is a failed command, not
    // a success with the output lost.
    errno = 0;
    std::cout.flush();
    const bool stream_failed = !std::cout;
    const int flush_failed = std::fflush(stdout) != 0 || std::ferror(stdout);
    if (stream_failed || flush_failed) {
      const int err = errno;
      fmt::print(stderr, "ofnav: error: writing to standard output failed{}\n",
                 err != 0 ? std::string(": ") + std::strerror(err) : std::string());
      return kExitBadInput;
    }
    return status;
  } catch (const ofnav::Cancelled&) {
    const int sig = interruptSignal();
    fmt::print(stderr, "ofnav: interrupted by {}: stopped before writing any output\n",
               sig == SIGTERM  ? "SIGTERM"
               : sig == SIGINT ? "SIGINT"
                               : "a stop request");
    return 128 + (sig != 0 ? sig : SIGINT);
  } catch (const InputError& e) {
    fmt::print(stderr, "ofnav: error: {}\n", e.what());
  } catch (const ofnav::io::FormatError& e) {
    fmt::print(stderr, "ofnav: error: {}\n", e.what());
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "ofnav: error: {}\n", e.what());
  } catch (const std::exception& e) {
    fmt::print(stderr, "ofnav: error: {}\n", e.what());
  }
  return kExitBadInput;
}
