#include "ofnav/learning/learning_config.hpp"

#include <stdexcept>

#include "ofnav/common/validation.hpp"
#include "ofnav/planning/planner_factory.hpp"

namespace ofnav {

void TrainerOptions::validate() const {
  requireInRange(epochs, 1, 100000, "trainer", "epochs");
  requireInRange(batch_size, 1, 1 << 20, "trainer", "batch_size");
  requireInRange(learning_rate, 1e-8, 10.0, "trainer", "learning_rate");
  requireInRange(validation_fraction, 0.0, 0.9, "trainer", "validation_fraction");
  requireInRange(huber_delta, 1e-6, 100.0, "trainer", "huber_delta");
}

void LearningConfig::validate() const {
  requireInRange(episodes, 1, 100000, "train", "episodes");
  requireInRange(max_steps, 1, 100000000, "train", "max_steps");
  expert.validate();
  weights.validate();
  trainer.validate();
  neural.validate();
  bool known = false;
  for (const auto& n : plannerNames()) known = known || n == planner;
  if (!known) throw std::invalid_argument("train.planner: unknown planner '" + planner + "'");
}

}  // namespace ofnav
