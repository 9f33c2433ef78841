// `ofnav train`: the Neural-OFMPC learning loop (paper §VI). Built with libtorch only; without
// it the command explains how to enable it.
#include <fmt/core.h>

#include <chrono>
#include <filesystem>

#include "cli_common.hpp"
#include "ofnav/common/cancellation.hpp"
#include "ofnav/io/atomic_file.hpp"
#include "ofnav/io/format_error.hpp"
#include "ofnav/io/model_file.hpp"
#include "ofnav/io/scenario_loader.hpp"
#include "ofnav/io/training_config.hpp"
#include "ofnav/plot/line_chart.hpp"
#ifdef OFNAV_HAVE_TORCH
#include "ofnav/train/kernels.hpp"
#include "ofnav/train/learning_loop.hpp"
#endif

namespace ofnav::cli {

namespace {

namespace fs = std::filesystem;

struct TrainArgs {
  std::string config = "configs/train.yaml";
  std::uint64_t seed = 0;
  bool seed_given = false;
  std::string out = "models";
  std::string commit;
  int episodes = 0;  ///< 0: the config's
  bool quiet = false;
  bool print_config = false;
};

}  // namespace

#ifdef OFNAV_HAVE_TORCH
std::string learningCurveCsv(const train::LearningResult& r) {
  std::string out =
      "episode,scenario,run_seed,driver,outcome,steps,samples,dataset_size,"
      "cumulative_success_rate,cumulative_collision_rate,shield_intervention_rate,train_loss,"
      "validation_loss\n";
  for (const auto& e : r.episodes) {
    out += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{}\n", e.episode, e.scenario,
                       e.run_seed, e.driver, toString(e.outcome), e.steps, e.samples,
                       e.dataset_size, e.cumulative_success_rate, e.cumulative_collision_rate,
                       e.shield_intervention_rate, e.train_loss, e.validation_loss);
  }
  return out;
}

/// The paper's Fig. 3: (a) cumulative success rate, (b) cumulative collision rate, plus (c) the
/// weighted Huber loss after each retrain.
void renderLearningCurvesFor(const train::LearningResult& r, const std::filesystem::path& png) {
  plot::LineSeries success{"success rate", {}, {}}, collisions{"collision rate", {}, {}};
  plot::LineSeries train_loss{"train", {}, {}}, val_loss{"validation", {}, {}};
  for (const auto& e : r.episodes) {
    const double x = e.episode;
    success.x.push_back(x);
    success.y.push_back(e.cumulative_success_rate);
    collisions.x.push_back(x);
    collisions.y.push_back(e.cumulative_collision_rate);
    train_loss.x.push_back(x);
    train_loss.y.push_back(e.train_loss);
    val_loss.x.push_back(x);
    val_loss.y.push_back(e.validation_loss);
  }
  std::vector<plot::ChartPanel> panels(3);
  panels[0] = {"(a) Cumulative success rate",
               "learning episode",
               "success rate",
               {success},
               0.0,
               1.0,
               false};
  panels[1] = {"(b) Cumulative collision rate",
               "learning episode",
               "collision rate",
               {collisions},
               0.0,
               1.0,
               false};
  panels[2] = {"(c) Weighted Huber loss",
               "learning episode",
               "loss",
               {train_loss, val_loss},
               std::nullopt,
               std::nullopt,
               true};
  plot::renderLineChart(panels, {"Neural-OFMPC learning curves (Fig. 3)", 640, 420}, png);
}

#endif

