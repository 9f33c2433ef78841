// The one local-controller interface (OFMPC, Neural-OFMPC and the peer baselines implement it).
#pragma once

#include <cstddef>
#include <span>
#include <string_view>

#include "ofnav/control/reference_path.hpp"
#include "ofnav/map/distance_field.hpp"
#include "ofnav/sim/dynamic_obstacles.hpp"
#include "ofnav/sim/unicycle.hpp"

namespace ofnav {

/// What a controller sees at one control step.
struct ControlInput {
  Pose2 pose{};                              ///< robot pose [m, m, rad]
  UnicycleCommand previous{};                ///< the command applied at the previous step
  std::span<const ObstacleState> obstacles;  ///< perceived dynamic obstacles
};

/// Counters a controller may keep over an episode (zero for those that keep none).
struct ControllerStats {
  std::size_t shield_checks = 0;         ///< learned commands checked by a safety shield
  std::size_t shield_interventions = 0;  ///< of those, replaced by the fallback command
  std::size_t shield_evasions = 0;  ///< of those, failing d >= d_safe but accepted as evasive
};

class Controller {
 public:
  virtual ~Controller() = default;
  virtual std::string_view name() const = 0;
  /// Starts tracking a new reference path (its last point is the goal). Resets internal state.
  virtual void reset(const ReferencePath& path) = 0;
  /// The command for this step; it already respects the robot's velocity and acceleration
  /// limits. Not thread-safe: one controller per episode.
  virtual UnicycleCommand compute(const ControlInput& input) = 0;
  /// Counters since the last reset().
  virtual ControllerStats stats() const { return {}; }
};

}  // namespace ofnav
