#include "ofnav/control/controller.hpp"

namespace ofnav {

std::string_view toString(ControlStatus status) {
  switch (status) {
    case ControlStatus::Ok:
      return "Ok";
    case ControlStatus::Braking:
      return "Braking";
    case ControlStatus::NoValidCommand:
      return "NoValidCommand";
    case ControlStatus::AtGoal:
      return "AtGoal";
  }
  return "?";
}

std::size_t ControllerStats::counter(std::string_view name) const {
  for (const ControllerCounter& c : counters) {
    if (c.name == name) return c.value;
  }
  return 0;
}

ControllerStats& ControllerStats::operator+=(const ControllerStats& other) {
  for (std::size_t i = 0; i < steps.size(); ++i) steps[i] += other.steps[i];
  for (const ControllerCounter& c : other.counters) {
    bool found = false;
    for (ControllerCounter& mine : counters) {
      if (mine.name == c.name) {
        mine.value += c.value;
        found = true;
      }
    }
    if (!found) counters.push_back(c);
  }
  return *this;
}

}  // namespace ofnav
