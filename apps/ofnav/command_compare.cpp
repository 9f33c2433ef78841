// `ofnav compare`: every configuration on identical episodes of several scenarios (ofnav's
// controllers and the peer baselines): one Table I analogue and one overlay figure per scenario,
// a summary.json and DIR/COMPARE.md. Paired like `ofnav eval`: run i of every configuration uses
// runSeed(seed, i), so the configurations meet the same start, goal and obstacles.
#include <fmt/core.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "cli_common.hpp"
#include "ofnav/eval/evaluation.hpp"
#include "ofnav/eval/report.hpp"
#include "ofnav/io/evaluation_shard.hpp"
#include "ofnav/io/scenario_loader.hpp"
#include "ofnav/plot/comparison_figure.hpp"
#include "ofnav/replay/replay.hpp"
#include "shard_study.hpp"

namespace ofnav::cli {

namespace {

namespace fs = std::filesystem;

struct CompareArgs {
  std::string scenarios = "s1,s2,s3";
  std::size_t runs = 100;
  std::uint64_t seed = 1;
  std::string configs;  ///< empty: eval::comparisonConfigs()
  int threads = 0;
  std::string model;  ///< empty: ROOT/models/neural_ofmpc.ofnn
  std::string root = ".";
  std::string out;
  bool quiet = false;
  bool barn_score = false;
  bool list_configs = false;
  bool print_config = false;
  std::string shard;                     ///< "K/N" (docs/cluster.md); empty: the whole study
  const ShardedStudy* merged = nullptr;  ///< `ofnav merge`: the records come from these shards
};

std::string joinedNames(const std::vector<eval::RunConfig>& configs) {
  std::string s;
  for (const auto& c : configs) s += (s.empty() ? "" : ",") + c.name;
  return s;
}

/// A scenario to compare on: where it came from and the folder its outputs go to.
struct ScenarioInput {
  std::string given;  ///< as on the command line
  fs::path file;
  Scenario scenario;
  std::string folder;   ///< the scenario's name: DIR/<folder>/
  std::size_t set = 0;  ///< index into the sets (ScenarioSet); kNoSet for a scenario of its own
};
constexpr std::size_t kNoSet = static_cast<std::size_t>(-1);

/// A folder given to --scenarios: every scenario file directly in it, reported one by one and
/// pooled (eval::pool).
struct ScenarioSet {
  std::string given;  ///< as on the command line
  fs::path dir;
  std::string folder;  ///< DIR/sets/<folder>/: `given` with '/' as '_', no leading '/'
};

/// The folder `name` names, if it names one: the path as given, else ROOT/scenarios/NAME.
std::optional<fs::path> scenarioFolder(const std::string& name, const fs::path& root) {
  std::error_code ec;
  const fs::path given = name;
  if (given.extension() == ".yaml" || given.extension() == ".yml") return std::nullopt;
  if (fs::is_directory(given, ec)) return given;
  if (fs::is_directory(root / "scenarios" / given, ec)) return root / "scenarios" / given;
  return std::nullopt;
}

/// Resolves and loads every scenario of the comma list, expanding folders into their .yaml
/// files (sorted by name, not recursive); the scenario names become folder names, so they must
/// be distinct and usable as one.
std::vector<ScenarioInput> loadScenarios(const std::string& list, const fs::path& root,
                                         std::vector<ScenarioSet>* sets = nullptr) {
  std::vector<ScenarioInput> out;
  std::vector<ScenarioSet> found;
  const auto add = [&](const std::string& given, const fs::path& file, std::size_t set) {
    Scenario scenario = io::loadScenario(file);
    const std::string folder = scenario.spec().name;
    const bool usable = !folder.empty() && folder != "." && folder != ".." && folder != "sets" &&
                        folder.find_first_of("/\\") == std::string::npos;
    if (!usable) {
      throw InputError(fmt::format("{}: scenario name '{}' cannot name an output folder",
                                   file.string(), folder));
    }
    for (const auto& s : out) {
      if (s.folder == folder) {
        throw InputError(fmt::format("--scenarios: '{}' and '{}' are both named '{}'",
                                     s.file.string(), file.string(), folder));
      }
    }
    out.push_back({given, file, std::move(scenario), folder, set});
  };
  std::size_t begin = 0;
  while (begin <= list.size()) {
    const std::size_t comma = std::min(list.find(',', begin), list.size());
    const std::string name = list.substr(begin, comma - begin);
    begin = comma + 1;
    if (name.empty()) throw InputError("--scenarios: empty scenario name in '" + list + "'");
    if (const std::optional<fs::path> dir = scenarioFolder(name, root)) {
      std::vector<fs::path> files;
      for (const auto& e : fs::directory_iterator(*dir)) {
        const fs::path ext = e.path().extension();
        if (e.is_regular_file() && (ext == ".yaml" || ext == ".yml")) files.push_back(e.path());
      }
      if (files.empty()) {
        throw InputError(
            fmt::format("--scenarios: folder '{}' holds no .yaml scenario file", dir->string()));
      }
      std::sort(files.begin(), files.end());
      // "barn/r025" -> "barn_r025", "/data/worlds/" -> "data_worlds".
      std::string folder = fs::path(name).lexically_normal().string();
      while (!folder.empty() && folder.back() == '/') folder.pop_back();
      while (!folder.empty() && folder.front() == '/') folder.erase(0, 1);
      std::replace(folder.begin(), folder.end(), '/', '_');
      if (folder.empty() || folder == ".") folder = "scenarios";
      for (const ScenarioSet& s : found) {
        if (s.folder == folder)
          throw InputError("--scenarios: folder '" + name + "' is listed twice");
      }
      found.push_back({name, *dir, folder});
      for (const fs::path& f : files) add(name, f, found.size() - 1);
    } else {
      add(name, resolveScenario(name, root, "--scenarios"), kNoSet);
    }
  }
  if (sets) *sets = std::move(found);
  return out;
}

/// One scenario's comparison, in memory.
struct ScenarioComparison {
  eval::EvaluationResult result;
  std::size_t shown_run = 0;  ///< the figure's run (eval::showcaseRun)
  std::uint64_t shown_seed = 0;
  std::string table;
};

/// Draws the shown run of every configuration over each other to `png`, and returns the
/// replay page of the same runs (docs/replay.md), re-running it with traces unless the
/// evaluation kept them (EvaluationOptions::trace_run).
std::string renderFigureAndReplay(const ScenarioInput& in, const ScenarioComparison& c,
                                  const std::shared_ptr<const ResidualMlp>& model,
                                  const fs::path& png) {
  const eval::EvaluationResult& r = c.result;
  std::vector<plot::ComparisonRun> runs;
  for (std::size_t k = 0; k < r.configs.size(); ++k) {
    const eval::RunConfig& config = r.configs[k];
    const eval::RunRecord& record = r.records.at(c.shown_run * r.configs.size() + k);
    EpisodeResult episode = record.traced
                                ? *record.traced
                                : eval::runScenarioEpisode(in.scenario, config, c.shown_seed, true,
                                                           model, interruptToken());
    // Everything but the timings is deterministic, so the re-run is the recorded run; say so
    // if not, since the figure would then show another episode than the table counts.
    const EpisodeMetrics& recorded = record.metrics;
    if (episode.metrics.outcome != recorded.outcome || episode.metrics.steps != recorded.steps) {
      fmt::print(stderr,
                 "ofnav compare: warning: {} run {} of {} re-ran to {} in {} steps, recorded {} "
                 "in {} steps\n",
                 in.folder, c.shown_run, config.name, toString(episode.metrics.outcome),
                 episode.metrics.steps, toString(recorded.outcome), recorded.steps);
    }
    runs.push_back(
        {eval::displayName(config), eval::plannerDisplayName(config.planner), std::move(episode)});
  }
  const EpisodeConfig ec = in.scenario.instantiate(c.shown_seed).instance.config;
  plot::ComparisonFigureOptions fo;
  fo.title = fmt::format("{} · run {} (run seed {}) · every configuration on the same episode",
                         in.folder, c.shown_run, c.shown_seed);
  plot::renderComparisonFigure(in.scenario.map().grid(), runs, Vec2(ec.start.x, ec.start.y),
                               ec.goal, fo, png);
  const replay::ReplayScene scene = replay::ReplayScene::of(ec, fo.title);
  std::vector<replay::ReplayRun> replayed;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    replayed.push_back({r.configs[k].name, runs[k].label, &runs[k].result});
  }
  return replay::replayHtml(in.scenario.map().grid(), scene, replayed);
}

/// One set's pooled table.
struct SetComparison {
  std::size_t scenarios = 0;
  std::string table;
};

std::string compareMarkdown(const CompareArgs& a, const std::vector<ScenarioInput>& inputs,
                            const std::vector<ScenarioSet>& sets,
                            const std::vector<ScenarioComparison>& comparisons,
                            const std::vector<SetComparison>& pooled,
                            const std::vector<eval::RunConfig>& configs,
                            const std::shared_ptr<const ResidualMlp>& model,
                            const std::string& model_file, double seconds,
                            const ShardedStudy* merged) {
  std::string md = "# ofnav compare: peer baselines on identical episodes\n\n";
  std::string config_list;
  for (const auto& c : configs) {
    config_list +=
        fmt::format("{}{} (`{}`)", config_list.empty() ? "" : ", ", eval::displayName(c), c.name);
  }
  md += fmt::format(
      "- date: {}\n- ofnav commit: {}\n- machine: {}\n- command: `{}`\n"
      "- runs per scenario: {}, base seed {} (run i uses runSeed({}, i) for every configuration), "
      "threads {}\n- configurations: {}\n- Neural-OFMPC model: {}\n- wall time: {:.1f} s\n\n",
      today(), gitCommit(), machine(), commandLine(), a.runs, a.seed, a.seed,
      a.threads > 0 ? std::to_string(a.threads) : std::string("all"), config_list,
      model ? fmt::format("{} (trained at commit {}, seed {})", model_file,
                          model->commit.empty() ? "unknown" : model->commit, model->training_seed)
            : std::string("not used"),
      seconds);
  if (merged) {
    md.insert(md.find("- wall time:"),
              fmt::format("- merged by `ofnav merge` from {} shards (run i in shard i mod {}), "
                          "each run on its own machine; the wall time is theirs added\n",
                          merged->count(), merged->count()));
  }
  md +=
      "Each figure shows one run of its scenario driven by every configuration: among the runs "
      "in which every configuration planned a path, the one whose outcomes differ most, then "
      "with the most successes, then with the closest encounter with an obstacle (the first on "
      "ties). `ofnav run --seed <run seed>` replays a single configuration's run. "
      "docs/baselines.md "
      "describes the peer controllers.\n\n";
  for (std::size_t k = 0; k < sets.size(); ++k) {
    md += fmt::format("## {}: {} scenarios pooled ({})\n\n{}\n", sets[k].given, pooled[k].scenarios,
                      sets[k].dir.string(), pooled[k].table);
  }
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const ScenarioInput& in = inputs[i];
    const ScenarioComparison& c = comparisons[i];
    md += fmt::format("## {} ({})\n\n{}\n", in.folder, in.file.string(), c.table);
    md += fmt::format(
        "Run {} (run seed {}) under every configuration:\n\n![{}: run {}]({}/paths.png)\n\n"
        "Scrub through it in a browser: [{}/replay.html]({}/replay.html). "
        "Replay one of them: `ofnav run --scenario {} --seed {} --config {} --html run.html`\n\n",
        c.shown_run, c.shown_seed, in.folder, c.shown_run, in.folder, in.folder, in.folder,
        in.file.string(), c.shown_seed, configs.front().name);
  }
  return md;
}

