// `ofnav reproduce`: the paper's results in one command — Table I (S1), Table II (S2, S3),
// Figs. 1-5 and DIR/REPORT.md beside the paper's own numbers; beyond the paper, ofnav-mpc as a
// third column of Table II and Figs. 6-7. With --train it first retrains the Neural-OFMPC model
// from scratch (needs libtorch); otherwise it uses the shipped model.
#include <fmt/core.h>

#include <chrono>
#include <filesystem>
#include <optional>

#include "cli_common.hpp"
#include "ofnav/eval/evaluation.hpp"
#include "ofnav/eval/report.hpp"
#include "ofnav/io/map_loader.hpp"
#include "ofnav/io/model_file.hpp"
#include "ofnav/io/scenario_loader.hpp"
#include "ofnav/io/training_config.hpp"
#include "ofnav/planning/planner_factory.hpp"
#include "ofnav/plot/episode_figure.hpp"
#include "ofnav/plot/path_figure.hpp"
#include "ofnav/replay/replay.hpp"
#ifdef OFNAV_HAVE_TORCH
#include "ofnav/train/kernels.hpp"
#include "ofnav/train/learning_loop.hpp"
#include "ofnav/train/trainer.hpp"
#endif

namespace ofnav::cli {

#ifdef OFNAV_HAVE_TORCH
// command_train.cpp
void renderLearningCurvesFor(const train::LearningResult& r, const std::filesystem::path& png);
std::string learningCurveCsv(const train::LearningResult& r);
#endif

namespace {

namespace fs = std::filesystem;

struct ReproduceArgs {
  std::string out = "out/reproduce";
  std::size_t runs = 100;
  std::uint64_t seed = 1;
  int threads = 0;
  bool train = false;
  std::string model = "models/neural_ofmpc.ofnn";
  std::string root = ".";  ///< the repository: scenarios/, maps/, configs/, models/
};

std::string pct(double v) {
  return std::isfinite(v) ? fmt::format("{:.1f}", 100.0 * v) : "–";
}
std::string num(double v, int d) {
  return std::isfinite(v) ? fmt::format("{:.{}f}", v, d) : "–";
}

/// Paper's Table I and Table II values, for the reference columns.
struct PaperColumn {
  double success, steps, controller_s, speed, tracking, planning_s;
};
constexpr PaperColumn kPaperT1Astar{77.0, 7224.8, 5.6688, 0.381, 0.065, 0.0075};
constexpr PaperColumn kPaperT1Improved{93.0, 7112.7, 3.0207, 0.442, 0.019, 0.0587};
constexpr PaperColumn kPaperS2Ofmpc{99.0, 1716.4, 0.7851, 0.315, 0.012, NAN};
constexpr PaperColumn kPaperS2Neural{100.0, 526.6, 0.4819, 0.462, 0.05, NAN};
constexpr PaperColumn kPaperS3Ofmpc{86.0, 6680.9, 4.6056, 0.363, 0.019, NAN};
constexpr PaperColumn kPaperS3Neural{97.0, 846.9, 1.3658, 0.488, 0.043, NAN};

/// A side-by-side table: paper columns, then ofnav's columns for the same configurations, then
/// (when given) ofnav's own controller on the same episodes, which the paper does not have.
std::string comparison(const eval::EvaluationResult& r, const PaperColumn& p0,
                       const PaperColumn& p1, const eval::ConfigSummary* ours = nullptr) {
  const auto& a = r.summaries.at(0);
  const auto& b = r.summaries.at(1);
  std::string t = fmt::format(
      "| Metric | paper (Python, i9): {0} | paper (Python, i9): {1} | ofnav: {0} | ofnav: {1} "
      "|{2}\n|---|---:|---:|---:|---:|{3}\n",
      eval::displayName(a.config), eval::displayName(b.config),
      ours ? fmt::format(" ofnav, beyond the paper: {} |", eval::displayName(ours->config)) : "",
      ours ? "---:|" : "");
  const auto success = [](const eval::ConfigSummary& c) {
    return fmt::format("{} [{}, {}]", pct(c.success_rate), pct(c.success_ci95.first),
                       pct(c.success_ci95.second));
  };
  const auto row = [&](const std::string& name, double q0, double q1, const std::string& o0,
                       const std::string& o1, const std::string& o2) {
    t += fmt::format(
        "| {} | {} | {} | {} | {} |{}\n", name, std::isfinite(q0) ? fmt::format("{}", q0) : "–",
        std::isfinite(q1) ? fmt::format("{}", q1) : "–", o0, o1, ours ? " " + o2 + " |" : "");
  };
  const eval::ConfigSummary& c = ours ? *ours : a;  // read only when ours is given
  row("Success rate (%)", p0.success, p1.success, success(a), success(b), success(c));
  row("Avg. steps", p0.steps, p1.steps, num(a.mean_steps, 1), num(b.mean_steps, 1),
      num(c.mean_steps, 1));
  row("Avg. planning time (s)", p0.planning_s, p1.planning_s, num(a.mean_planning_time_s, 5),
      num(b.mean_planning_time_s, 5), num(c.mean_planning_time_s, 5));
  row("Avg. controller time (s)", p0.controller_s, p1.controller_s,
      num(a.mean_controller_time_s, 4), num(b.mean_controller_time_s, 4),
      num(c.mean_controller_time_s, 4));
  row("Avg. speed (m/s)", p0.speed, p1.speed, num(a.mean_speed_mps, 3), num(b.mean_speed_mps, 3),
      num(c.mean_speed_mps, 3));
  row("Avg. tracking error (m)", p0.tracking, p1.tracking, num(a.mean_tracking_error_m, 4),
      num(b.mean_tracking_error_m, 4), num(c.mean_tracking_error_m, 4));
  row("Collision rate (%)", NAN, NAN, pct(a.collision_rate), pct(b.collision_rate),
      pct(c.collision_rate));
  row("Timeout rate (%)", NAN, NAN, pct(a.timeout_rate), pct(b.timeout_rate), pct(c.timeout_rate));
  return t;
}

/// Fig. 2/4/5: one episode of `scenario` under `config`, drawn to `png`; returns the run.
EpisodeResult episodeFigure(const Scenario& scenario, const eval::RunConfig& config,
                            std::uint64_t seed, const std::shared_ptr<const ResidualMlp>& model,
                            const fs::path& png) {
  const EpisodeResult r =
      eval::runScenarioEpisode(scenario, config, seed, true, model, interruptToken());
  const EpisodeConfig ec = scenario.instantiate(seed).instance.config;
  plot::EpisodeFigureOptions fo;
  fo.title =
      fmt::format("{} · {} · {} in {:.1f} s", scenario.spec().name, eval::displayName(config),
                  toString(r.metrics.outcome), r.metrics.sim_time_s);
  fo.speed_max_mps = ec.limits.v_max;
  fo.robot_radius_m = ec.robot_radius_m;
  if (r.trace.empty()) return r;  // planning failed: no episode to draw
  plot::renderEpisodeFigure(scenario.map().grid(), r, Vec2(ec.start.x, ec.start.y), ec.goal, fo,
                            png);
  return r;
}

/// The replay page (docs/replay.md) of one figure's episode under its configurations.
std::string figureReplay(
    const Scenario& scenario, std::uint64_t seed, const std::string& title,
    const std::vector<std::pair<eval::RunConfig, const EpisodeResult*>>& runs) {
  const EpisodeConfig ec = scenario.instantiate(seed).instance.config;
  const replay::ReplayScene scene = replay::ReplayScene::of(ec, title);
  std::vector<replay::ReplayRun> list;
  for (const auto& [config, episode] : runs) {
    list.push_back({config.name, eval::displayName(config), episode});
  }
  return replay::replayHtml(scenario.map().grid(), scene, list);
}

/// Everything `reproduce` reads, read before anything is written: bad input exits 2 with
/// nothing written.
struct ReproduceInputs {
  ReproduceInputs(Scenario a, Scenario b, Scenario c)
      : s1(std::move(a)), s2(std::move(b)), s3(std::move(c)) {}
  Scenario s1, s2, s3;
  std::vector<Scenario> reacting;            ///< s1, s2, s3 for each reaction, in kReactions' order
  std::shared_ptr<const ResidualMlp> model;  ///< the shipped model (none with --train)
  bool fig3 = false;                         ///< prepareModel() wrote fig3_learning_curves.png
#ifdef OFNAV_HAVE_TORCH
  io::TrainingConfigFile training;
  std::vector<Scenario> training_scenarios;
#endif
};

/// The same scenarios with obstacles that react to the robot (docs/scenarios.md): the paper
/// does not say whether its obstacles can walk into a robot that stands still. The last: the
/// yielding scenarios with the recovery on (docs/simulation.md, "Recovery"), beyond the paper.
constexpr const char* kReactions[] = {"reflect", "yield", "yield_recovery"};

ReproduceInputs readInputs(const ReproduceArgs& a) {
  const fs::path root = a.root;
  ReproduceInputs in{io::loadScenario(root / "scenarios/s1.yaml"),
                     io::loadScenario(root / "scenarios/s2.yaml"),
                     io::loadScenario(root / "scenarios/s3.yaml")};
  for (const char* reaction : kReactions) {
    for (const char* s : {"s1", "s2", "s3"}) {
      in.reacting.push_back(
          io::loadScenario(root / "scenarios" / fmt::format("{}_{}.yaml", s, reaction)));
    }
  }
  if (!a.train) in.model = std::make_shared<const ResidualMlp>(io::loadResidualModel(a.model));
#ifdef OFNAV_HAVE_TORCH
  if (a.train) {
    in.training = io::loadTrainingConfig(root / "configs/train.yaml");
    in.training.config.seed = a.seed;
    for (const auto& f : in.training.scenarios)
      in.training_scenarios.push_back(io::loadScenario(f));
  }
#else
  if (a.train) {
    throw InputError(
        "--train needs an ofnav built with libtorch (scripts/install-deps.sh "
        "installs libtorch-dev; rebuild with -DOFNAV_WITH_TORCH=ON)");
  }
#endif
  return in;
}

/// The model the tables run: retrained from scratch with --train (writing the model, its
/// learning curve and Fig. 3), else the shipped one (copying its Fig. 3 when it has one).
/// Returns the report's line on where the model came from.
std::string prepareModel(const ReproduceArgs& a, ReproduceInputs& in, io::OutputFolder& outputs) {
  if (a.train) {
#ifdef OFNAV_HAVE_TORCH
    std::vector<const Scenario*> ptrs;
    for (const auto& s : in.training_scenarios) ptrs.push_back(&s);
    fmt::print(stderr, "reproduce: training {} learning episodes\n", in.training.config.episodes);
    train::LearningResult lr = train::runLearningLoop(
        ptrs, in.training.config,
        [](const train::LearningEpisode&) { throwIfStopRequested(interruptToken()); });
    lr.model.commit = gitCommit();
    lr.model.training_kernels = train::kernelReport();
    outputs.write("neural_ofmpc.ofnn", io::serializeResidualModel(lr.model));
    outputs.write("learning_curve.csv", learningCurveCsv(lr));
    renderLearningCurvesFor(lr, outputs.add("fig3_learning_curves.png"));
    in.fig3 = true;
    in.model = std::make_shared<const ResidualMlp>(lr.model);
    return fmt::format("retrained from scratch with configs/train.yaml, seed {}, on {}", a.seed,
                       lr.model.training_kernels);
#endif
  }
  const fs::path curve = fs::path(a.model).parent_path() / "learning_curve.png";
  if (fs::exists(curve)) {
    fs::copy_file(curve, outputs.add("fig3_learning_curves.png"),
                  fs::copy_options::overwrite_existing);
    in.fig3 = true;
  }
  return fmt::format(
      "the shipped model {} (trained at commit {}, seed {}, on {})", a.model,
      in.model->commit.empty() ? "unknown" : in.model->commit, in.model->training_seed,
      in.model->training_kernels.empty() ? "unrecorded kernels" : in.model->training_kernels);
}

/// Table I (S1) and Table II (S2, S3), then each again on the reacting scenarios; every table's
/// runs are written as CSV.
struct ReproduceTables {
  std::vector<eval::RunConfig> t1, t2;  ///< the configurations of Table I and of Table II
  eval::EvaluationResult r1, r2, r3;
  std::vector<eval::RunConfig> ours;             ///< ofnav's controller, Table II's third column
  eval::EvaluationResult o2, o3;                 ///< it on S2 and S3, the same episodes
  std::vector<eval::EvaluationResult> reacting;  ///< in ReproduceInputs::reacting's order
};

ReproduceTables runTables(const ReproduceArgs& a, const ReproduceInputs& in,
                          io::OutputFolder& outputs) {
  eval::EvaluationOptions eo;
  eo.runs = a.runs;
  eo.seed = a.seed;
  eo.threads = a.threads;
  eo.model = in.model;
  eo.stop = interruptToken();
  ReproduceTables t;
  t.t1 = eval::parseRunConfigs("astar+ofmpc,improved-astar+ofmpc");
  t.t2 = eval::parseRunConfigs("improved-astar+ofmpc,improved-astar+neural-ofmpc");
  fmt::print(stderr, "reproduce: Table I on S1, Table II on S2 and S3 ({} runs each)\n", a.runs);
  t.r1 = eval::evaluate(in.s1, t.t1, eo);
  t.r2 = eval::evaluate(in.s2, t.t2, eo);
  t.r3 = eval::evaluate(in.s3, t.t2, eo);
  outputs.write("table1_s1_runs.csv", eval::runsCsv(t.r1));
  outputs.write("table2_s2_runs.csv", eval::runsCsv(t.r2));
  outputs.write("table2_s3_runs.csv", eval::runsCsv(t.r3));
  // ofnav's controller on the same run seeds, in files of its own so that the paper's stay as
  // they were.
  t.ours = eval::parseRunConfigs("improved-astar+ofnav-mpc");
  t.o2 = eval::evaluate(in.s2, t.ours, eo);
  t.o3 = eval::evaluate(in.s3, t.ours, eo);
  outputs.write("table2_s2_ofnav_mpc_runs.csv", eval::runsCsv(t.o2));
  outputs.write("table2_s3_ofnav_mpc_runs.csv", eval::runsCsv(t.o3));
  for (std::size_t i = 0; i < in.reacting.size(); ++i) {
    t.reacting.push_back(eval::evaluate(in.reacting[i], i % 3 == 0 ? t.t1 : t.t2, eo));
    const std::string name = in.reacting[i].spec().name;
    outputs.write(fmt::format("table{}_{}_runs.csv", i % 3 == 0 ? 1 : 2, name),
                  eval::runsCsv(t.reacting.back()));
  }
  return t;
}

/// The first run in which Neural-OFMPC (Table II's second configuration) collided and ofnav's
/// controller (`ours`, one configuration on the same runs) reached the goal.
std::optional<std::size_t> evasionRun(const eval::EvaluationResult& table,
                                      const eval::EvaluationResult& ours) {
  for (std::size_t run = 0; run < ours.records.size(); ++run) {
    const EpisodeOutcome neural = table.records.at(2 * run + 1).metrics.outcome;
    if ((neural == EpisodeOutcome::CollisionDynamic || neural == EpisodeOutcome::CollisionStatic) &&
        ours.records[run].metrics.outcome == EpisodeOutcome::Success) {
      return run;
    }
  }
  return std::nullopt;
}

/// Fig. 1: the three planners on the office map; Fig. 2: run 0 of Table I under both planners;
/// Figs. 4-5: run 0 of S2 / S3 under OFMPC and Neural-OFMPC; Figs. 6-7: an evasion.
void renderFigures(const ReproduceArgs& a, const ReproduceInputs& in, const ReproduceTables& t,
                   io::OutputFolder& outputs) {
  const fs::path root = a.root;
  {
    const OccupancyGrid grid = io::loadMap(root / "maps/office.yaml");
    PlanningMapOptions mo;
    mo.inflation_radius_m = 0.12;
    const PlanningMap map(grid, mo);
    std::vector<plot::PathSeries> series;
    const Vec2 start(1.5, 1.5), goal(28.5, 18.5);
    for (const std::string& p : plannerNames()) {
      // Fig. 1 is the paper's planners and the peers; jps only finds astar's optimum faster.
      if (p == "jps") continue;
      auto planner = makePlanner(p, map);
      const PlanResult pr = planner->plan({start, goal, {}});
      if (pr.ok()) {
        series.push_back({eval::plannerDisplayName(p), pr.path.waypoints, pr.path.dense});
      }
    }
    plot::renderPathFigure(grid, series, start, goal, {"Fig. 1: office map"},
                           outputs.add("fig1_paths.png"));
  }
  const std::uint64_t run0 = runSeed(a.seed, 0);
  const auto& model = in.model;
  // Each figure's pair of runs, also as one replay page (replay_figN.html).
  struct Pair {
    const Scenario* scenario;
    const char* name;
    const char* title;
    const eval::RunConfig* configs[2];
    const char* pngs[2];
  };
  const Pair pairs[] = {{&in.s1,
                         "fig2",
                         "Fig. 2 — S1, run 0",
                         {&t.t1[0], &t.t1[1]},
                         {"fig2a_astar_ofmpc.png", "fig2b_improved_astar_ofmpc.png"}},
                        {&in.s2,
                         "fig4",
                         "Fig. 4 — S2, run 0",
                         {&t.t2[0], &t.t2[1]},
                         {"fig4a_s2_ofmpc.png", "fig4b_s2_neural_ofmpc.png"}},
                        {&in.s3,
                         "fig5",
                         "Fig. 5 — S3, run 0",
                         {&t.t2[0], &t.t2[1]},
                         {"fig5a_s3_ofmpc.png", "fig5b_s3_neural_ofmpc.png"}}};
  for (const Pair& p : pairs) {
    const EpisodeResult a =
        episodeFigure(*p.scenario, *p.configs[0], run0, model, outputs.add(p.pngs[0]));
    const EpisodeResult b =
        episodeFigure(*p.scenario, *p.configs[1], run0, model, outputs.add(p.pngs[1]));
    outputs.write(
        fmt::format("replay_{}.html", p.name),
        figureReplay(*p.scenario, run0, p.title, {{*p.configs[0], &a}, {*p.configs[1], &b}}));
  }
  // Figs. 6-7: the first run of S2 / S3 in which Neural-OFMPC was hit and ofnav-mpc reached the
  // goal, under both.
  const std::pair<const eval::EvaluationResult*, const eval::EvaluationResult*> tables[] = {
      {&t.r2, &t.o2}, {&t.r3, &t.o3}};
  const Scenario* scenarios[] = {&in.s2, &in.s3};
  for (int i = 0; i < 2; ++i) {
    const std::optional<std::size_t> run = evasionRun(*tables[i].first, *tables[i].second);
    if (!run) continue;
    const std::uint64_t seed = tables[i].second->records.at(*run).run_seed;
    const std::string s = i == 0 ? "s2" : "s3";
    const EpisodeResult a =
        episodeFigure(*scenarios[i], t.t2[1], seed, model,
                      outputs.add(fmt::format("fig{}a_{}_neural_ofmpc_hit.png", 6 + i, s)));
    const EpisodeResult b =
        episodeFigure(*scenarios[i], t.ours[0], seed, model,
                      outputs.add(fmt::format("fig{}b_{}_ofnav_mpc.png", 6 + i, s)));
    outputs.write(fmt::format("replay_fig{}.html", 6 + i),
                  figureReplay(*scenarios[i], seed,
                               fmt::format("Fig. {} — {}, run seed {}: hit, and the evasion", 6 + i,
                                           i == 0 ? "S2" : "S3", seed),
                               {{t.t2[1], &a}, {t.ours[0], &b}}));
  }
}

/// DIR/REPORT.md: the tables beside the paper's numbers, and the figures.
std::string reportMarkdown(const ReproduceArgs& a, const ReproduceInputs& in,
                           const ReproduceTables& t, const std::string& training_note,
                           double seconds) {
  const auto& r1 = t.r1;
  const auto& r2 = t.r2;
  const auto& r3 = t.r3;
  const auto& reacting = in.reacting;
  const auto& reacting_results = t.reacting;
  std::string md;
  md += "# ofnav reproduction report\n\n";
  md += fmt::format(
      "- date: {}\n- ofnav commit: {}\n- machine: {}\n- runs per scenario: {}, base seed {} "
      "(run i uses runSeed({}, i)), threads {}\n- Neural-OFMPC model: {}\n- wall time: {:.1f} s\n"
      "- command: `ofnav reproduce --out {} --runs {} --seed {}{}`\n\n",
      today(), gitCommit(), machine(), a.runs, a.seed, a.seed,
      a.threads > 0 ? std::to_string(a.threads) : std::string("all"), training_note, seconds, a.out,
      a.runs, a.seed, a.train ? " --train" : "");
  md +=
      "The paper's columns are its own numbers (Python on an Intel Core i9, its own maps and "
      "step length); ofnav's are measured here. docs/experiments/reproduction.md explains the "
      "differences.\n\n";
  md += "## Table I — S1: A*-OFMPC vs Improved A*-OFMPC\n\n" +
        comparison(r1, kPaperT1Astar, kPaperT1Improved);
  md += "\n<details><summary>Full ofnav table</summary>\n\n" + eval::tableMarkdown(r1) +
        "\n</details>\n\n";
  md += "## Table II — S2: Improved A*-OFMPC vs Improved A*-Neural-OFMPC\n\n" +
        comparison(r2, kPaperS2Ofmpc, kPaperS2Neural, &t.o2.summaries.at(0));
  md += "\n<details><summary>Full ofnav table</summary>\n\n" + eval::tableMarkdown(r2) +
        "\n</details>\n\n";
  md += "## Table II — S3: Improved A*-OFMPC vs Improved A*-Neural-OFMPC\n\n" +
        comparison(r3, kPaperS3Ofmpc, kPaperS3Neural, &t.o3.summaries.at(0));
  md += "\n<details><summary>Full ofnav table</summary>\n\n" + eval::tableMarkdown(r3) +
        "\n</details>\n\n";
  md +=
      "## The same tables with obstacles that react to the robot\n\n"
      "Above, the obstacles do not react to the robot: one that reaches a robot standing "
      "still hits it, and those hits are most of ofnav's failures, where the paper reports "
      "only timeouts. Below, the same run seeds (same maps, starts, goals and initial "
      "obstacles) on `scenarios/<s>_reflect.yaml`, where the obstacles bounce off the robot as "
      "off a wall, and `<s>_yield.yaml`, where they wait while their next step would run into "
      "it. A collision is then always the robot driving into an obstacle. Last, "
      "`<s>_yield_recovery.yaml`: the yielding episodes with a switch beyond the paper "
      "meant to let a robot and an obstacle waiting for each other get out (a robot blocked "
      "2 s next to standing obstacles replans around them; docs/simulation.md, "
      "\"Recovery\").\n\n";
  const std::pair<PaperColumn, PaperColumn> paper[] = {{kPaperT1Astar, kPaperT1Improved},
                                                       {kPaperS2Ofmpc, kPaperS2Neural},
                                                       {kPaperS3Ofmpc, kPaperS3Neural}};
  for (std::size_t i = 0; i < reacting.size(); ++i) {
    const eval::EvaluationResult& r = reacting_results[i];
    md += fmt::format("### {} — {}\n\n", i % 3 == 0 ? "Table I" : "Table II",
                      reacting[i].spec().name) +
          comparison(r, paper[i % 3].first, paper[i % 3].second);
    md += "\n<details><summary>Full ofnav table</summary>\n\n" + eval::tableMarkdown(r) +
          "\n</details>\n\n";
  }
  md += "## Figures\n\n";
  md += "Fig. 1 — A*, SDM-A* and Improved A* on the office map:\n\n![Fig. 1](fig1_paths.png)\n\n";
  md +=
      "Fig. 2 — S1, run 0, (a) A*-OFMPC and (b) Improved A*-OFMPC:\n\n"
      "| (a) | (b) |\n|---|---|\n| ![](fig2a_astar_ofmpc.png) | "
      "![](fig2b_improved_astar_ofmpc.png) |\n\n"
      "Both runs in a browser, in sync: [replay_fig2.html](replay_fig2.html)\n\n";
  if (in.fig3) {
    md += "Fig. 3 — learning curves:\n\n![Fig. 3](fig3_learning_curves.png)\n\n";
  }
  md +=
      "Fig. 4 — S2, run 0, (a) Improved A*-OFMPC and (b) Improved A*-Neural-OFMPC:\n\n"
      "| (a) | (b) |\n|---|---|\n| ![](fig4a_s2_ofmpc.png) | ![](fig4b_s2_neural_ofmpc.png) |\n\n"
      "Both runs in a browser, in sync: [replay_fig4.html](replay_fig4.html)\n\n";
  md +=
      "Fig. 5 — S3, run 0, (a) Improved A*-OFMPC and (b) Improved A*-Neural-OFMPC:\n\n"
      "| (a) | (b) |\n|---|---|\n| ![](fig5a_s3_ofmpc.png) | ![](fig5b_s3_neural_ofmpc.png) |\n\n"
      "Both runs in a browser, in sync: [replay_fig5.html](replay_fig5.html)\n";
  for (int i = 0; i < 2; ++i) {
    const std::string s = i == 0 ? "s2" : "s3";
    const std::string a_png = fmt::format("fig{}a_{}_neural_ofmpc_hit.png", 6 + i, s);
    if (!evasionRun(i == 0 ? r2 : r3, i == 0 ? t.o2 : t.o3)) continue;  // no figure drawn
    md += fmt::format(
        "\nFig. {0} — beyond the paper: {1}, the first run in which (a) Improved "
        "A*-Neural-OFMPC was hit and (b) Improved A*-ofnav-mpc reached the goal; the same run "
        "seed:\n\n| (a) | (b) |\n|---|---|\n| ![]({2}) | ![](fig{0}b_{3}_ofnav_mpc.png) |\n\n"
        "Both runs in a browser, in sync: [replay_fig{0}.html](replay_fig{0}.html)\n",
        6 + i, i == 0 ? "S2" : "S3", a_png, s);
  }
  return md;
}

int reproduceCommand(const ReproduceArgs& a) {
  const fs::path out = a.out;
  io::OutputFolder outputs = outputFolder(a.out);  // nothing appears before commit()
  const auto t0 = std::chrono::steady_clock::now();
  ReproduceInputs in = readInputs(a);
  acceptInterrupts();
  const std::string training_note = prepareModel(a, in, outputs);
  const ReproduceTables tables = runTables(a, in, outputs);
  renderFigures(a, in, tables, outputs);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string md = reportMarkdown(a, in, tables, training_note, seconds);
  outputs.write("REPORT.md", md);
  outputs.commit();
  fmt::print("{}", md);
  fmt::print(stderr, "reproduce: wrote {} in {:.1f} s\n", (out / "REPORT.md").string(), seconds);
  return kExitOk;
}

}  // namespace

void registerReproduceCommand(CLI::App& app, Action& action) {
  auto a = std::make_shared<ReproduceArgs>();
  CLI::App* c = app.add_subcommand(
      "reproduce",
      "Regenerate the paper's results: Table I (S1), Table II (S2, S3), Figs. 1-5 and "
      "OUT/REPORT.md with the paper's numbers beside ofnav's. Run from the repository root "
      "(or give --root).");
  c->add_option("--out", a->out, "Output folder")->capture_default_str();
  c->add_option("--runs", a->runs, "Runs per scenario")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  c->add_option("--seed", a->seed, "Base seed")->capture_default_str()->check(notNegative());
  c->add_option("--threads", a->threads, "Worker threads (0: all cores)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1024));
  c->add_flag("--train", a->train, "Retrain the Neural-OFMPC model first (needs libtorch)");
  c->add_option("--model", a->model, "Model to evaluate without --train")->capture_default_str();
  c->add_option("--root", a->root, "Repository root (scenarios/, maps/, configs/)")
      ->capture_default_str()
      ->check(CLI::ExistingDirectory);
  c->callback([a, &action] { action = [a] { return reproduceCommand(*a); }; });
}

}  // namespace ofnav::cli
