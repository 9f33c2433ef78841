// Seeded sampling of episode set-ups: start/goal pairs in free space and obstacle spawn points,
// plus the optional perception noise. Every function takes its Rng explicitly.
#pragma once

#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "ofnav/planning/planning_map.hpp"
#include "ofnav/random/rng.hpp"
#include "ofnav/world/dynamic_obstacles.hpp"

namespace ofnav {

struct StartGoalSampling {
  double min_clearance_m = 0.5;  ///< both points at least this far from static obstacles [m]
  double min_distance_m = 15.0;  ///< straight-line start-goal distance [m] (routes >= 15 m)
  int max_attempts = 10000;

  /// The table of a scenario's `start_goal` block in `mode: sampled`.
  template <class V>
  void describe(V& v) {
    v.number({"min_clearance_m", "m", 0.0, 100.0,
              "start and goal at least this far from static obstacles"},
             min_clearance_m);
    v.number({"min_distance_m", "m", 0.0, 1e5, "straight-line start-goal distance at least"},
             min_distance_m);
    v.integer({"max_attempts", "", 1, 1e8, "draws before the episode counts as not drawn"},
              max_attempts);
  }
  /// Throws std::invalid_argument naming the field, the value and the allowed range.
  void validate() const;
};

/// Draws start/goal pairs on one map. The connected regions of the planner's traversable cells
/// are labelled once, here (O(cells)); each draw is then O(attempts).
class StartGoalSampler {
 public:
  /// `map` must outlive the sampler.
  explicit StartGoalSampler(const PlanningMap& map);
  /// A start pose (facing the goal) and a goal, uniformly among the map's cells whose centres
  /// satisfy the clearance, at least min_distance_m apart and in the same connected region (so
  /// a path exists). nullopt when max_attempts draws find none.
  std::optional<std::pair<Pose2, Vec2>> sample(const StartGoalSampling& options, Rng& rng) const;

 private:
  const PlanningMap& map_;
  std::vector<std::int32_t> components_;  ///< traversableComponents(map_)
};

/// StartGoalSampler(map).sample(options, rng): for one draw. Drawing many on the same map, keep
/// a StartGoalSampler, which labels the map once.
std::optional<std::pair<Pose2, Vec2>> sampleStartGoal(const PlanningMap& map,
                                                      const StartGoalSampling& options, Rng& rng);

/// Axis-aligned spawn region [m]; an empty region (max < min) means the whole map.
struct SpawnRegion {
  Vec2 min{0.0, 0.0};
  Vec2 max{-1.0, -1.0};
};

/// A point for an obstacle disc of `radius` in the region, clear of static obstacles and at
/// least `keep_out_m` from every point in `avoid` (e.g. the robot's start and goal, and the
/// obstacles already placed). nullopt after max_attempts draws.
std::optional<Vec2> sampleSpawnPoint(const PlanningMap& map, const SpawnRegion& region,
                                     double radius, const std::vector<Vec2>& avoid,
                                     double keep_out_m, Rng& rng, int max_attempts = 10000);

/// Gaussian perception noise on obstacle positions and velocities (0 = perfect perception, as
/// in the paper).
struct PerceptionNoise {
  double position_std_m = 0.0;
  double velocity_std_mps = 0.0;

  /// The table of a scenario's `perception` block.
  template <class V>
  void describe(V& v) {
    v.number({"position_std_m", "m", 0.0, 100.0, "std of the noise on obstacle positions"},
             position_std_m);
    v.number({"velocity_std_mps", "m/s", 0.0, 100.0, "std of the noise on obstacle velocities"},
             velocity_std_mps);
  }
  /// Throws std::invalid_argument naming the field, the value and the allowed range.
  void validate() const;
  bool enabled() const { return position_std_m > 0.0 || velocity_std_mps > 0.0; }
  /// A noisy copy of what the world holds; each component gets independent N(0, std^2) noise.
  ObstacleState perceive(const ObstacleState& truth, Rng& rng) const;
};

}  // namespace ofnav