int compareCommand(const CompareArgs& a) {
  const std::vector<eval::RunConfig> configs =
      a.configs.empty() ? eval::comparisonConfigs() : eval::parseRunConfigs(a.configs);
  if (a.list_configs) {
    for (const auto& c : configs) fmt::print("{}\t{}\n", c.name, eval::displayName(c));
    return kExitOk;
  }
  if (a.print_config) {
    // One YAML document a scenario, in the order given.
    const std::vector<ScenarioInput> inputs = loadScenarios(a.scenarios, a.root);
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      if (i > 0) fmt::print("---\n");
      printScenarioConfig(inputs[i].file);
    }
    return kExitOk;
  }
  // Everything that can be bad input is checked before anything is run or written.
  if (a.runs == 0) throw InputError("--runs: expected at least 1 run, got 0");
  if (a.out.empty()) throw InputError("--out: required (the folder for the tables and figures)");
  std::optional<eval::Shard> shard;
  if (!a.shard.empty()) {
    shard = parseShardOption(a.shard);
    checkShardSize(*shard, a.runs, configs.size());
  }
  io::OutputFolder outputs = outputFolder(a.out);  // nothing appears before commit()
  const fs::path root = a.root;
  std::vector<ScenarioSet> sets;
  const std::vector<ScenarioInput> inputs = loadScenarios(a.scenarios, root, &sets);
  if (!a.configs.empty()) {
    for (const auto& config : configs) {
      if (config.controller != "oracle") continue;
      for (const ScenarioInput& in : inputs) {
        try {
          eval::requireRobotIndependentTraffic(in.scenario);
        } catch (const std::invalid_argument& e) {
          throw InputError(std::string("--configs ") + config.name + ": " + e.what());
        }
      }
    }
  }
  const std::string model_file =
      a.model.empty() ? (root / kDefaultModel).lexically_normal().string() : a.model;
  const std::shared_ptr<const ResidualMlp> model = modelFor(configs, model_file);
  std::vector<StudyScenario> studied;
  for (const ScenarioInput& in : inputs) {
    studied.push_back({in.folder, in.file.string(), scenarioChecksum(in.file, in.scenario)});
  }
  if (a.merged) {
    a.merged->checkScenarios(studied);
    a.merged->checkModel(model_file, model ? fileChecksum(model_file) : "");
  }

  const auto t0 = std::chrono::steady_clock::now();
  eval::EvaluationOptions options;
  options.runs = a.runs;
  options.seed = a.seed;
  options.threads = a.threads;
  options.model = model;
  options.barn_score = a.barn_score;
  options.shard = shard;
  // The figure's run: no need to run it again.
  if (a.runs == 1 && !shard && !a.merged) options.trace_run = 0;
  if (!a.quiet && isatty(STDERR_FILENO)) options.progress = drawProgress;

  acceptInterrupts();
  options.stop = interruptToken();
  std::vector<ScenarioComparison> comparisons;
  nlohmann::json summary = {{"command", commandLine()},
                            {"commit", gitCommit()},
                            {"runs", a.runs},
                            {"seed", a.seed},
                            {"configs", nlohmann::json::array()},
                            {"scenarios", nlohmann::json::array()}};
  for (const auto& c : configs) summary["configs"].push_back(c.name);
  for (const ScenarioInput& in : inputs) {
    if (!a.quiet) {
      fmt::print(stderr, "ofnav compare: {}: {} configurations x {} runs{}\n", in.folder,
                 configs.size(), a.runs,
                 a.merged ? ", merged from the shards"
                 : shard  ? fmt::format(", shard {}/{}", shard->index, shard->count)
                          : "");
    }
    ScenarioComparison c;
    // The oracle needs obstacles whose future does not depend on the robot: by default it is
    // left out where they react (listing it explicitly there was refused up front).
    // The scenarios of a set keep the same configurations, so that they pool.
    bool independent = eval::robotIndependentTraffic(in.scenario);
    for (const ScenarioInput& other : inputs) {
      if (in.set != kNoSet && other.set == in.set) {
        independent = independent && eval::robotIndependentTraffic(other.scenario);
      }
    }
    std::vector<eval::RunConfig> here;
    for (const auto& config : configs) {
      if (config.controller != "oracle" || independent) here.push_back(config);
    }
    c.result = a.merged ? a.merged->merged(in.folder) : eval::evaluate(in.scenario, here, options);
    if (shard) {
      // A shard's records for `ofnav merge`, readable as CSV too (docs/cluster.md).
      const fs::path dir = in.folder;
      const io::ShardFiles files = io::shardFiles(c.result);
      outputs.write(dir / "runs.csv", eval::runsCsv(c.result));
      outputs.write(dir / "timings.csv", eval::timingsCsv(c.result));
      outputs.write(dir / io::kShardRecordsFile, files.records_json);
      outputs.write(dir / io::kShardStepTimesFile, files.step_times);
      comparisons.push_back(std::move(c));
      continue;
    }
    c.shown_run = eval::showcaseRun(c.result);
    c.shown_seed = runSeed(a.seed, c.shown_run);
    c.table = eval::tableMarkdown(c.result) + "\n" + eval::failureClassesMarkdown(c.result);
    if (here.size() < configs.size()) {
      c.table += eval::robotIndependentTraffic(in.scenario)
                     ? "\nThe oracle is left out here: the obstacles of another scenario of its "
                       "set react to the robot, and the set is pooled over one list of "
                       "configurations.\n"
                     : "\nThe oracle is left out here: this scenario's obstacles react to the "
                       "robot, so their future is not known in advance.\n";
    }
    fmt::print("## {}\n\n{}\n", in.folder, c.table);

    const fs::path dir = in.folder;
    const std::string scenario_summary = eval::summaryJson(c.result);
    outputs.write(dir / "runs.csv", eval::runsCsv(c.result));
    outputs.write(dir / "timings.csv", eval::timingsCsv(c.result));
    outputs.write(dir / "table.md", c.table);
    outputs.write(dir / "summary.json", scenario_summary);
    outputs.write(dir / "replay.html",
                  renderFigureAndReplay(in, c, model, outputs.add(dir / "paths.png")));
    summary["scenarios"].push_back(nlohmann::json::parse(scenario_summary));
    comparisons.push_back(std::move(c));
  }
  if (shard) {
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    outputs.write(kShardManifestFile,
                  manifestJson(shardManifest(*shard, a.runs, a.seed, studied,
                                             model ? model_file : std::string(), a.threads,
                                             seconds)));
    outputs.commit();
    fmt::print(stderr, "ofnav compare: shard {}/{}: {} runs of {} scenarios in {:.1f} s, wrote {}\n",
               shard->index, shard->count, shard->runsOf(a.runs).size(), inputs.size(), seconds,
               a.out);
    return kExitOk;
  }
  // Each set pooled: one table over all its scenarios' runs.
  std::vector<SetComparison> pooled;
  summary["sets"] = nlohmann::json::array();
  for (std::size_t k = 0; k < sets.size(); ++k) {
    std::vector<const eval::EvaluationResult*> results;
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      if (inputs[i].set == k) results.push_back(&comparisons[i].result);
    }
    const eval::EvaluationResult all =
        eval::pool(results, fmt::format("{} ({} scenarios pooled)", sets[k].given, results.size()));
    SetComparison p{results.size(),
                    eval::tableMarkdown(all) + "\n" + eval::failureClassesMarkdown(all)};
    fmt::print("## {} pooled\n\n{}\n", sets[k].given, p.table);
    const fs::path dir = fs::path("sets") / sets[k].folder;
    const std::string set_summary = eval::summaryJson(all);
    outputs.write(dir / "table.md", p.table);
    outputs.write(dir / "summary.json", set_summary);
    nlohmann::json entry = nlohmann::json::parse(set_summary);
    entry["folder"] = sets[k].dir.string();
    summary["sets"].push_back(std::move(entry));
    pooled.push_back(std::move(p));
  }
  const double seconds =
      a.merged ? a.merged->wallTime()
               : std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  outputs.write("summary.json", summary.dump(2) + "\n");
  outputs.write("COMPARE.md", compareMarkdown(a, inputs, sets, comparisons, pooled, configs, model,
                                              model_file, seconds, a.merged));
  outputs.commit();
  fmt::print(stderr, "ofnav compare: wrote {} in {:.1f} s\n",
             (fs::path(a.out) / "COMPARE.md").string(), seconds);
  return kExitOk;
}

