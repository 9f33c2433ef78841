// GCC 12 reports a false -Wrestrict in std::operator+(const char*, std::string&&) once inlined
// (GCC bug 105651, fixed in GCC 13); the string building below is ordinary.
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ == 12
#pragma GCC diagnostic ignored "-Wrestrict"
#endif

#include "ofnav/eval/evaluation.hpp"

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <compare>
#include <exception>
#include <functional>
#include <limits>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <thread>

#include "ofnav/common/limits.hpp"
#include "ofnav/eval/barn_score.hpp"
#include "ofnav/eval/statistics.hpp"
#include "ofnav/random/rng.hpp"
#include "ofnav/world/obstacle_future.hpp"

namespace ofnav::eval {

namespace {

// Runs fn(0, slot) ... fn(n - 1, slot) on `threads` threads, one index at a time, and rethrows
// the first exception (TBB cancels the rest). `slot` in [0, threads) names the thread running
// the call: no two calls with the same slot run at once, so per-thread state can be kept in a
// vector indexed by it. Under ThreadSanitizer the threads are std::threads taking
// indices from an atomic counter instead of TBB's: Debian's libtbb is not instrumented, so
// TSan cannot see its synchronisation and would report its hand-offs as races
// (scripts/tsan.sh). The tasks, and the data they share, are the same.
template <class Fn>
void forEachIndex(int threads, std::size_t n, const Fn& fn) {
#if defined(__SANITIZE_THREAD__)
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr first;
  std::mutex first_mutex;
  const auto work = [&](int slot) {
    for (std::size_t k; !failed.load() && (k = next.fetch_add(1)) < n;) {
      try {
        fn(k, slot);
      } catch (...) {
        std::lock_guard<std::mutex> lock(first_mutex);
        if (!first) first = std::current_exception();
        failed.store(true);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& t : pool) t.join();
  if (first) std::rethrow_exception(first);
#else
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        const int slot = tbb::this_task_arena::current_thread_index();
                        for (std::size_t k = range.begin(); k != range.end(); ++k) fn(k, slot);
                      });
  });
#endif
}

constexpr double kPassiveSpeedMps = 0.01;
// The stream of the run seed a sampling controller draws its noise from ("ctrl").
constexpr std::uint64_t kControllerNoiseStream = 0x6374726cULL;

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

bool contains(const std::vector<std::string>& names, std::string_view name) {
  for (const auto& n : names) {
    if (n == name) return true;
  }
  return false;
}

}  // namespace

RunConfig parseRunConfig(std::string_view text) {
  const auto plus = text.find('+');
  std::string quoted;
  quoted.append("'").append(text).append("'");
  if (plus == std::string_view::npos || text.find('+', plus + 1) != std::string_view::npos) {
    throw std::invalid_argument("configuration " + quoted +
                                ": expected PLANNER+CONTROLLER, e.g. improved-astar+ofmpc");
  }
  RunConfig c{std::string(text), std::string(text.substr(0, plus)),
              std::string(text.substr(plus + 1))};
  const std::vector<std::string> planners = plannerNames();
  if (!contains(planners, c.planner)) {
    throw std::invalid_argument("configuration " + quoted + ": unknown planner '" + c.planner +
                                "' (known: " + joined(planners) + ")");
  }
  if (!contains(controllerNames(), c.controller)) {
    throw std::invalid_argument("configuration " + quoted + ": unknown controller '" +
                                c.controller + "' (known: " + joined(controllerNames()) + ")");
  }
  return c;
}

std::vector<RunConfig> parseRunConfigs(std::string_view text) {
  std::vector<RunConfig> out;
  std::set<std::string> seen;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const auto comma = text.find(',', begin);
    const auto end = comma == std::string_view::npos ? text.size() : comma;
    RunConfig c = parseRunConfig(text.substr(begin, end - begin));
    if (!seen.insert(c.name).second) {
      throw std::invalid_argument("configuration '" + c.name + "' is listed twice");
    }
    out.push_back(std::move(c));
    if (comma == std::string_view::npos) break;
    begin = comma + 1;
  }
  return out;
}

