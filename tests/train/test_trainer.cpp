// Training (libtorch): the Eigen inference agrees with libtorch, a tiny learning loop lowers
// the validation loss, training is reproducible, and Python's torch.load reads the state dict.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "ofnav/io/scenario_loader.hpp"
#include "ofnav/random/rng.hpp"
#include "ofnav/train/learning_loop.hpp"
#include "ofnav/train/trainer.hpp"

namespace ofnav::train {
namespace {

namespace fs = std::filesystem;

FeatureVector randomFeatures(Rng& rng) {
  FeatureVector x;
  for (int i = 0; i < kFeatureCount; ++i) x(i) = static_cast<float>(rng.uniform(-1.0, 1.0));
  return x;
}

/// A synthetic dataset whose targets are a smooth function of the features.
std::vector<TrainingSample> synthetic(std::size_t n, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<TrainingSample> data(n);
  for (auto& s : data) {
    s.features = randomFeatures(rng);
    s.target = Eigen::Vector2f(std::tanh(s.features(0) - 0.5f * s.features(3)),
                               std::tanh(0.8f * s.features(6) * s.features(12)));
    s.weight = s.features(1) > 0.0f ? 3.0f : 1.0f;
  }
  return data;
}

TEST(Trainer, EigenInferenceAgreesWithLibtorch) {
  ResidualMlp m;
  TrainerOptions o;
  o.epochs = 1;
  trainResidualMlp(synthetic(500, 1), o, true, m);  // libtorch's initialisation, then 1 epoch
  Rng rng(42);
  for (int t = 0; t < 200; ++t) {
    const FeatureVector x = randomFeatures(rng);
    const Eigen::Vector2f a = m.forward(x), b = torchForward(m, x);
    EXPECT_NEAR(a(0), b(0), 1e-5);
    EXPECT_NEAR(a(1), b(1), 1e-5);
  }
}

TEST(Trainer, ValidationLossFallsAndTrainingIsReproducible) {
  const auto data = synthetic(3000, 2);
  TrainerOptions o;
  o.epochs = 8;
  o.seed = 5;
  ResidualMlp a, b;
  const auto la = trainResidualMlp(data, o, true, a);
  const auto lb = trainResidualMlp(data, o, true, b);
  ASSERT_EQ(la.size(), 8u);
  EXPECT_LT(la.back().validation, 0.5 * la.front().validation);
  EXPECT_LT(la.back().train, la.front().train);
  for (std::size_t i = 0; i < la.size(); ++i) {
    EXPECT_EQ(la[i].validation, lb[i].validation);  // one thread, same seed: identical
  }
  EXPECT_EQ(a.w4, b.w4);
}

TEST(LearningLoop, ATinyConfigurationRunsAndItsLossFalls) {
  const Scenario scenario =
      io::loadScenario(std::string(OFNAV_SOURCE_DIR) + "/scenarios/train/clutter.yaml");
  LearningConfig c;
  c.episodes = 3;
  c.max_steps = 400;
  c.trainer.epochs = 4;
  c.seed = 7;
  const LearningResult r = runLearningLoop({&scenario}, c);
  ASSERT_EQ(r.episodes.size(), 3u);
  EXPECT_EQ(r.episodes[0].driver, "expert");
  EXPECT_EQ(r.episodes[1].driver, "policy");
  EXPECT_GT(r.episodes[2].dataset_size, r.episodes[0].dataset_size);
  ASSERT_EQ(r.last_training.size(), 4u);
  EXPECT_LT(r.last_training.back().validation, r.last_training.front().validation * 1.05);
  EXPECT_NO_THROW(r.model.validate());
  EXPECT_EQ(r.model.training_seed, 7u);
  // The model records the features it was trained on.
  EXPECT_EQ(r.model.feature_set, c.neural.features.set);
}

TEST(LearningLoop, TheEscapeTeacherTrainsReproducibly) {
  // configs/train_escape.yaml's expert (ofnav-mpc's escape layer as the screening), on a tiny
  // loop: the same seed gives the same episodes, dataset and weights.
  const Scenario scenario =
      io::loadScenario(std::string(OFNAV_SOURCE_DIR) + "/scenarios/train/traffic.yaml");
  LearningConfig c;
  c.episodes = 2;
  c.max_steps = 300;
  c.trainer.epochs = 2;
  c.seed = 11;
  c.expert.screening = ExpertScreening::Escape;
  const LearningResult a = runLearningLoop({&scenario}, c);
  const LearningResult b = runLearningLoop({&scenario}, c);
  ASSERT_EQ(a.episodes.size(), 2u);
  for (std::size_t i = 0; i < a.episodes.size(); ++i) {
    EXPECT_EQ(a.episodes[i].dataset_size, b.episodes[i].dataset_size);
    EXPECT_EQ(a.episodes[i].steps, b.episodes[i].steps);
  }
  EXPECT_GT(a.episodes.back().dataset_size, 0u);
  EXPECT_EQ(a.model.w1, b.model.w1);
  EXPECT_EQ(a.model.w4, b.model.w4);
}

TEST(StateDict, PythonTorchLoadsItIntoAnEquivalentSequential) {
  if (!fs::exists("/usr/bin/python3") ||
      std::system("/usr/bin/python3 -c 'import torch' > /dev/null 2>&1") != 0) {
    GTEST_SKIP() << "no python3-torch";
  }
  ResidualMlp m;
  TrainerOptions o;
  o.epochs = 1;
  trainResidualMlp(synthetic(300, 3), o, true, m);
  const fs::path dir = fs::temp_directory_path() / ("ofnav_sd_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::vector<char> bytes = torchStateDict(m);
  std::ofstream(dir / "m.pt", std::ios::binary).write(bytes.data(), bytes.size());
  // The Python side loads the dict into nn.Sequential and evaluates one input; we compare.
  FeatureVector x;
  for (int i = 0; i < kFeatureCount; ++i) x(i) = 0.1f * static_cast<float>(i) - 0.7f;
  std::string values;
  for (int i = 0; i < kFeatureCount; ++i) values += (i ? "," : "") + std::to_string(x(i));
  std::ofstream(dir / "check.py")
      << "import torch, torch.nn as nn\n"
         "sd = torch.load('"
      << (dir / "m.pt").string()
      << "')\n"
         "mean, std = sd.pop('feature_mean'), sd.pop('feature_std')\n"
         "net = nn.Sequential(nn.Linear(15, 64), nn.ReLU(), nn.Linear(64, 64), nn.ReLU(),\n"
         "                    nn.Linear(64, 32), nn.ReLU(), nn.Linear(32, 2), nn.Tanh())\n"
         "net.load_state_dict(sd)\n"
         "x = (torch.tensor(["
      << values
      << "]) - mean) / std\n"
         "y = net(x)\n"
         "print('%.8f %.8f' % (y[0].item(), y[1].item()))\n";
  const std::string cmd = "/usr/bin/python3 '" + (dir / "check.py").string() + "' > '" +
                          (dir / "out.txt").string() + "' 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << std::ifstream(dir / "out.txt").rdbuf();
  double y0 = 0, y1 = 0;
  std::ifstream(dir / "out.txt") >> y0 >> y1;
  const Eigen::Vector2f e = m.forward(x);
  EXPECT_NEAR(y0, e(0), 1e-5);
  EXPECT_NEAR(y1, e(1), 1e-5);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ofnav::train
