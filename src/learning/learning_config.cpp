#include "ofnav/learning/learning_config.hpp"

#include <stdexcept>

#include "ofnav/common/validation.hpp"
#include "ofnav/planning/planner_factory.hpp"

namespace ofnav {

void TrainerOptions::validate() const {
  validateTable(*this, "trainer");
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