std::vector<RunConfig> comparisonConfigs() {
  std::vector<RunConfig> out;
  for (const std::string& c : controllerNames())
    out.push_back(parseRunConfig("improved-astar+" + c));
  out.push_back(parseRunConfig("astar+ofmpc"));
  return out;
}

bool needsModel(const std::vector<RunConfig>& configs) {
  for (const RunConfig& c : configs) {
    if (c.controller == "neural-ofmpc") return true;
  }
  return false;
}

std::vector<std::size_t> Shard::runsOf(std::size_t runs) const {
  std::vector<std::size_t> out;
  for (std::size_t run = index; run < runs; run += count) out.push_back(run);
  return out;
}

Shard parseShard(std::string_view text) {
  const auto number = [](std::string_view digits, std::size_t& value) {
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
    return !digits.empty() && ec == std::errc() && end == digits.data() + digits.size();
  };
  const std::string quoted = "'" + std::string(text) + "'";
  const auto slash = text.find('/');
  Shard s;
  if (slash == std::string_view::npos || !number(text.substr(0, slash), s.index) ||
      !number(text.substr(slash + 1), s.count)) {
    throw std::invalid_argument("shard " + quoted +
                                ": expected K/N with whole numbers, e.g. 0/4 (the first of 4)");
  }
  if (s.count == 0) throw std::invalid_argument("shard " + quoted + ": N must be at least 1");
  if (s.count > kMaxEvaluationRuns) {
    throw std::invalid_argument("shard " + quoted + ": N may be at most " +
                                std::to_string(kMaxEvaluationRuns) + ", the most runs a study has");
  }
  if (s.index >= s.count) {
    throw std::invalid_argument("shard " + quoted + ": K counts from 0 to N - 1 = " +
                                std::to_string(s.count - 1));
  }
  return s;
}

namespace {

/// Every configuration's summary and failure classes, from the records.
void summarizeAll(EvaluationResult& result) {
  result.summaries.clear();
  for (std::size_t ci = 0; ci < result.configs.size(); ++ci) {
    result.summaries.push_back(summarize(result, ci));
  }
  const std::vector<FailureClasses> failures = classifyFailures(result);
  for (std::size_t ci = 0; ci < result.configs.size(); ++ci) {
    result.summaries[ci].failures = failures[ci];
  }
}

/// The first obstacle group that reacts to the robot, or nullptr.
const ObstacleGroupSpec* firstReactingGroup(const Scenario& scenario) {
  for (const ObstacleGroupSpec& g : scenario.spec().obstacles) {
    if (g.reaction != ObstacleReaction::None) return &g;
  }
  return nullptr;
}

}  // namespace

void requireRobotIndependentTraffic(const Scenario& scenario) {
  if (const ObstacleGroupSpec* g = firstReactingGroup(scenario)) {
    throw std::invalid_argument(
        "scenario '" + scenario.spec().name + "': obstacle group '" + g->name +
        "' reacts to the robot (reaction: " + std::string(toString(g->reaction)) +
        "), so its future depends on what the robot does and the oracle cannot be given it");
  }
}

bool robotIndependentTraffic(const Scenario& scenario) {
  return firstReactingGroup(scenario) == nullptr;
}

namespace {

/// The planners of one worker thread, each built on first use and reused for every later
/// episode the thread runs: building one is O(cells) (its per-cell search state, the SDM),
/// a query only touches what it searches. A grid planner stamps its state per query, so a
/// query's result never depends on the ones before it (the conformance suite checks that), and
/// runs stay bit-identical at any thread count.
class PlannerCache {
 public:
  GlobalPlanner& get(const Scenario& scenario, const std::string& name) {
    for (auto& [n, p] : planners_) {
      if (n == name) return *p;
    }
    planners_.emplace_back(name, makePlanner(name, scenario.map(), scenario.plannerSettings()));
    return *planners_.back().second;
  }

