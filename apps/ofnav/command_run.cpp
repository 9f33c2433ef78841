// `ofnav run` (one episode of a scenario, with the paper's Fig. 2 and a JSON trace) and
// `ofnav eval` (many paired episodes, the paper's Table I).
#include <fmt/core.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <utility>

#include "cli_common.hpp"
#include "ofnav/eval/evaluation.hpp"
#include "ofnav/eval/report.hpp"
#include "ofnav/io/atomic_file.hpp"
#include "ofnav/io/evaluation_shard.hpp"
#include "ofnav/io/scenario_loader.hpp"
#include "ofnav/plot/episode_figure.hpp"
#include "ofnav/replay/replay.hpp"
#include "shard_study.hpp"

namespace ofnav::cli {

namespace {

namespace fs = std::filesystem;

nlohmann::json finiteOrNull(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json metricsJson(const EpisodeMetrics& m) {
  nlohmann::json j;
  j["outcome"] = std::string(toString(m.outcome));
  j["plan_status"] = std::string(toString(m.plan_status));
  j["steps"] = m.steps;
  j["sim_time_s"] = m.sim_time_s;
  j["planning_time_s"] = m.planning_time_s;
  j["controller_time_s"] = m.controller_time_s;
  j["mean_speed_mps"] = m.mean_speed_mps;
  j["path_length_m"] = m.path_length_m;
  j["tracking_error_m"] = m.tracking_error_m;
  j["min_separation_m"] = finiteOrNull(m.min_separation_m);
  j["min_static_clearance_m"] = finiteOrNull(m.min_static_clearance_m);
  j["replans"] = m.replans;
  j["collision_speed_mps"] = m.collision_speed_mps;
  // The controller's steps by status and its own counters (docs/controllers.md).
  nlohmann::json steps = nlohmann::json::object(), counters = nlohmann::json::object();
  for (std::size_t i = 0; i < kControlStatusCount; ++i) {
    steps[std::string(toString(static_cast<ControlStatus>(i)))] = m.controller.steps[i];
  }
  for (const ControllerCounter& c : m.controller.counters) counters[std::string(c.name)] = c.value;
  j["controller"] = {{"steps", steps}, {"counters", counters}};
  return j;
}

nlohmann::json obstaclesJson(const std::vector<ObstacleState>& obstacles) {
  nlohmann::json a = nlohmann::json::array();
  for (const ObstacleState& o : obstacles) {
    a.push_back(
        {o.position.x(), o.position.y(), o.velocity.x(), o.velocity.y(), o.radius, o.present});
  }
  return a;
}

std::string traceJson(const std::string& scenario, const eval::RunConfig& config,
                      std::uint64_t seed, const EpisodeConfig& ec, const EpisodeResult& r) {
  nlohmann::json j;
  j["scenario"] = scenario;
  j["config"] = config.name;
  j["run_seed"] = seed;
  j["dt"] = ec.dt;
  j["start"] = {ec.start.x, ec.start.y, ec.start.yaw};
  j["goal"] = {ec.goal.x(), ec.goal.y()};
  j["metrics"] = metricsJson(r.metrics);
  j["reference"] = nlohmann::json::array();
  for (const Vec2& p : r.reference.waypoints) j["reference"].push_back({p.x(), p.y()});
  // The recovery's paths (sim/recovery.hpp), each from the robot's position at time t.
  j["replans"] = nlohmann::json::array();
  for (const ReplannedPath& rp : r.replanned) {
    nlohmann::json w = nlohmann::json::array();
    for (const Vec2& p : rp.path.waypoints) w.push_back({p.x(), p.y()});
    j["replans"].push_back({{"t", rp.t}, {"waypoints", std::move(w)}});
  }
  j["obstacle_fields"] = {"x", "y", "vx", "vy", "radius", "present"};
  j["steps"] = nlohmann::json::array();
  for (const TraceStep& s : r.trace) {
    nlohmann::json diagnostics = nlohmann::json::object();
    for (const Diagnostic& d : s.diagnostics) diagnostics[std::string(d.name)] = finiteOrNull(d.value);
    j["steps"].push_back({{"t", s.t},
                          {"pose", {s.pose.x, s.pose.y, s.pose.yaw}},
                          {"command", {s.command.v, s.command.omega}},
                          {"status", std::string(toString(s.status))},
                          {"diagnostics", std::move(diagnostics)},
                          {"obstacles", obstaclesJson(s.obstacles)}});
  }
  j["final"] = {{"t", r.final_time_s},
                {"pose", {r.final_pose.x, r.final_pose.y, r.final_pose.yaw}},
                {"obstacles", obstaclesJson(r.final_obstacles)},
                {"collided_obstacle", r.collided_obstacle}};
  return j.dump() + "\n";
}

struct RunArgs {
  std::string model = kDefaultModel;
  std::string scenario;
  std::uint64_t seed = 1;
  std::string config = "improved-astar+ofnav-mpc";
  std::string png, trace, html;
  bool json = false;
  bool print_config = false;
};

int runCommand(const RunArgs& a) {
  if (a.print_config) return printScenarioConfig(a.scenario);
  // Checked before the episode runs, as `ofnav plan` does.
  if (!a.png.empty() && fs::path(a.png).extension() != ".png") {
    throw InputError("--png: expected a path ending in .png, got '" + a.png + "'");
  }
  if (!a.html.empty() && fs::path(a.html).extension() != ".html") {
    throw InputError("--html: expected a path ending in .html, got '" + a.html + "'");
  }
  const std::pair<const char*, const std::string&> files[] = {
      {"--png", a.png}, {"--trace", a.trace}, {"--html", a.html}};
  for (std::size_t i = 0; i < std::size(files); ++i) {
    for (std::size_t j = i + 1; j < std::size(files); ++j) {
      if (!files[i].second.empty() && !files[j].second.empty() &&
          fs::absolute(files[i].second).lexically_normal() ==
              fs::absolute(files[j].second).lexically_normal()) {
        throw InputError(std::string(files[i].first) + " and " + files[j].first +
                         " name the same file '" + files[i].second +
                         "': one would overwrite the other");
      }
    }
  }
  for (const auto& [flag, file] : files) {
    if (file.empty()) continue;
    const fs::path p(file);
    const fs::path parent = p.has_parent_path() ? p.parent_path() : fs::path(".");
    if (!fs::is_directory(parent)) {
      throw InputError(std::string(flag) + ": output folder '" + parent.string() +
                       "' does not exist");
    }
  }
  const eval::RunConfig config = eval::parseRunConfig(a.config);
  const Scenario scenario = io::loadScenario(a.scenario);
  const bool keep_trace = !a.png.empty() || !a.trace.empty() || !a.html.empty();
  acceptInterrupts();
  const EpisodeResult r = eval::runScenarioEpisode(scenario, config, a.seed, keep_trace,
                                                   modelFor({config}, a.model), interruptToken());
  const InstanceResult drawn = scenario.instantiate(a.seed);
  const EpisodeConfig& ec = drawn.instance.config;
  const EpisodeMetrics& m = r.metrics;

  // Outputs first, all or nothing; then the report.
  io::AtomicOutputGroup outputs;
  if (!a.trace.empty())
    outputs.write(a.trace, traceJson(scenario.spec().name, config, a.seed, ec, r));
  if (!a.html.empty()) {
    const replay::ReplayScene scene = replay::ReplayScene::of(
        ec, fmt::format("{} · {} · seed {} · {} in {:.1f} s", scenario.spec().name,
                        eval::displayName(config), a.seed, toString(m.outcome), m.sim_time_s));
    outputs.write(a.html, replay::replayHtml(scenario.map().grid(), scene,
                                             {{config.name, eval::displayName(config), &r}}));
  }
  if (!a.png.empty() && !r.trace.empty()) {
    plot::EpisodeFigureOptions fo;
    fo.title = fmt::format("{} · {} · seed {} · {} in {:.1f} s", scenario.spec().name,
                           eval::displayName(config), a.seed, toString(m.outcome), m.sim_time_s);
    fo.speed_max_mps = ec.limits.v_max;
    fo.robot_radius_m = ec.robot_radius_m;
    const fs::path tmp = outputs.add(a.png);
    plot::renderEpisodeFigure(scenario.map().grid(), r, Vec2(ec.start.x, ec.start.y), ec.goal, fo,
                              tmp);
  }
  outputs.commit();

  if (a.json) {
    nlohmann::json j = metricsJson(m);
    j["scenario"] = scenario.spec().name;
    j["config"] = config.name;
    j["run_seed"] = a.seed;
    j["start"] = {ec.start.x, ec.start.y, ec.start.yaw};
    j["goal"] = {ec.goal.x(), ec.goal.y()};
    fmt::print("{}\n", j.dump(2));
  } else {
    fmt::print("scenario {}  config {}  run seed {}\n", scenario.spec().name, config.name, a.seed);
    fmt::print("start ({:.2f}, {:.2f})  goal ({:.2f}, {:.2f})  obstacles {}\n", ec.start.x,
               ec.start.y, ec.goal.x(), ec.goal.y(), drawn.instance.obstacles.size());
    fmt::print("outcome           {}\n", toString(m.outcome));
    fmt::print("steps             {}  ({:.2f} s simulated)\n", m.steps, m.sim_time_s);
    fmt::print("planning time     {:.3f} ms\n", 1e3 * m.planning_time_s);
    fmt::print("controller time   {:.3f} ms total\n", 1e3 * m.controller_time_s);
    fmt::print("mean speed        {:.3f} m/s\n", m.mean_speed_mps);
    fmt::print(
        "path length       {:.2f} m (reference {:.2f} m)\n", m.path_length_m,
        r.reference.waypoints.empty() ? 0.0 : [&] {
          double len = 0;
          const auto& w = r.reference.waypoints;
          for (std::size_t i = 1; i < w.size(); ++i) len += (w[i] - w[i - 1]).norm();
          return len;
        }());
    fmt::print("tracking error    {:.4f} m\n", m.tracking_error_m);
    fmt::print("min separation    {:.3f} m\n", m.min_separation_m);
    fmt::print("min clearance     {:.3f} m\n", m.min_static_clearance_m);
    if (ec.recovery.enabled) {
      fmt::print("replans           {}  ({:.3f} ms)\n", m.replans, 1e3 * m.replanning_time_s);
    }
    std::string counts;
    for (std::size_t i = 0; i < kControlStatusCount; ++i) {
      if (m.controller.steps[i] == 0) continue;
      counts += fmt::format("{}{} {}", counts.empty() ? "" : ", ",
                            toString(static_cast<ControlStatus>(i)), m.controller.steps[i]);
    }
    for (const ControllerCounter& c : m.controller.counters) {
      counts += fmt::format(", {} {}", c.name, c.value);
    }
    fmt::print("controller steps  {}\n", counts);
  }
  return m.outcome == EpisodeOutcome::Success ? kExitOk : kExitFailure;
}

struct EvalArgs {
  std::string model = kDefaultModel;
  std::string scenario;
  std::size_t runs = 100;
  std::uint64_t seed = 1;
  /// ofnav's controller, then the paper's Table I pair.
  std::string configs = "improved-astar+ofnav-mpc,astar+ofmpc,improved-astar+ofmpc";
  int threads = 0;
  std::string out;
  std::string shard;  ///< "K/N" (docs/cluster.md); empty: the whole study
  bool quiet = false;
  bool print_config = false;
  const ShardedStudy* merged = nullptr;  ///< `ofnav merge`: the records come from these shards
};

int evalCommand(const EvalArgs& a) {
  if (a.print_config) return printScenarioConfig(a.scenario);
  const std::vector<eval::RunConfig> configs = eval::parseRunConfigs(a.configs);
  if (a.runs == 0) throw InputError("--runs: expected at least 1 run, got 0");
  std::optional<eval::Shard> shard;
  if (!a.shard.empty()) {
    shard = parseShardOption(a.shard);
    if (a.out.empty()) throw InputError("--shard: needs --out, the folder for the shard's records");
    checkShardSize(*shard, a.runs, configs.size());
  }
  std::optional<io::OutputFolder> outputs;  // nothing appears before commit()
  if (!a.out.empty()) outputs.emplace(outputFolder(a.out));
  const Scenario scenario = io::loadScenario(a.scenario);
  eval::EvaluationOptions options;
  options.runs = a.runs;
  options.seed = a.seed;
  options.threads = a.threads;
  options.model = modelFor(configs, a.model);
  options.shard = shard;
  if (!a.quiet && isatty(STDERR_FILENO)) options.progress = drawProgress;
  const std::string model_file = options.model ? a.model : std::string();
  const std::vector<StudyScenario> scenarios = {
      {".", a.scenario, scenarioChecksum(a.scenario, scenario)}};
  acceptInterrupts();
  options.stop = interruptToken();
  eval::EvaluationResult result;
  if (a.merged) {
    a.merged->checkScenarios(scenarios);
    a.merged->checkModel(a.model, model_file.empty() ? "" : fileChecksum(model_file));
    result = a.merged->merged(".");
  } else {
    result = eval::evaluate(scenario, configs, options);
  }
  if (shard) {
    // A shard's folder: its records for `ofnav merge`, readable as CSV too (docs/cluster.md).
    const io::ShardFiles files = io::shardFiles(result);
    outputs->write("runs.csv", eval::runsCsv(result));
    outputs->write("timings.csv", eval::timingsCsv(result));
    outputs->write(io::kShardRecordsFile, files.records_json);
    outputs->write(io::kShardStepTimesFile, files.step_times);
    outputs->write(kShardManifestFile,
                   manifestJson(shardManifest(*shard, a.runs, a.seed, scenarios, model_file,
                                              a.threads, result.wall_time_s)));
    outputs->commit();
    fmt::print(stderr, "ofnav eval: shard {}/{}: {} episodes in {:.2f} s, wrote {}\n", shard->index,
               shard->count, result.records.size(), result.wall_time_s, a.out);
    return kExitOk;
  }
  const std::string table = eval::tableMarkdown(result);
  if (outputs) {
    outputs->write("runs.csv", eval::runsCsv(result));
    outputs->write("timings.csv", eval::timingsCsv(result));
    outputs->write("table.md", table);
    outputs->write("summary.json", eval::summaryJson(result));
    outputs->commit();
  }
  fmt::print("{}", table);
  fmt::print(stderr, "ofnav eval: {} episodes in {:.2f} s wall time{}\n",
             result.runs * configs.size(), result.wall_time_s,
             a.merged ? fmt::format(" (the {} shards' added)", a.merged->count()) : "");
  return kExitOk;
}

void addEvalOptions(CLI::App* ev, EvalArgs& a) {
  ev->add_option("--scenario", a.scenario, "Scenario file (docs/scenarios.md)")
      ->required()
      ->check(CLI::ExistingFile);
  ev->add_option("--runs", a.runs, "Episodes per configuration")
      ->capture_default_str()
      ->check(notNegative())
      ->check(CLI::Range(0, 1'000'000));
  ev->add_option("--seed", a.seed, "Base seed; run i uses runSeed(seed, i)")
      ->capture_default_str()
      ->check(notNegative());
  ev->add_option("--configs", a.configs, "Comma-separated PLANNER+CONTROLLER list")
      ->capture_default_str();
  ev->add_option("--threads", a.threads, "Worker threads (0: all cores)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1024));
  ev->add_option("--out", a.out, "Folder for runs.csv, timings.csv, table.md and summary.json");
  ev->add_option("--shard", a.shard,
                 "Run only shard K of N (runs i with i mod N = K, K from 0) and write its records "
                 "to --out for `ofnav merge` (docs/cluster.md)");
  ev->add_flag("--quiet", a.quiet, "No progress bar");
  ev->add_flag("--print-config", a.print_config, kPrintConfigHelp);
  ev->add_option("--model", a.model, "Neural-OFMPC model file (.ofnn)")->capture_default_str();
}

}  // namespace

void registerRunCommands(CLI::App& app, Action& action) {
  auto run_args = std::make_shared<RunArgs>();
  CLI::App* run = app.add_subcommand(
      "run",
      "Run one episode of a scenario and print its metrics (exit 0 on success, 1 on collision, "
      "timeout or planning failure).");
  run->add_option("--scenario", run_args->scenario, "Scenario file (docs/scenarios.md)")
      ->required()
      ->check(CLI::ExistingFile);
  run->add_option("--seed", run_args->seed,
                  "Run seed (the run_seed column of an eval's runs.csv reproduces that run)")
      ->check(notNegative());
  run->add_option("--config", run_args->config, "PLANNER+CONTROLLER, e.g. improved-astar+mppi")
      ->capture_default_str();
  run->add_option("--png", run_args->png, "Write the paper's Fig. 2 for this episode");
  run->add_option("--trace", run_args->trace, "Write the per-step trace as JSON");
  run->add_option("--html", run_args->html,
                  "Write a self-contained replay page of the episode (docs/replay.md)");
  run->add_flag("--json", run_args->json, "Print the metrics as JSON");
  run->add_flag("--print-config", run_args->print_config, kPrintConfigHelp);
  run->add_option("--model", run_args->model, "Neural-OFMPC model file (.ofnn)")
      ->capture_default_str();
  run->callback([run_args, &action] { action = [run_args] { return runCommand(*run_args); }; });

  auto eval_args = std::make_shared<EvalArgs>();
  CLI::App* ev = app.add_subcommand(
      "eval",
      "Run paired seeded episodes of a scenario for several configurations in parallel and "
      "print a Table I analogue (docs/cli.md).");
  addEvalOptions(ev, *eval_args);
  ev->callback([eval_args, &action] { action = [eval_args] { return evalCommand(*eval_args); }; });
}

int mergeEvalStudy(const std::vector<std::string>& args, const ShardedStudy& study) {
  EvalArgs a;
  parseRecordedCommand(args, [&](CLI::App* c) { addEvalOptions(c, a); });
  a.merged = &study;
  return evalCommand(a);
}

}  // namespace ofnav::cli
