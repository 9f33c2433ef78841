// The one translation unit that includes libtorch.
#include <dlfcn.h>
#include <torch/torch.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>

#include "ofnav/common/validation.hpp"
#include "ofnav/random/rng.hpp"
#include "ofnav/train/kernels.hpp"
#include "ofnav/train/trainer.hpp"

namespace ofnav::train {

namespace {

struct NetImpl : torch::nn::Module {
  NetImpl()
      : l1(register_module("l1", torch::nn::Linear(ResidualMlp::kInputs, ResidualMlp::kHidden1))),
        l2(register_module("l2", torch::nn::Linear(ResidualMlp::kHidden1, ResidualMlp::kHidden2))),
        l3(register_module("l3", torch::nn::Linear(ResidualMlp::kHidden2, ResidualMlp::kHidden3))),
        l4(register_module("l4", torch::nn::Linear(ResidualMlp::kHidden3, ResidualMlp::kOutputs))) {
  }
  torch::Tensor forward(torch::Tensor x) {
    x = torch::relu(l1->forward(x));
    x = torch::relu(l2->forward(x));
    x = torch::relu(l3->forward(x));
    return torch::tanh(l4->forward(x));
  }
  torch::nn::Linear l1, l2, l3, l4;
};
TORCH_MODULE(Net);

template <class M>
torch::Tensor toTensor(const M& m) {
  torch::Tensor t = torch::empty({m.rows(), m.cols()}, torch::kFloat32);
  auto a = t.accessor<float, 2>();
  for (int r = 0; r < m.rows(); ++r) {
    for (int c = 0; c < m.cols(); ++c) a[r][c] = m(r, c);
  }
  return t;
}

template <class M>
void fromTensor(const torch::Tensor& t, M& m) {
  const torch::Tensor c = t.detach().contiguous().to(torch::kFloat32);
  const torch::Tensor t2 = c.dim() == 1 ? c.unsqueeze(1) : c;
  auto a = t2.accessor<float, 2>();
  for (int r = 0; r < m.rows(); ++r) {
    for (int col = 0; col < m.cols(); ++col) m(r, col) = a[r][col];
  }
}

void copyIn(const ResidualMlp& m, Net& net) {
  torch::NoGradGuard guard;
  net->l1->weight.copy_(toTensor(m.w1));
  net->l1->bias.copy_(toTensor(m.b1).squeeze(1));
  net->l2->weight.copy_(toTensor(m.w2));
  net->l2->bias.copy_(toTensor(m.b2).squeeze(1));
  net->l3->weight.copy_(toTensor(m.w3));
  net->l3->bias.copy_(toTensor(m.b3).squeeze(1));
  net->l4->weight.copy_(toTensor(m.w4));
  net->l4->bias.copy_(toTensor(m.b4).squeeze(1));
}

void copyOut(Net& net, ResidualMlp& m) {
  fromTensor(net->l1->weight, m.w1);
  fromTensor(net->l1->bias, m.b1);
  fromTensor(net->l2->weight, m.w2);
  fromTensor(net->l2->bias, m.b2);
  fromTensor(net->l3->weight, m.w3);
  fromTensor(net->l3->bias, m.b3);
  fromTensor(net->l4->weight, m.w4);
  fromTensor(net->l4->bias, m.b4);
}

/// Standardised inputs, targets and weights of the samples `idx` as tensors.
struct Batch {
  torch::Tensor x, y, w;
};

Batch gather(const std::vector<TrainingSample>& data, const std::vector<std::size_t>& idx,
             std::size_t begin, std::size_t end, const ResidualMlp& m) {
  const auto n = static_cast<std::int64_t>(end - begin);
  Batch b{torch::empty({n, kFeatureCount}), torch::empty({n, 2}), torch::empty({n})};
  auto x = b.x.accessor<float, 2>();
  auto y = b.y.accessor<float, 2>();
  auto w = b.w.accessor<float, 1>();
  for (std::int64_t i = 0; i < n; ++i) {
    const TrainingSample& s = data[idx[begin + static_cast<std::size_t>(i)]];
    const FeatureVector z = (s.features - m.feature_mean).cwiseQuotient(m.feature_std);
    for (int f = 0; f < kFeatureCount; ++f) x[i][f] = z(f);
    y[i][0] = s.target(0);
    y[i][1] = s.target(1);
    w[i] = s.weight;
  }
  return b;
}

/// Eq. (17): sum_k w_k Huber(y_k - f(x_k)) / sum_k w_k, the Huber terms summed over both outputs.
torch::Tensor huberLoss(const torch::Tensor& out, const Batch& b, double delta) {
  const torch::Tensor per =
      torch::nn::functional::huber_loss(
          out, b.y,
          torch::nn::functional::HuberLossFuncOptions().reduction(torch::kNone).delta(delta))
          .sum(1);
  return (per * b.w).sum() / b.w.sum().clamp_min(1e-12);
}

double evaluateLoss(Net& net, const std::vector<TrainingSample>& data,
                    const std::vector<std::size_t>& idx, std::size_t begin, std::size_t end,
                    const ResidualMlp& m, double delta) {
  if (end <= begin) return std::numeric_limits<double>::quiet_NaN();
  torch::NoGradGuard guard;
  const Batch b = gather(data, idx, begin, end, m);
  return huberLoss(net->forward(b.x), b, delta).item<double>();
}

}  // namespace

std::vector<EpochLoss> trainResidualMlp(const std::vector<TrainingSample>& data,
                                        const TrainerOptions& o, bool initialise,
                                        ResidualMlp& model) {
  o.validate();
  if (data.size() < 2) throw std::invalid_argument("trainer: need at least 2 samples");
  torch::set_num_threads(1);  // a tiny network: threads cost more than they give, and 1 is
                              // what makes training reproducible
  torch::manual_seed(o.seed);

  // The split: a seeded shuffle, the first 80 % train, the rest validation.
  std::vector<std::size_t> idx(data.size());
  std::iota(idx.begin(), idx.end(), std::size_t{0});
  Rng rng(o.seed);
  for (std::size_t i = idx.size() - 1; i > 0; --i) {
    std::swap(idx[i],
              idx[static_cast<std::size_t>(rng.uniformInt(0, static_cast<std::int64_t>(i)))]);
  }
  const std::size_t n_val = std::min(
      idx.size() - 1, static_cast<std::size_t>(std::floor(o.validation_fraction * idx.size())));
  const std::size_t n_train = idx.size() - n_val;

  Net net;
  if (initialise) {
    copyOut(net, model);  // libtorch's default init under the seed
    // Standardisation from the training split.
    Eigen::Matrix<double, kFeatureCount, 1> sum = Eigen::Matrix<double, kFeatureCount, 1>::Zero();
    Eigen::Matrix<double, kFeatureCount, 1> sq = sum;
    for (std::size_t i = 0; i < n_train; ++i) {
      const auto f = data[idx[i]].features.cast<double>();
      sum += f;
      sq += f.cwiseProduct(f);
    }
    const auto mean = sum / static_cast<double>(n_train);
    for (int f = 0; f < kFeatureCount; ++f) {
      const double var = std::max(0.0, sq(f) / static_cast<double>(n_train) - mean(f) * mean(f));
      const double sd = std::sqrt(var);
      model.feature_mean(f) = static_cast<float>(sd >= 1e-3 ? mean(f) : 0.0);
      model.feature_std(f) = static_cast<float>(sd >= 1e-3 ? sd : 1.0);
    }
  } else {
    copyIn(model, net);
  }
  torch::optim::Adam adam(net->parameters(), torch::optim::AdamOptions(o.learning_rate));

  std::vector<EpochLoss> losses;
  std::vector<std::size_t> order(idx.begin(), idx.begin() + static_cast<std::ptrdiff_t>(n_train));
  for (int epoch = 0; epoch < o.epochs; ++epoch) {
    for (std::size_t i = order.size() - 1; i > 0; --i) {
      std::swap(order[i],
                order[static_cast<std::size_t>(rng.uniformInt(0, static_cast<std::int64_t>(i)))]);
    }
    net->train();
    for (std::size_t b = 0; b < order.size(); b += static_cast<std::size_t>(o.batch_size)) {
      const std::size_t e = std::min(order.size(), b + static_cast<std::size_t>(o.batch_size));
      const Batch batch = gather(data, order, b, e, model);
      adam.zero_grad();
      const torch::Tensor loss = huberLoss(net->forward(batch.x), batch, o.huber_delta);
      loss.backward();
      adam.step();
    }
    net->eval();
    EpochLoss l;
    l.train = evaluateLoss(net, data, idx, 0, n_train, model, o.huber_delta);
    l.validation = evaluateLoss(net, data, idx, n_train, idx.size(), model, o.huber_delta);
    losses.push_back(l);
  }
  copyOut(net, model);
  model.training_seed = o.seed;
  return losses;
}

double weightedHuberLoss(const std::vector<TrainingSample>& data, const ResidualMlp& model,
                         double huber_delta) {
  Net net;
  copyIn(model, net);
  std::vector<std::size_t> idx(data.size());
  std::iota(idx.begin(), idx.end(), std::size_t{0});
  return evaluateLoss(net, data, idx, 0, idx.size(), model, huber_delta);
}

Eigen::Vector2f torchForward(const ResidualMlp& model, const FeatureVector& features) {
  torch::NoGradGuard guard;
  Net net;
  copyIn(model, net);
  const FeatureVector z = (features - model.feature_mean).cwiseQuotient(model.feature_std);
  torch::Tensor x = torch::empty({1, kFeatureCount});
  for (int f = 0; f < kFeatureCount; ++f) x[0][f] = z(f);
  const torch::Tensor out = net->forward(x);
  return {out[0][0].item<float>(), out[0][1].item<float>()};
}

std::vector<char> torchStateDict(const ResidualMlp& m) {
  c10::Dict<std::string, torch::Tensor> dict;
  dict.insert("0.weight", toTensor(m.w1));
  dict.insert("0.bias", toTensor(m.b1).squeeze(1));
  dict.insert("2.weight", toTensor(m.w2));
  dict.insert("2.bias", toTensor(m.b2).squeeze(1));
  dict.insert("4.weight", toTensor(m.w3));
  dict.insert("4.bias", toTensor(m.b3).squeeze(1));
  dict.insert("6.weight", toTensor(m.w4));
  dict.insert("6.bias", toTensor(m.b4).squeeze(1));
  dict.insert("feature_mean", toTensor(m.feature_mean).squeeze(1));
  dict.insert("feature_std", toTensor(m.feature_std).squeeze(1));
  return torch::pickle_save(c10::IValue(dict));
}

std::string kernelReport() {
  // ATen says which kernels it dispatches to in its build summary.
  std::string aten = "unknown";
  const std::string config = at::show_config();
  const std::string key = "CPU capability usage: ";
  if (const auto p = config.find(key); p != std::string::npos) {
    aten = config.substr(p + key.size(), config.find('\n', p) - p - key.size());
  }
  // OpenBLAS is libtorch's dependency, not ours: asked through the dynamic linker.
  std::string blas = "not loaded";
  using Text = char* (*)();
  if (const auto corename = reinterpret_cast<Text>(dlsym(RTLD_DEFAULT, "openblas_get_corename"))) {
    blas = corename();
    if (const auto cfg = reinterpret_cast<Text>(dlsym(RTLD_DEFAULT, "openblas_get_config"))) {
      std::istringstream words(cfg());
      std::string w;
      while (words >> w) {
        if (w != "OpenBLAS" && !w.empty() && std::isdigit(static_cast<unsigned char>(w[0]))) {
          blas += " (" + w + ")";
          break;
        }
      }
    }
  }
  std::string cpu = "unknown", flags;
  std::ifstream info("/proc/cpuinfo");
  for (std::string line; std::getline(info, line);) {
    if (cpu == "unknown" && line.rfind("model name", 0) == 0) {
      cpu = line.substr(line.find(':') + 2);
    } else if (flags.empty() && line.rfind("flags", 0) == 0) {
      std::istringstream words(line.substr(line.find(':') + 1));
      for (std::string w; words >> w;) {
        if (w == "avx2" || w == "fma" || w == "avx512f") flags += (flags.empty() ? "" : " ") + w;
      }
      if (flags.empty()) flags = "no avx2, fma or avx512f";
    }
  }
  return "ATen " + aten + ", OpenBLAS " + blas + ", libtorch " + TORCH_VERSION + "; CPU: " + cpu +
         " (" + flags + ")";
}

}  // namespace ofnav::train