 private:
  std::vector<std::pair<std::string, std::unique_ptr<GlobalPlanner>>> planners_;
};

InstanceResult drawInstance(const Scenario& scenario, std::uint64_t run_seed) {
  InstanceResult drawn = scenario.instantiate(run_seed);
  if (!drawn.ok()) {
    throw std::runtime_error("scenario '" + scenario.spec().name + "', run seed " +
                             std::to_string(run_seed) + ": " + std::string(toString(drawn.status)) +
                             ": " + drawn.detail);
  }
  return drawn;
}

/// One episode of the drawn instance `inst` with `planner` (built for config.planner).
EpisodeResult runInstance(const Scenario& scenario, const RunConfig& config,
                          std::uint64_t run_seed, EpisodeInstance& inst, GlobalPlanner& planner,
                          bool keep_trace, std::shared_ptr<const ResidualMlp> model,
                          std::stop_token stop, const std::function<void()>& on_start = {}) {
  inst.config.stop = std::move(stop);
  // A sampling controller's noise gets its own stream of the run seed (so its draws never
  // repeat the scenario's), the same for every configuration of the run.
  ControllerContext context{scenario.map().distanceField(),
                            inst.config.limits,
                            inst.config.robot_radius_m,
                            inst.config.dt,
                            Rng(run_seed).split(kControllerNoiseStream).next(),
                            inst.config.goal_tolerance_m,
                            {}};
  // The oracle's future: the same run seed's obstacles, drawn again and stepped on their own.
  context.obstacle_future = [&scenario, run_seed, dt = inst.config.dt] {
    requireRobotIndependentTraffic(scenario);
    InstanceResult copy = scenario.instantiate(run_seed);
    return std::make_unique<ObstacleFuture>(std::move(copy.instance.obstacles), dt);
  };
  ControllerSettings settings = scenario.spec().controller;
  settings.model = std::move(model);
  auto controller = makeController(config.controller, context, settings);
  if (on_start) on_start();
  try {
    return runEpisode(scenario.map(), planner, *controller, inst.obstacles, inst.config,
                      keep_trace, plannerOnMap(config.planner, scenario.plannerSettings()));
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("scenario '" + scenario.spec().name + "': " + e.what());
  }
}

}  // namespace

EpisodeResult runScenarioEpisode(const Scenario& scenario, const RunConfig& config,
                                 std::uint64_t run_seed, bool keep_trace,
                                 std::shared_ptr<const ResidualMlp> model, std::stop_token stop) {
  InstanceResult drawn = drawInstance(scenario, run_seed);
  auto planner = makePlanner(config.planner, scenario.map(), scenario.plannerSettings());
  return runInstance(scenario, config, run_seed, drawn.instance, *planner, keep_trace,
                     std::move(model), std::move(stop));
}

