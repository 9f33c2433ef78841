// Shared pieces of the ofnav command-line tool: error handling, value parsing, exit codes.
#pragma once

#include <CLI/CLI.hpp>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <stdexcept>
#include <stop_token>
#include <string>
#include <vector>

#include "ofnav/eval/evaluation.hpp"
#include "ofnav/geometry/types.hpp"
#include "ofnav/io/output_folder.hpp"

namespace ofnav::cli {

/// Exit codes shared by every command.
enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,   ///< the request was valid but did not succeed (no path, a mismatch)
  kExitBadInput = 2,  ///< bad files, options or values (nothing written), or stdout failed
};

/// Bad input detected by a command; main() prints it and exits with kExitBadInput.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Rejects NaN and infinities, which CLI11 would otherwise accept for floating-point options,
/// and values below `lo` (or equal to it, when `lo_allowed` is false).
CLI::Validator finiteNumber(double lo = -1e308, bool lo_allowed = true);
/// Rejects a leading '-' on unsigned options, which CLI11 would otherwise wrap to 2^64 - 1.
CLI::Validator notNegative();

/// Parses "X,Y" (two finite numbers). Throws InputError naming the option and the value.
Vec2 parsePair(const std::string& text, const std::string& option);
/// Parses "C,R" (two integers). Throws InputError naming the option and the value.
Cell parseCellPair(const std::string& text, const std::string& option);

/// The shipped Neural-OFMPC model, relative to the repository root.
constexpr const char* kDefaultModel = "models/neural_ofmpc.ofnn";

/// The Neural-OFMPC model from `file`, loaded only when a configuration needs it (nullptr
/// otherwise). Throws io::FormatError naming the file when it is missing or malformed.
std::shared_ptr<const ResidualMlp> modelFor(const std::vector<eval::RunConfig>& configs,
                                            const std::string& file);

/// A scenario given by name ("s1" -> ROOT/scenarios/s1.yaml) or by path (anything ending in
/// .yaml/.yml or containing a '/', relative to the working folder). Throws InputError naming
/// `option` and the value: for a name also the file looked for and the scenarios under
/// ROOT/scenarios.
std::filesystem::path resolveScenario(const std::string& name, const std::filesystem::path& root,
                                      const std::string& option);

/// `--print-config`: prints the fully resolved scenario (io::resolvedScenarioYaml: every key
/// with the value it takes, defaults included, `base:` merged) on stdout, runs nothing, and
/// returns kExitOk. Throws io::FormatError on a bad file, as loading it would.
inline constexpr const char* kPrintConfigHelp =
    "Print the fully resolved configuration (every key with the value it takes, defaults "
    "included, base: merged) as YAML and exit without running";
int printScenarioConfig(const std::filesystem::path& file);

/// A one-line progress bar on stderr, redrawn in place (EvaluationOptions::progress).
void drawProgress(std::size_t done, std::size_t total);

/// For the reports' provenance lines: the UTC date and time ("2025-01-31 12:00 UTC"), the CPU,
/// thread count and kernel, the commit this binary was configured at ("unknown" outside git),
/// and the command line main() received (shell-quoted where needed).
std::string today();
std::string machine();
std::string gitCommit();
void setCommandLine(int argc, const char* const* argv);
/// The same from the arguments after argv[0] (`ofnav merge` records the command it stands for).
void setCommandLine(const std::vector<std::string>& args);
const std::string& commandLine();
/// The arguments after argv[0], as setCommandLine() received them.
const std::vector<std::string>& commandArgs();

/// The output folder of `--out` (io::OutputFolder, its marker naming the command line);
/// throws InputError naming the option when the folder may not be replaced.
io::OutputFolder outputFolder(const std::string& out);

/// Interrupts. installInterruptHandling() (first thing in main) handles SIGINT and SIGTERM,
/// unless they are ignored (nohup, a background job of a script). A command that can stop
/// cleanly calls acceptInterrupts() and passes interruptToken() to its computation: the first
/// signal then requests a stop (the computation throws Cancelled, the staged output is
/// discarded, and main exits 128 + the signal: 130 for SIGINT). A second signal, or a signal
/// to a command that did not call acceptInterrupts(), kills the process at once, as by default.
void installInterruptHandling();
void acceptInterrupts();
std::stop_token interruptToken();
/// The signal that requested the stop (0 when none did).
int interruptSignal();

/// A subcommand's action: returns an exit code; may throw InputError, io::FormatError,
/// std::invalid_argument (bad parameter values) — all mapped to kExitBadInput by main().
using Action = std::function<int()>;

/// Registers "map generate" and "map info".
void registerMapCommands(CLI::App& app, Action& action);
/// Registers "plan" (single query and Moving AI batch mode).
void registerPlanCommand(CLI::App& app, Action& action);
/// Registers "run" (one scenario episode) and "eval" (the Table I harness).
void registerRunCommands(CLI::App& app, Action& action);
/// Registers "train" (Neural-OFMPC training; needs libtorch).
void registerTrainCommand(CLI::App& app, Action& action);
/// Registers "reproduce" (Tables I-II, Figs. 1-5, REPORT.md).
void registerReproduceCommand(CLI::App& app, Action& action);
/// Registers "compare" (every configuration on identical episodes of several scenarios).
void registerCompareCommand(CLI::App& app, Action& action);
/// Registers "params" (every controller's parameter table, as Markdown).
void registerParamsCommand(CLI::App& app, Action& action);
/// Registers "merge" (the shards of a sharded eval or compare, as the unsharded command).
void registerMergeCommand(CLI::App& app, Action& action);

class ShardedStudy;
/// `ofnav merge`: runs `ofnav eval` / `ofnav compare` with `args` (the subcommand first, as
/// ShardedStudy::mergedArgs gives them) on the shards' records instead of new episodes.
int mergeEvalStudy(const std::vector<std::string>& args, const ShardedStudy& study);
int mergeCompareStudy(const std::vector<std::string>& args, const ShardedStudy& study);

/// Parses a recorded command line for `ofnav merge`: `args` (the subcommand first) with the
/// options `add` registers on that subcommand. Throws InputError naming the command when it
/// does not parse (e.g. a scenario file that is gone).
void parseRecordedCommand(const std::vector<std::string>& args,
                          const std::function<void(CLI::App*)>& add);

/// Parses "K/N" for --shard (eval::parseShard); throws InputError naming the option.
eval::Shard parseShardOption(const std::string& text);

}  // namespace ofnav::cli
