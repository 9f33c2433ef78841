#include "ofnav/learning/learning_config.hpp"

#include <stdexcept>

#include "ofnav/common/validation.hpp"
#include "ofnav/planning/planner_factory.hpp"

namespace ofnav {

void TrainerOptions::validate() const {
  validateTable(*this, "trainer");
}

void LearningConfig::validate() const {
  // The blocks' own checks first (they name "expert.", "weights.", ...).
  expert.validate();
  weights.validate();
  trainer.validate();
  neural.validate();
  validateTable(*this, "train");
  bool known = false;
  for (const auto& n : plannerNames()) known = known || n == planner;
  if (!known) throw std::invalid_argument("train.planner: unknown planner '" + planner + "'");
}

}  // namespace ofnav
