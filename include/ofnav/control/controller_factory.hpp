// Builds local controllers by the names the CLI and the evaluation configurations use
// ("PLANNER+CONTROLLER", e.g. improved-astar+ofmpc), like the planner factory: the built-in
// controllers are core's own, and a program adds its own with registerController().
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "ofnav/control/dwa.hpp"
#include "ofnav/control/mppi.hpp"
#include "ofnav/control/neural_ofmpc.hpp"
#include "ofnav/control/ofmpc.hpp"
#include "ofnav/control/ofnav_mpc.hpp"
#include "ofnav/control/oracle.hpp"
#include "ofnav/control/regulated_pure_pursuit.hpp"

namespace ofnav {

/// Parameters of every built-in controller, each with its documented default.
struct ControllerSettings {
  OfmpcParams ofmpc{};
  NeuralOfmpcParams neural{};
  DwaParams dwa{};
  RegulatedPurePursuitParams rpp{};
  MppiParams mppi{};
  OracleParams oracle{};       ///< the evaluation-only clairvoyant controller
  OfnavMpcParams ofnav_mpc{};  ///< ofnav's own controller's escape layer
  /// The residual network of "neural-ofmpc" (io::loadResidualModel); required for it.
  std::shared_ptr<const ResidualMlp> model;

  /// A scenario's `controller` block: one table per controller, under its factory name.
  template <class V>
  void describe(V& v) {
    v.group({"ofmpc", "", 0, 0, "OFMPC (paper §V)"}, ofmpc);
    v.group({"neural-ofmpc", "", 0, 0, "Neural-OFMPC (paper §VI)"}, neural);
    v.group({"dwa", "", 0, 0, "the dynamic window approach"}, dwa);
    v.group({"rpp", "", 0, 0, "regulated pure pursuit"}, rpp);
    v.group({"mppi", "", 0, 0, "model predictive path integral control"}, mppi);
    v.group({"ofnav-mpc", "", 0, 0, "ofnav's controller: RPP with escapes"}, ofnav_mpc);
    v.group({"oracle", "", 0, 0, "the clairvoyant ceiling (evaluation only)"}, oracle);
  }
};

/// Everything about the robot and the loop a controller is built for.
struct ControllerContext {
  const DistanceField& field;  ///< must outlive the controller
  UnicycleLimits limits{};
  double robot_radius_m = 0.12;
  double dt = 0.05;
  /// Seeds a sampling controller's noise (mppi); the harness derives it from the run seed.
  std::uint64_t seed = 0;
  /// The episode's goal tolerance [m] (the oracle ends its search branches there).
  double goal_tolerance_m = 0.2;
  /// The true future of the episode's obstacles, for the evaluation-only `oracle`
  /// (world/obstacle_future.hpp). Empty when the caller has none to give; it throws when the
  /// obstacles' future depends on the robot. Called only by controllers that need it.
  std::function<std::unique_ptr<ObstacleFuture>()> obstacle_future;
};

/// The built-in names, "ofmpc", "neural-ofmpc", "dwa" (Fox et al. 1997), "rpp" (Regulated
/// Pure Pursuit, Nav2), "mppi" (Williams et al. 2017, configured as Nav2's MPPI controller),
/// "ofnav-mpc" (ofnav's own: RPP with escapes, control/ofnav_mpc.hpp), "oracle"
/// (clairvoyant, evaluation only: ControllerContext::obstacle_future), then the
/// registered ones in registration order. A copy: safe while another thread
/// registers.
std::vector<std::string> controllerNames();

/// Throws std::invalid_argument for an unknown name (listing the known ones) or bad settings.
std::unique_ptr<Controller> makeController(std::string_view name, const ControllerContext& context,
                                           const ControllerSettings& settings = {});

/// Builds one controller; must return one whose name() is the name it was registered under.
using ControllerBuilder =
    std::function<std::unique_ptr<Controller>(const ControllerContext&, const ControllerSettings&)>;

/// Adds a controller to the factory (thread-safe). Throws std::invalid_argument when the name
/// is empty, "all", contains '+' or ',', is already known, or the builder is empty. Make your
/// own registration idempotent (std::call_once).
void registerController(std::string name, ControllerBuilder builder);

}  // namespace ofnav