void addCompareOptions(CLI::App* c, CompareArgs& a) {
  c->add_option("--scenarios", a.scenarios,
                "Comma-separated scenario names (ROOT/scenarios/NAME.yaml), .yaml paths or "
                "folders (every .yaml file in it, each reported and all pooled)")
      ->capture_default_str();
  c->add_option("--runs", a.runs, "Episodes per configuration and scenario")
      ->capture_default_str()
      ->check(notNegative())
      ->check(CLI::Range(0, 1'000'000));
  c->add_option("--seed", a.seed, "Base seed; run i uses runSeed(seed, i)")
      ->capture_default_str()
      ->check(notNegative());
  c->add_option("--configs", a.configs,
                "Comma-separated PLANNER+CONTROLLER list (default: improved-astar with every "
                "controller, then astar+ofmpc: " +
                    joinedNames(eval::comparisonConfigs()) + ")");
  c->add_flag("--list-configs", a.list_configs,
              "Print the configurations that would run (name, display name) and exit");
  c->add_option("--threads", a.threads, "Worker threads (0: all cores)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1024));
  c->add_option("--model", a.model,
                std::string("Neural-OFMPC model file (.ofnn; default ROOT/") + kDefaultModel + ")");
  c->add_option("--root", a.root, "Repository root (scenarios/, models/)")
      ->capture_default_str()
      ->check(CLI::ExistingDirectory);
  c->add_option("--out", a.out,
                "Output folder: COMPARE.md, summary.json, per scenario NAME/table.md, "
                "runs.csv, timings.csv, summary.json, paths.png, replay.html, and per folder of "
                "scenarios "
                "sets/FOLDER/table.md, summary.json");
  c->add_flag("--barn-score", a.barn_score,
              "Also report the BARN score, success * T_opt / clip(T, 2 T_opt, 8 T_opt), with "
              "T_opt each run's Theta* path length at the robot radius over v_max "
              "(docs/experiments/barn.md)");
  c->add_flag("--quiet", a.quiet, "No progress output on stderr");
  c->add_flag("--print-config", a.print_config, kPrintConfigHelp);
  c->add_option("--shard", a.shard,
                "Run only shard K of N (runs i with i mod N = K, K from 0) and write its records "
                "to --out for `ofnav merge` (docs/cluster.md)");
}

}  // namespace

void registerCompareCommand(CLI::App& app, Action& action) {
  auto a = std::make_shared<CompareArgs>();
  CLI::App* c = app.add_subcommand(
      "compare",
      "Run every configuration on identical episodes of several scenarios: one table and one "
      "overlay figure per scenario, OUT/summary.json and OUT/COMPARE.md "
      "(docs/experiments/controller_comparison.md).");
  addCompareOptions(c, *a);
  c->callback([a, &action] { action = [a] { return compareCommand(*a); }; });
}

int mergeCompareStudy(const std::vector<std::string>& args, const ShardedStudy& study) {
  CompareArgs a;
  parseRecordedCommand(args, [&](CLI::App* c) { addCompareOptions(c, a); });
  a.merged = &study;
  return compareCommand(a);
}

}  // namespace ofnav::cli