EvaluationResult evaluate(const Scenario& scenario, const std::vector<RunConfig>& configs,
                          const EvaluationOptions& options) {
  if (configs.empty()) throw std::invalid_argument("evaluate: no configurations");
  if (options.runs == 0) throw std::invalid_argument("evaluate: runs must be at least 1");
  if (options.threads < 0) throw std::invalid_argument("evaluate: threads must be >= 0");
  if (needsModel(configs) && !options.model) {
    throw std::invalid_argument("evaluate: a neural-ofmpc configuration needs a model");
  }
  for (const RunConfig& c : configs) {
    if (c.controller == "oracle") requireRobotIndependentTraffic(scenario);
  }
  const auto t0 = std::chrono::steady_clock::now();

  EvaluationResult result;
  result.scenario = scenario.spec().name;
  result.runs = options.runs;
  result.seed = options.seed;
  result.configs = configs;
  for (const ObstacleGroupSpec& g : scenario.spec().obstacles) {
    if (g.reaction != ObstacleReaction::None) {
      result.reacting_groups.push_back(g.name + ": " + std::string(toString(g.reaction)));
    }
  }
  result.recovery = scenario.spec().recovery.enabled;
  result.barn_score = options.barn_score;
  result.shard = options.shard;
  // The runs to do: all of them, or the shard's (run-major either way).
  const std::vector<std::size_t> runs =
      options.shard ? options.shard->runsOf(options.runs) : Shard{}.runsOf(options.runs);
  const std::size_t total = runs.size() * configs.size();
  result.records.resize(total);

  std::mutex progress_mutex;
  std::size_t done = 0;
  const int threads =
      options.threads > 0 ? options.threads : tbb::this_task_arena::max_concurrency();
  std::vector<PlannerCache> planners(static_cast<std::size_t>(threads));
  const auto task = [&](std::size_t k, int slot) {
    const std::size_t run = runs[k / configs.size()];
    const std::size_t ci = k % configs.size();
    RunRecord& r = result.records[k];
    r.run = run;
    r.run_seed = runSeed(options.seed, run);
    r.config = ci;
    const bool traced = options.trace_run == run;
    const auto t_run = std::chrono::steady_clock::now();
    InstanceResult drawn = drawInstance(scenario, r.run_seed);
    r.start = drawn.instance.config.start;
    r.goal = drawn.instance.config.goal;
    EpisodeResult episode = runInstance(scenario, configs[ci], r.run_seed, drawn.instance,
                                        planners.at(static_cast<std::size_t>(slot))
                                            .get(scenario, configs[ci].planner),
                                        traced, options.model, options.stop, [&] {
                                          r.setup_time_s = std::chrono::duration<double>(
                                                               std::chrono::steady_clock::now() -
                                                               t_run)
                                                               .count();
                                        });
    r.metrics = episode.metrics;
    r.run_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_run).count();
    if (traced) r.traced = std::make_shared<const EpisodeResult>(std::move(episode));
    if (options.progress) {
      std::lock_guard<std::mutex> lock(progress_mutex);
      options.progress(++done, total);
    }
  };
  // Grain 1: episodes differ in length by orders of magnitude (a timeout runs 12,000 steps).
  forEachIndex(threads, total, task);
  if (options.barn_score) {
    // One T_opt a run: every configuration of the run has the same task.
    forEachIndex(threads, runs.size(), [&](std::size_t run, int) {
      throwIfStopRequested(options.stop);
      const RunRecord& first = result.records[run * configs.size()];
      const double t_opt = optimalTimeS(scenario.map(), scenario.plannerSettings(),
                                        Vec2(first.start.x, first.start.y), first.goal,
                                        scenario.spec().limits.v_max);
      for (std::size_t ci = 0; ci < configs.size(); ++ci) {
        result.records[run * configs.size() + ci].optimal_time_s = t_opt;
      }
    });
  }
  if (!result.shard) summarizeAll(result);
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

