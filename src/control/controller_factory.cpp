#include "ofnav/control/controller_factory.hpp"

#include <stdexcept>

namespace ofnav {

const std::vector<std::string>& controllerNames() {
  static const std::vector<std::string> names{"ofmpc", "neural-ofmpc", "dwa", "rpp",
                                              "mppi"};
  return names;
}

std::unique_ptr<Controller> makeController(std::string_view name, const ControllerContext& context,
                                           const ControllerSettings& settings) {
  if (name == "ofmpc") {
    return std::make_unique<Ofmpc>(context.field, context.limits, context.robot_radius_m,
                                   context.dt, settings.ofmpc);
  }
  if (name == "neural-ofmpc") {
    if (!settings.model) {
      throw std::invalid_argument("controller 'neural-ofmpc' needs a model file (--model FILE)");
    }
    return std::make_unique<NeuralOfmpc>(context.field, context.limits, context.robot_radius_m,
                                         context.dt, settings.ofmpc, settings.model,
                                         settings.neural);
  }
  if (name == "dwa") {
    return std::make_unique<Dwa>(context.field, context.limits, context.robot_radius_m,
                                 context.dt, settings.dwa);
  }
  if (name == "rpp") {
    return std::make_unique<RegulatedPurePursuit>(context.field, context.limits,
                                                  context.robot_radius_m, context.dt,
                                                  settings.rpp);
  }
  if (name == "mppi") {
    return std::make_unique<Mppi>(context.field, context.limits, context.robot_radius_m,
                                  context.dt, context.seed, settings.mppi);
  }
  std::string known;
  for (const auto& n : controllerNames()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown controller '" + std::string(name) + "' (known: " + known +
                              ")");
}

}  // namespace ofnav