namespace {

/// `--print-config`: needs no libtorch.
int printTrainingConfig(const TrainArgs& a) {
  std::vector<std::pair<std::string, std::string>> overrides;
  if (a.seed_given) overrides.emplace_back("seed", std::to_string(a.seed));
  if (a.episodes > 0) overrides.emplace_back("episodes", std::to_string(a.episodes));
  fmt::print("# the resolved configuration of {}\n{}", a.config,
             io::resolvedTrainingConfigYaml(a.config, overrides));
  return kExitOk;
}

#ifdef OFNAV_HAVE_TORCH
int trainCommand(const TrainArgs& a) {
  io::TrainingConfigFile file = io::loadTrainingConfig(a.config);
  if (a.seed_given) file.config.seed = a.seed;
  if (a.episodes > 0) file.config.episodes = a.episodes;
  if (fs::exists(a.out) && !fs::is_directory(a.out)) {
    throw InputError("--out: '" + a.out + "' exists and is not a folder");
  }
  try {  // before the training, not after it
    io::requireWritableFolder(a.out);
  } catch (const std::runtime_error& e) {
    throw InputError(std::string("--out: ") + e.what());
  }
  std::vector<Scenario> scenarios;
  for (std::size_t i = 0; i < file.scenarios.size(); ++i) {
    // The scenario's own error, behind the config file and the entry that names it.
    try {
      scenarios.push_back(io::loadScenario(file.scenarios[i]));
    } catch (const io::FormatError& e) {
      throw io::FormatError(a.config, "field 'scenarios[" + std::to_string(i) + "]'", e.what());
    }
  }
  std::vector<const Scenario*> pointers;
  for (const auto& s : scenarios) pointers.push_back(&s);
  acceptInterrupts();
  const auto t0 = std::chrono::steady_clock::now();
  train::LearningResult result =
      train::runLearningLoop(pointers, file.config, [&](const train::LearningEpisode& e) {
        throwIfStopRequested(interruptToken());
        if (a.quiet) return;
        fmt::print(stderr,
                   "episode {:>3}/{}  {:<14} {:<7} {:<17} steps {:>5}  data {:>6}  "
                   "success {:.2f}  collisions {:.2f}  loss {:.4f}/{:.4f}\n",
                   e.episode, file.config.episodes, e.scenario, e.driver, toString(e.outcome),
                   e.steps, e.dataset_size, e.cumulative_success_rate, e.cumulative_collision_rate,
                   e.train_loss, e.validation_loss);
      });
  // Without --commit, the commit this binary was configured at.
  result.model.commit = a.commit.empty() ? gitCommit() : a.commit;
  result.model.training_kernels = train::kernelReport();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // Serialised before the folder is made: a model the format refuses leaves nothing behind.
  const std::string model_bytes = io::serializeResidualModel(result.model);
  // The model's files only: the folder may hold others (models/ holds escape_teacher/).
  const fs::path dir = a.out;
  io::AtomicOutputGroup outputs;
  outputs.createFolder(dir);  // names the folder that cannot be made, and undoes it on failure
  outputs.write(dir / "neural_ofmpc.ofnn", model_bytes);
  const std::vector<char> state = train::torchStateDict(result.model);
  outputs.write(dir / "neural_ofmpc.pt", std::string(state.begin(), state.end()));
  outputs.write(dir / "learning_curve.csv", learningCurveCsv(result));
  renderLearningCurvesFor(result, outputs.add(dir / "learning_curve.png"));
  outputs.commit();
  const auto& last = result.episodes.back();
  fmt::print(
      "trained {} learning episodes in {:.1f} s: cumulative success {:.2f}, collisions "
      "{:.2f}, final train/validation loss {:.4f}/{:.4f}\n",
      result.episodes.size(), seconds, last.cumulative_success_rate, last.cumulative_collision_rate,
      last.train_loss, last.validation_loss);
  fmt::print("trained on {}\n", result.model.training_kernels);
  fmt::print("wrote {} (.ofnn, .pt) and {} (.csv, .png)\n", (dir / "neural_ofmpc").string(),
             (dir / "learning_curve").string());
  return kExitOk;
}
#else
int trainCommand(const TrainArgs&) {
  throw InputError(
      "this ofnav was built without libtorch, so it cannot train. Install it "
      "(scripts/install-deps.sh installs libtorch-dev) and rebuild: cmake -S . -B build "
      "-DOFNAV_WITH_TORCH=ON && cmake --build build. Evaluating a trained model "
      "(--config ...+neural-ofmpc) does not need libtorch.");
}
#endif

}  // namespace

void registerTrainCommand(CLI::App& app, Action& action) {
  auto a = std::make_shared<TrainArgs>();
  CLI::App* t = app.add_subcommand(
      "train",
      "Train the Neural-OFMPC residual policy (paper §VI): DAgger-style learning episodes on "
      "the training scenarios, hybrid-expert labels, weighted Huber loss, Adam. Writes "
      "OUT/neural_ofmpc.ofnn (the model ofnav loads), OUT/neural_ofmpc.pt (a torch state dict) "
      "and OUT/learning_curve.csv. Needs a build with libtorch.");
  t->add_option("--config", a->config, "Training configuration (docs/neural_ofmpc.md)")
      ->capture_default_str()
      ->check(CLI::ExistingFile);
  t->add_option("--seed", a->seed, "Seed (overrides the config's)")
      ->check(notNegative())
      ->each([a](const std::string&) { a->seed_given = true; });
  t->add_option("--out", a->out, "Output folder")->capture_default_str();
  t->add_option("--episodes", a->episodes, "Learning episodes (overrides the config's)")
      ->check(CLI::Range(1, 100000));
  t->add_option(
       "--commit", a->commit,
       "Project commit recorded in the model file (default: the commit ofnav was built at)")
      // Checked before training, not after it: the model file holds at most 256 bytes.
      ->check(CLI::Validator(
          [](const std::string& v) {
            return v.size() <= 256 ? std::string()
                                   : "at most 256 characters, got " + std::to_string(v.size());
          },
          "TEXT (<= 256 chars)"));
  t->add_flag("--quiet", a->quiet, "No per-episode progress on stderr");
  t->add_flag("--print-config", a->print_config,
              "Print the fully resolved training configuration (every key with the value it "
              "takes, defaults, base: and --seed/--episodes applied) as YAML and exit without "
              "training");
  t->callback([a, &action] {
    action = [a] { return a->print_config ? printTrainingConfig(*a) : trainCommand(*a); };
  });
}

}  // namespace ofnav::cli
