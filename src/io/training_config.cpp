#include "ofnav/io/training_config.hpp"

#include <stdexcept>

#include "file_text.hpp"
#include "yaml_reader.hpp"

namespace ofnav::io {

namespace {

using detail::describe;
using Reader = detail::YamlReader;

void readExpert(const Reader& r, const YAML::Node& n, ExpertParams& e) {
  const std::string p = "expert";
  r.checkKeys(n, p,
              {"alphas", "omega_candidates", "horizon_steps", "dwell_steps", "screening",
               "contact_margin_m", "lateral_scale_m", "w_tracking", "w_clearance", "w_smoothness",
               "w_progress"});
  if (n.IsDefined() && n["alphas"].IsDefined()) {
    const YAML::Node a = n["alphas"];
    if (!a.IsSequence() || a.size() == 0) {
      r.fail("expert.alphas", a,
             "expected a non-empty list of numbers in [0, 2], got " + describe(a));
    }
    e.alphas.clear();
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::string q = "expert.alphas[" + std::to_string(i) + "]";
      const double v = r.number(a[i], q);
      if (v < 0.0 || v > 2.0) r.fail(q, a[i], describe(a[i]) + " is outside [0, 2]");
      e.alphas.push_back(v);
    }
  }
  r.record("expert.alphas", detail::numberSequence(e.alphas));
  e.omega_candidates =
      static_cast<int>(r.integer(n, p, "omega_candidates", e.omega_candidates, 1, 1001));
  e.horizon_steps = static_cast<int>(r.integer(n, p, "horizon_steps", e.horizon_steps, 1, 200));
  e.dwell_steps = static_cast<int>(r.integer(n, p, "dwell_steps", e.dwell_steps, 0, 1000));
  e.screening = r.choice(n, p, "screening", "contact", {"contact", "dsafe"}) == "dsafe"
                    ? ExpertScreening::DSafe
                    : ExpertScreening::Contact;
  e.contact_margin_m = r.number(n, p, "contact_margin_m", e.contact_margin_m, 0, 10);
  e.lateral_scale_m = r.number(n, p, "lateral_scale_m", e.lateral_scale_m, 1e-3, 100);
  e.w_tracking = r.number(n, p, "w_tracking", e.w_tracking, 0, 1e6);
  e.w_clearance = r.number(n, p, "w_clearance", e.w_clearance, 0, 1e6);
  e.w_smoothness = r.number(n, p, "w_smoothness", e.w_smoothness, 0, 1e6);
  e.w_progress = r.number(n, p, "w_progress", e.w_progress, 0, 1e6);
}

}  // namespace

namespace {

TrainingConfigFile loadConfig(const std::filesystem::path& file, detail::ResolvedConfig* resolved) {
  // `base:` (yaml_layers.hpp): the file may build on another and give only what differs.
  const detail::LayeredYaml layers = detail::loadLayeredYaml(file, "training config");
  YAML::Node doc = layers.doc;  // non-const: a missing key reads as undefined, not invalid
  if (!doc.IsMap()) {
    throw FormatError(file, "", "expected a map of training keys, got " + describe(doc));
  }
  Reader r(layers);
  r.recordInto(resolved);
  r.checkKeys(doc, "",
              {"episodes", "max_steps", "seed", "planner", "scenarios", "expert", "weights",
               "trainer", "neural"});
  TrainingConfigFile out;
  LearningConfig& c = out.config;
  c.episodes = static_cast<int>(r.integer(doc, "", "episodes", c.episodes, 1, 100000));
  c.max_steps = static_cast<int>(r.integer(doc, "", "max_steps", c.max_steps, 1, 100000000));
  c.seed = r.seed(doc, "", "seed", c.seed);
  c.planner = r.choice(doc, "", "planner", c.planner, {"astar", "sdm-astar", "improved-astar"});
  const YAML::Node sc = doc["scenarios"];
  if (!sc.IsDefined() || !sc.IsSequence() || sc.size() == 0) {
    r.fail("scenarios", sc.IsDefined() ? sc : doc,
           "expected a non-empty list of training scenario files");
  }
  for (std::size_t i = 0; i < sc.size(); ++i) {
    const std::string q = "scenarios[" + std::to_string(i) + "]";
    if (!sc[i].IsScalar() || sc[i].Scalar().empty()) {
      r.fail(q, sc[i], "expected a file name, got " + describe(sc[i]));
    }
    const std::filesystem::path f = sc[i].Scalar();
    out.scenarios.push_back(f.is_absolute() ? f : r.fileOf(sc[i]).parent_path() / f);
    r.record(
        q, YAML::Node(std::filesystem::absolute(out.scenarios.back()).lexically_normal().string()));
  }
  readExpert(r, doc["expert"], c.expert);
  detail::readParams(r, doc["weights"], "weights", c.weights);
  const YAML::Node t = doc["trainer"];
  r.checkKeys(t, "trainer",
              {"epochs", "batch_size", "learning_rate", "validation_fraction", "huber_delta"});
  {
    TrainerOptions& o = c.trainer;
    o.epochs = static_cast<int>(r.integer(t, "trainer", "epochs", o.epochs, 1, 100000));
    o.batch_size =
        static_cast<int>(r.integer(t, "trainer", "batch_size", o.batch_size, 1, 1 << 20));
    o.learning_rate = r.number(t, "trainer", "learning_rate", o.learning_rate, 1e-8, 10);
    o.validation_fraction =
        r.number(t, "trainer", "validation_fraction", o.validation_fraction, 0, 0.9);
    o.huber_delta = r.number(t, "trainer", "huber_delta", o.huber_delta, 1e-6, 100);
  }
  // The controller's own table, as a scenario's controller.neural-ofmpc block.
  detail::readParams(r, doc["neural"], "neural", c.neural);
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    throw FormatError(file, "", e.what());
  }
  return out;
}

}  // namespace

TrainingConfigFile loadTrainingConfig(const std::filesystem::path& file) {
  return loadConfig(file, nullptr);
}

std::string resolvedTrainingConfigYaml(
    const std::filesystem::path& file,
    const std::vector<std::pair<std::string, std::string>>& overrides) {
  detail::ResolvedConfig resolved;
  loadConfig(file, &resolved);
  for (const auto& [key, value] : overrides) resolved.set(key, YAML::Node(value));
  return resolved.yaml();
}

}  // namespace ofnav::io