EvaluationResult mergeShards(std::vector<EvaluationResult> shards) {
  if (shards.empty()) throw std::invalid_argument("mergeShards: no shards");
  for (const EvaluationResult& s : shards) {
    if (!s.shard) {
      throw std::invalid_argument("mergeShards: the evaluation of '" + s.scenario +
                                  "' is not a shard's partial result");
    }
  }
  const EvaluationResult& first = shards.front();
  const std::size_t n = first.shard->count;
  const std::size_t nc = first.configs.size();
  const auto name = [](const EvaluationResult& s) {
    return "shard " + std::to_string(s.shard->index) + "/" + std::to_string(s.shard->count);
  };
  std::vector<const EvaluationResult*> by_index(n, nullptr);
  for (const EvaluationResult& s : shards) {
    const auto differs = [&](const std::string& what) {
      return std::invalid_argument("mergeShards: " + name(s) + " of '" + s.scenario +
                                   "' belongs to another study than " + name(first) + ": " + what);
    };
    if (s.shard->count != n) throw differs("the shard count differs");
    if (s.scenario != first.scenario) throw differs("scenario '" + first.scenario + "'");
    if (s.runs != first.runs) throw differs(std::to_string(s.runs) + " runs");
    if (s.seed != first.seed) throw differs("seed " + std::to_string(s.seed));
    const bool same_configs =
        s.configs.size() == nc &&
        std::equal(s.configs.begin(), s.configs.end(), first.configs.begin(),
                   [](const RunConfig& a, const RunConfig& b) { return a.name == b.name; });
    if (!same_configs) throw differs("other configurations");
    if (s.barn_score != first.barn_score || s.recovery != first.recovery ||
        s.reacting_groups != first.reacting_groups) {
      throw differs("other options or scenario settings");
    }
    const EvaluationResult*& slot = by_index.at(s.shard->index);
    if (slot) throw std::invalid_argument("mergeShards: " + name(s) + " is given twice");
    slot = &s;
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (!by_index[k]) {
      throw std::invalid_argument("mergeShards: shard " + std::to_string(k) + "/" +
                                  std::to_string(n) + " is missing");
    }
  }
  EvaluationResult out;
  out.scenario = first.scenario;
  out.runs = first.runs;
  out.seed = first.seed;
  out.configs = first.configs;
  out.reacting_groups = first.reacting_groups;
  out.recovery = first.recovery;
  out.barn_score = first.barn_score;
  out.records.resize(out.runs * nc);
  std::vector<bool> filled(out.records.size(), false);
  for (EvaluationResult& s : shards) {
    if (s.records.size() != s.shard->runsOf(s.runs).size() * nc) {
      throw std::invalid_argument("mergeShards: " + name(s) + " holds " +
                                  std::to_string(s.records.size()) + " records, expected " +
                                  std::to_string(s.shard->runsOf(s.runs).size() * nc));
    }
    for (RunRecord& r : s.records) {
      if (r.run >= out.runs || !s.shard->covers(r.run) || r.config >= nc ||
          r.run_seed != runSeed(out.seed, r.run) || filled[r.run * nc + r.config]) {
        throw std::invalid_argument("mergeShards: " + name(s) + " holds a record of run " +
                                    std::to_string(r.run) + ", configuration " +
                                    std::to_string(r.config) + " that is not its own");
      }
      filled[r.run * nc + r.config] = true;
      out.records[r.run * nc + r.config] = std::move(r);
    }
    out.wall_time_s += s.wall_time_s;
  }
  summarizeAll(out);
  return out;
}

EvaluationResult pool(const std::vector<const EvaluationResult*>& results, std::string name) {
  if (results.empty()) throw std::invalid_argument("pool: no results");
  EvaluationResult out;
  out.scenario = std::move(name);
  out.seed = results.front()->seed;
  out.configs = results.front()->configs;
  out.barn_score = true;
  std::set<std::string> reacting;
  for (const EvaluationResult* r : results) {
    if (r->shard) {
      throw std::invalid_argument("pool: scenario '" + r->scenario +
                                  "' is a shard's partial result: merge the shards first");
    }
    const bool same =
        r->configs.size() == out.configs.size() &&
        std::equal(r->configs.begin(), r->configs.end(), out.configs.begin(),
                   [](const RunConfig& a, const RunConfig& b) { return a.name == b.name; });
    if (!same) {
      throw std::invalid_argument("pool: scenario '" + r->scenario +
                                  "' was not run with the same configurations as '" +
                                  results.front()->scenario + "'");
    }
    for (RunRecord record : r->records) {
      record.run += out.runs;
      out.records.push_back(std::move(record));
    }
    out.runs += r->runs;
    out.wall_time_s += r->wall_time_s;
    out.recovery = out.recovery || r->recovery;
    out.barn_score = out.barn_score && r->barn_score;
    reacting.insert(r->reacting_groups.begin(), r->reacting_groups.end());
  }
  out.reacting_groups.assign(reacting.begin(), reacting.end());
  summarizeAll(out);
  return out;
}

