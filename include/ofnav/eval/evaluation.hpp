// The evaluation harness: many seeded episodes of one scenario for several PLANNER+CONTROLLER
// configurations, run in parallel on TBB, summarised in the shape of the paper's Table I.
//
// Determinism: run i uses the run seed runSeed(seed, i) for every configuration (paired
// comparison). Each (run, configuration) pair is an independent task that builds its own
// planner, controller and obstacles and writes only its own slot of the result, so everything
// except the wall-clock timings is bit-identical for any thread count.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <stop_token>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "ofnav/control/controller_factory.hpp"
#include "ofnav/scenario/scenario.hpp"

namespace ofnav::eval {

/// One configuration under test, written "PLANNER+CONTROLLER" (e.g. "improved-astar+ofmpc").
struct RunConfig {
  std::string name;  ///< the text it was parsed from
  std::string planner;
  std::string controller;
};

/// Parses "PLANNER+CONTROLLER". Throws std::invalid_argument naming the text and listing the
/// known planners and controllers when either part is unknown. The known planners are
/// plannerNames() after the harness has registered the adapters of this build (rrt-star when
/// built with OMPL), so "rrt-star+ofmpc" needs no registration by the caller.
RunConfig parseRunConfig(std::string_view text);

/// Parses a comma-separated list of configurations (no duplicates).
std::vector<RunConfig> parseRunConfigs(std::string_view text);

/// Runs one episode of `scenario` for `config` with run seed `run_seed` (what `ofnav run`
/// does). Throws std::runtime_error when the scenario cannot produce the episode (no start/goal
/// pair, no spawn point), naming the run seed, and Cancelled when `stop` is triggered.
EpisodeResult runScenarioEpisode(const Scenario& scenario, const RunConfig& config,
                                 std::uint64_t run_seed, bool keep_trace = false,
                                 std::shared_ptr<const ResidualMlp> model = nullptr,
                                 std::stop_token stop = {});

/// True when no obstacle of `scenario` reacts to the robot, so that its future is known in
/// advance (the `oracle` controller needs that).
bool robotIndependentTraffic(const Scenario& scenario);
/// Throws std::invalid_argument naming the scenario and the first reacting group unless
/// robotIndependentTraffic(scenario).
void requireRobotIndependentTraffic(const Scenario& scenario);

/// The peer comparison's configurations (`ofnav compare`): the Improved A* global path with
/// every registered controller, in controllerNames() order, then A*+OFMPC (the paper's
/// baseline planner), so that a controller added to the factory is compared automatically.
std::vector<RunConfig> comparisonConfigs();

/// True when some configuration needs a Neural-OFMPC model.
bool needsModel(const std::vector<RunConfig>& configs);

/// One (run, configuration) result.
struct RunRecord {
  std::size_t run = 0;
  std::uint64_t run_seed = 0;
  std::size_t config = 0;  ///< index into EvaluationResult::configs
  Pose2 start{};
  Vec2 goal{0.0, 0.0};
  EpisodeMetrics metrics;  ///< step_times_s is kept (for the percentiles)
  /// The whole episode with its trace, for the run EvaluationOptions::trace_run names only.
  std::shared_ptr<const EpisodeResult> traced;
  /// T_opt of the run's task (barn_score.hpp), NaN when not asked for
  /// (EvaluationOptions::barn_score) or when Theta* finds no path.
  double optimal_time_s = std::numeric_limits<double>::quiet_NaN();
  /// Wall time of the whole run [s]: drawing the instance, building the controller (and, on a
  /// thread's first run, the planner), and the episode itself. What it holds beyond the
  /// metrics' planning, controller and replanning times is the harness's per-episode overhead.
  double run_time_s = 0.0;
  /// The part of run_time_s before the episode starts: drawing the instance, building the
  /// controller and, on a thread's first run, the planner.
  double setup_time_s = 0.0;
};

/// Aggregates of one configuration. Steps, time to goal, speed, tracking error and controller
/// time are means over the successful runs (NaN when there are none); the planning time is the
/// mean over all runs; min_separation_m is the smallest per-run minimum separation among the
/// successful runs (how close a run that succeeded came to an obstacle disc); step-time
/// percentiles are nearest-rank over every control step of every run.
/// Why a configuration's runs failed, each failed run counted once, in this order:
/// planning failed; unavoidable (the clairvoyant `oracle` failed on the same run too, so no
/// controller of this search could have done better; known only when an oracle configuration
/// ran on the same episodes); hit while standing (a dynamic collision at commanded |v| <=
/// kMovingSpeedMps); hit while moving; static collision; timeout.
struct FailureClasses {
  bool oracle_known = false;
  std::size_t planning_failed = 0;
  std::size_t unavoidable = 0;
  std::size_t hit_standing = 0;
  std::size_t hit_moving = 0;
  std::size_t static_collision = 0;
  std::size_t timeout = 0;
};
/// Commanded speed above which a robot counts as moving at a collision [m/s].
inline constexpr double kMovingSpeedMps = 0.05;

struct ConfigSummary {
  RunConfig config;
  std::size_t runs = 0;
  std::size_t successes = 0;
  double success_rate = 0.0;
  std::pair<double, double> success_ci95{0.0, 1.0};  ///< Wilson
  double collision_rate = 0.0;                       ///< static + dynamic
  double collision_static_rate = 0.0;
  double collision_dynamic_rate = 0.0;
  /// Dynamic collisions in which the robot was standing still (commanded v <= 0.01 m/s): an
  /// obstacle that does not react to the robot (ObstacleReaction::None) walked into it.
  double passive_collision_rate = 0.0;
  double timeout_rate = 0.0;
  double planning_failure_rate = 0.0;
  double mean_steps = 0.0;
  double mean_time_to_goal_s = 0.0;
  double mean_planning_time_s = 0.0;
  double mean_controller_time_s = 0.0;
  double step_time_us_p50 = 0.0;
  double step_time_us_p99 = 0.0;
  double step_time_us_max = 0.0;
  double mean_speed_mps = 0.0;
  double mean_tracking_error_m = 0.0;
  double min_separation_m = 0.0;
  /// Shield interventions / shield checks over every step of every run (NaN when the
  /// controller has no shield).
  double shield_intervention_rate = 0.0;
  /// Shield checks passed only under the evasion rule (control/safety_shield.hpp) / checks.
  double shield_evasion_rate = 0.0;
  /// Recovery replans (sim/recovery.hpp) per run, and their wall-clock time per run [s], over
  /// all runs (0 when the scenario's recovery is off).
  double mean_replans = 0.0;
  double mean_replanning_time_s = 0.0;
  /// The mean BARN score (barn_score.hpp) over the runs with a T_opt, failures counting 0; NaN
  /// when none has one. barn_scored_runs counts those runs.
  double mean_barn_score = std::numeric_limits<double>::quiet_NaN();
  std::size_t barn_scored_runs = 0;
  FailureClasses failures{};
};

/// The paired view: means over only the runs that every configuration completed, so no
/// configuration's averages leave out the runs that were hard for it (survivor bias).
struct PairedSummary {
  std::size_t runs = 0;  ///< runs in which every configuration succeeded
  struct PerConfig {
    double mean_steps = 0.0;
    double mean_speed_mps = 0.0;
    double mean_tracking_error_m = 0.0;
    double mean_path_length_m = 0.0;
  };
  std::vector<PerConfig> configs;  ///< NaN when runs = 0
};

/// A share of a study's runs, for one task of a cluster job (`--shard K/N`, docs/cluster.md):
/// run i belongs to shard i mod count, with every configuration of the run. Each run keeps the
/// run seed runSeed(seed, i) of the whole study, so the shards' records together are exactly
/// the unsharded evaluation's (mergeShards).
struct Shard {
  std::size_t index = 0;  ///< K, from 0 to count - 1 (as SLURM_ARRAY_TASK_ID counts)
  std::size_t count = 1;  ///< N
  bool covers(std::size_t run) const { return run % count == index; }
  /// The runs of a study of `runs` runs that this shard covers, ascending.
  std::vector<std::size_t> runsOf(std::size_t runs) const;
  bool operator==(const Shard&) const = default;
};

/// Parses "K/N" (integers, N >= 1, 0 <= K < N). Throws std::invalid_argument naming the text.
Shard parseShard(std::string_view text);

struct EvaluationOptions {
  std::size_t runs = 100;
  std::uint64_t seed = 1;
  int threads = 0;                           ///< 0: TBB's default (all cores)
  std::shared_ptr<const ResidualMlp> model;  ///< for neural-ofmpc configurations
  /// Also compute each run's T_opt and every configuration's BARN score (one Theta* search a
  /// run).
  bool barn_score = false;
  /// Keep this run's episodes whole, traces included (RunRecord::traced), e.g. to draw them.
  std::optional<std::size_t> trace_run;
  /// Called after each finished task with (done, total), from worker threads but never
  /// concurrently with itself.
  std::function<void(std::size_t, std::size_t)> progress;
  /// Once a stop is requested, evaluate() throws Cancelled within about one control step of
  /// each running episode (no result is returned).
  std::stop_token stop;
  /// Runs only this shard's runs of the `runs`-run study: the result is partial
  /// (EvaluationResult::shard), to be merged with the other shards' by mergeShards.
  std::optional<Shard> shard;
};

struct EvaluationResult {
  std::string scenario;
  std::size_t runs = 0;
  std::uint64_t seed = 0;
  std::vector<RunConfig> configs;
  /// Run-major: records[run * configs.size() + config]. A partial result holds only its
  /// shard's runs, in the same order.
  std::vector<RunRecord> records;
  std::vector<ConfigSummary> summaries;  ///< empty for a partial result
  double wall_time_s = 0.0;  ///< a merged result: the shards' wall times added
  /// Set for a partial result (EvaluationOptions::shard): `runs` is the whole study's run count.
  std::optional<Shard> shard;
  /// The scenario's obstacle groups that react to the robot (ObstacleReaction), as
  /// "name: reaction"; empty when none does (the default), so any of them can walk into it.
  std::vector<std::string> reacting_groups;
  bool recovery = false;    ///< the scenario's recovery (replanning when blocked) is on
  bool barn_score = false;  ///< EvaluationOptions::barn_score
};

/// Throws std::invalid_argument for no configurations or runs = 0, std::runtime_error when the
/// scenario cannot produce an episode (see runScenarioEpisode), Cancelled on options.stop.
EvaluationResult evaluate(const Scenario& scenario, const std::vector<RunConfig>& configs,
                          const EvaluationOptions& options);

/// The whole evaluation from its partial results, one per shard of one study: the records of
/// every shard in run-major order, summaries and failure classes computed as evaluate() does,
/// the wall times added. Equal to the unsharded evaluate() in everything but the wall-clock
/// timings. Throws std::invalid_argument, naming the shard, when a result is not partial, the
/// shards disagree on the scenario, runs, seed, configurations, options or shard count, a
/// shard is missing or given twice, or a shard's records are not exactly its runs'.
EvaluationResult mergeShards(std::vector<EvaluationResult> shards);

/// The results of several scenarios as one: their runs one after another (run numbers offset,
/// run seeds kept), summaries and failure classes recomputed over all of them, the wall times
/// added. `name` becomes the pooled result's scenario. Throws std::invalid_argument when there
/// are no results or they do not have the same configurations in the same order.
EvaluationResult pool(const std::vector<const EvaluationResult*>& results, std::string name);

/// The failure classes of every configuration (FailureClasses), in result.configs order; an
/// `oracle` configuration's own failures are not called unavoidable.
std::vector<FailureClasses> classifyFailures(const EvaluationResult& result);

/// The summary of the records of configuration `config`.
ConfigSummary summarize(const EvaluationResult& result, std::size_t config);

/// Means over the runs that every configuration completed.
PairedSummary summarizePaired(const EvaluationResult& result);

/// The run a comparison figure shows, chosen from the records alone (so it is the same for any
/// thread count): among the runs in which every configuration planned a path, the one whose
/// outcomes differ most (most distinct outcomes), then with the most successes (more paths to
/// compare), then with the closest encounter (the smallest min_separation_m of any
/// configuration: the most dynamic interaction), then the lowest run index. Run 0 when no run
/// planned for every configuration. Throws std::invalid_argument when there are no runs.
std::size_t showcaseRun(const EvaluationResult& result);

}  // namespace ofnav::eval
