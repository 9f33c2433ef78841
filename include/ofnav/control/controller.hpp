// The one local-controller interface (OFMPC, Neural-OFMPC and the peer baselines implement it).
//
// Non-virtual interface, as Drake's systems: compute() and reset() are the base's, so the step
// counts by status (stats()) are kept the same way for every controller; a controller
// implements doReset(), doCompute() and, when it counts something of its own, counters().
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "ofnav/control/reference_path.hpp"
#include "ofnav/map/distance_field.hpp"
#include "ofnav/world/dynamic_obstacles.hpp"
#include "ofnav/world/unicycle.hpp"

namespace ofnav {

/// What a controller sees at one control step.
struct ControlInput {
  Pose2 pose{};                              ///< robot pose [m, m, rad]
  UnicycleCommand previous{};                ///< the command applied at the previous step
  std::span<const ObstacleState> obstacles;  ///< perceived dynamic obstacles
  /// The control step since the episode began (its time is step * dt); a controller reset
  /// mid-episode (the recovery's new path) sees the count go on.
  int step = 0;
};

/// What a controller decided at one step, beside its command.
enum class ControlStatus : std::uint8_t {
  Ok,              ///< tracking the path
  Braking,         ///< a safety rule (stop override, shield, collision check) holds speed down
  NoValidCommand,  ///< no candidate passed the controller's checks: the command is a brake
  AtGoal,          ///< within the goal tolerance: the command brings the robot to rest
};
inline constexpr std::size_t kControlStatusCount = 4;
std::string_view toString(ControlStatus status);

/// One named quantity of a controller's step (d_min, alpha, admissible samples, ...).
struct Diagnostic {
  std::string_view name;
  double value = 0.0;
};

/// The result of one control step.
struct ControlResult {
  /// Respects the robot's velocity and acceleration limits (eq. 8).
  UnicycleCommand command{};
  ControlStatus status = ControlStatus::Ok;
  /// The controller's own quantities for this step, in a fixed order; a view into the
  /// controller, valid until its next compute() or reset(). Empty when it reports none.
  std::span<const Diagnostic> diagnostics{};
};

/// A count a controller keeps of its own ("shield_checks", ...); the name is a literal.
struct ControllerCounter {
  std::string_view name;
  std::size_t value = 0;
};

/// Counters since the last reset(): the steps of each status, and the controller's own.
struct ControllerStats {
  std::array<std::size_t, kControlStatusCount> steps{};  ///< indexed by ControlStatus
  std::vector<ControllerCounter> counters;

  std::size_t stepsWith(ControlStatus status) const {
    return steps[static_cast<std::size_t>(status)];
  }
  /// The counter of that name, 0 when the controller keeps none.
  std::size_t counter(std::string_view name) const;
  /// Adds another episode segment's counts (the recovery resets the controller mid-episode).
  ControllerStats& operator+=(const ControllerStats& other);
};

class Controller {
 public:
  virtual ~Controller() = default;
  virtual std::string_view name() const = 0;
  /// Starts tracking a new reference path (its last point is the goal). Resets internal state
  /// and the stats.
  void reset(const ReferencePath& path) {
    steps_ = {};
    doReset(path);
  }
  /// One control step. Not thread-safe: one controller per episode.
  ControlResult compute(const ControlInput& input) {
    const ControlResult result = doCompute(input);
    ++steps_[static_cast<std::size_t>(result.status)];
    return result;
  }
  /// Counters since the last reset().
  ControllerStats stats() const {
    ControllerStats s;
    s.steps = steps_;
    s.counters = counters();
    return s;
  }

 protected:
  virtual void doReset(const ReferencePath& path) = 0;
  virtual ControlResult doCompute(const ControlInput& input) = 0;
  /// The controller's own counters since the last reset(); none by default.
  virtual std::vector<ControllerCounter> counters() const { return {}; }

 private:
  std::array<std::size_t, kControlStatusCount> steps_{};
};

}  // namespace ofnav