std::vector<FailureClasses> classifyFailures(const EvaluationResult& result) {
  const std::size_t n = result.configs.size();
  std::vector<FailureClasses> out(n);
  std::optional<std::size_t> oracle;
  for (std::size_t ci = 0; ci < n; ++ci) {
    if (result.configs[ci].controller == "oracle") {
      oracle = ci;
      break;
    }
  }
  for (FailureClasses& f : out) f.oracle_known = oracle.has_value();
  for (const RunRecord& r : result.records) {
    const EpisodeMetrics& m = r.metrics;
    if (m.outcome == EpisodeOutcome::Success) continue;
    FailureClasses& f = out.at(r.config);
    const bool oracle_failed =
        oracle && r.config != *oracle &&
        result.records.at(r.run * n + *oracle).metrics.outcome != EpisodeOutcome::Success;
    if (m.outcome == EpisodeOutcome::PlanningFailed) {
      ++f.planning_failed;
    } else if (oracle_failed) {
      ++f.unavoidable;
    } else if (m.outcome == EpisodeOutcome::CollisionDynamic) {
      ++(std::abs(m.collision_speed_mps) <= kMovingSpeedMps ? f.hit_standing : f.hit_moving);
    } else if (m.outcome == EpisodeOutcome::CollisionStatic) {
      ++f.static_collision;
    } else {
      ++f.timeout;
    }
  }
  return out;
}

ConfigSummary summarize(const EvaluationResult& result, std::size_t config) {
  ConfigSummary s;
  s.config = result.configs.at(config);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  double steps = 0, time = 0, speed = 0, tracking = 0, controller = 0, planning = 0;
  double min_sep = std::numeric_limits<double>::infinity();
  std::size_t cs = 0, cd = 0, passive = 0, to = 0, pf = 0;
  std::vector<double> step_us;
  std::size_t checks = 0, interventions = 0, evasions = 0;
  double replans = 0.0, replanning = 0.0, barn = 0.0;
  for (const RunRecord& r : result.records) {
    if (r.config != config) continue;
    const EpisodeMetrics& m = r.metrics;
    ++s.runs;
    const double score =
        barnScore(m.outcome == EpisodeOutcome::Success, m.sim_time_s, r.optimal_time_s);
    if (std::isfinite(score)) {
      barn += score;
      ++s.barn_scored_runs;
    }
    checks += m.shield_checks;
    interventions += m.shield_interventions;
    evasions += m.shield_evasions;
    replans += m.replans;
    replanning += m.replanning_time_s;
    planning += m.planning_time_s;
    for (double t : m.step_times_s) step_us.push_back(t * 1e6);
    switch (m.outcome) {
      case EpisodeOutcome::Success:
        ++s.successes;
        steps += m.steps;
        time += m.sim_time_s;
        speed += m.mean_speed_mps;
        tracking += m.tracking_error_m;
        controller += m.controller_time_s;
        min_sep = std::min(min_sep, m.min_separation_m);
        break;
      case EpisodeOutcome::CollisionStatic:
        ++cs;
        break;
      case EpisodeOutcome::CollisionDynamic:
        ++cd;
        if (m.collision_speed_mps <= kPassiveSpeedMps) ++passive;
        break;
      case EpisodeOutcome::Timeout:
        ++to;
        break;
      case EpisodeOutcome::PlanningFailed:
        ++pf;
        break;
    }
  }
  if (s.runs == 0) return s;
  const double n = static_cast<double>(s.runs);
  s.success_rate = static_cast<double>(s.successes) / n;
  s.success_ci95 = wilsonInterval(s.successes, s.runs);
  s.collision_static_rate = static_cast<double>(cs) / n;
  s.collision_dynamic_rate = static_cast<double>(cd) / n;
  s.collision_rate = static_cast<double>(cs + cd) / n;
  s.passive_collision_rate = static_cast<double>(passive) / n;
  s.timeout_rate = static_cast<double>(to) / n;
  s.planning_failure_rate = static_cast<double>(pf) / n;
  s.mean_planning_time_s = planning / n;
  const double k = static_cast<double>(s.successes);
  s.mean_steps = s.successes ? steps / k : nan;
  s.mean_time_to_goal_s = s.successes ? time / k : nan;
  s.mean_speed_mps = s.successes ? speed / k : nan;
  s.mean_tracking_error_m = s.successes ? tracking / k : nan;
  s.mean_controller_time_s = s.successes ? controller / k : nan;
  s.min_separation_m = s.successes ? min_sep : nan;
  s.shield_intervention_rate =
      checks > 0 ? static_cast<double>(interventions) / static_cast<double>(checks) : nan;
  s.shield_evasion_rate =
      checks > 0 ? static_cast<double>(evasions) / static_cast<double>(checks) : nan;
  s.mean_replans = replans / n;
  s.mean_replanning_time_s = replanning / n;
  if (s.barn_scored_runs > 0) s.mean_barn_score = barn / static_cast<double>(s.barn_scored_runs);
  s.step_time_us_p50 = percentileNearestRank(step_us, 50.0);
  s.step_time_us_p99 = percentileNearestRank(step_us, 99.0);
  s.step_time_us_max = percentileNearestRank(step_us, 100.0);
  return s;
}

