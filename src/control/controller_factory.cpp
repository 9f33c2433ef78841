#include "ofnav/control/controller_factory.hpp"

#include <stdexcept>
#include <utility>

#include "ofnav/common/registry.hpp"

namespace ofnav {

namespace {

/// Function-local static, so registration from any thread finds it constructed.
NamedRegistry<ControllerBuilder>& registry() {
  using Ctx = const ControllerContext&;
  using Set = const ControllerSettings&;
  static NamedRegistry<ControllerBuilder> r(
      "controller", "registerController",
      {{"ofmpc",
        [](Ctx c, Set s) -> std::unique_ptr<Controller> {
          return std::make_unique<Ofmpc>(c.field, c.limits, c.robot_radius_m, c.dt, s.ofmpc);
        }},
       {"neural-ofmpc",
        [](Ctx c, Set s) -> std::unique_ptr<Controller> {
          if (!s.model) {
            throw std::invalid_argument(
                "controller 'neural-ofmpc' needs a model file (--model FILE)");
          }
          return std::make_unique<NeuralOfmpc>(c.field, c.limits, c.robot_radius_m, c.dt, s.ofmpc,
                                               s.model, s.neural);
        }},
       {"dwa",
        [](Ctx c, Set s) -> std::unique_ptr<Controller> {
          return std::make_unique<Dwa>(c.field, c.limits, c.robot_radius_m, c.dt, s.dwa);
        }},
       {"rpp",
        [](Ctx c, Set s) -> std::unique_ptr<Controller> {
          return std::make_unique<RegulatedPurePursuit>(c.field, c.limits, c.robot_radius_m, c.dt,
                                                        s.rpp);
        }},
       {"mppi",
        [](Ctx c, Set s) -> std::unique_ptr<Controller> {
          return std::make_unique<Mppi>(c.field, c.limits, c.robot_radius_m, c.dt, c.seed, s.mppi);
        }},
       {"ofnav-mpc",
        [](Ctx c, Set s) -> std::unique_ptr<Controller> {
          return std::make_unique<OfnavMpc>(c.field, c.limits, c.robot_radius_m, c.dt, s.rpp,
                                            s.ofnav_mpc);
        }},
       {"oracle", [](Ctx c, Set s) -> std::unique_ptr<Controller> {
          if (!c.obstacle_future) {
            throw std::invalid_argument(
                "controller 'oracle' needs the obstacles' true future: it runs only in the "
                "evaluation harness (ofnav run, eval, compare), on traffic that does not react "
                "to the robot");
          }
          return std::make_unique<Oracle>(c.field, c.limits, c.robot_radius_m, c.dt,
                                          c.goal_tolerance_m, c.obstacle_future(), s.oracle);
        }}});
  return r;
}

}  // namespace

std::vector<std::string> controllerNames() {
  return registry().names();
}

void registerController(std::string name, ControllerBuilder builder) {
  registry().add(std::move(name), std::move(builder));
}

std::unique_ptr<Controller> makeController(std::string_view name, const ControllerContext& context,
                                           const ControllerSettings& settings) {
  return registry().find(name)(context, settings);
}

}  // namespace ofnav