PairedSummary summarizePaired(const EvaluationResult& result) {
  const std::size_t nc = result.configs.size();
  PairedSummary p;
  p.configs.resize(nc);
  for (std::size_t run = 0; run < result.runs; ++run) {
    bool all = true;
    for (std::size_t c = 0; c < nc; ++c) {
      all = all && result.records.at(run * nc + c).metrics.outcome == EpisodeOutcome::Success;
    }
    if (!all) continue;
    ++p.runs;
    for (std::size_t c = 0; c < nc; ++c) {
      const EpisodeMetrics& m = result.records[run * nc + c].metrics;
      p.configs[c].mean_steps += m.steps;
      p.configs[c].mean_speed_mps += m.mean_speed_mps;
      p.configs[c].mean_tracking_error_m += m.tracking_error_m;
      p.configs[c].mean_path_length_m += m.path_length_m;
    }
  }
  const double n =
      p.runs > 0 ? static_cast<double>(p.runs) : std::numeric_limits<double>::quiet_NaN();
  for (auto& c : p.configs) {
    c.mean_steps /= n;
    c.mean_speed_mps /= n;
    c.mean_tracking_error_m /= n;
    c.mean_path_length_m /= n;
  }
  return p;
}

std::size_t showcaseRun(const EvaluationResult& result) {
  const std::size_t nc = result.configs.size();
  if (result.runs == 0 || nc == 0 || result.records.size() != result.runs * nc) {
    throw std::invalid_argument("showcaseRun: the evaluation has no runs");
  }
  // Larger is better, compared lexicographically; the run index breaks ties (first wins).
  struct Score {
    std::size_t distinct = 0, successes = 0;
    double closeness = 0.0;  // -min separation
    auto operator<=>(const Score&) const = default;
  };
  std::size_t best = 0;
  std::optional<Score> best_score;
  for (std::size_t run = 0; run < result.runs; ++run) {
    std::vector<EpisodeOutcome> outcomes;
    Score score;
    double min_sep = std::numeric_limits<double>::infinity();
    bool planned = true;
    for (std::size_t c = 0; c < nc; ++c) {
      const EpisodeMetrics& m = result.records[run * nc + c].metrics;
      planned = planned && m.outcome != EpisodeOutcome::PlanningFailed;
      if (std::find(outcomes.begin(), outcomes.end(), m.outcome) == outcomes.end())
        outcomes.push_back(m.outcome);
      if (m.outcome == EpisodeOutcome::Success) ++score.successes;
      min_sep = std::min(min_sep, m.min_separation_m);
    }
    if (!planned) continue;
    score.distinct = outcomes.size();
    score.closeness = std::isfinite(min_sep) ? -min_sep : -std::numeric_limits<double>::max();
    if (!best_score || *best_score < score) {
      best_score = score;
      best = run;
    }
  }
  return best;
}

}  // namespace ofnav::eval
