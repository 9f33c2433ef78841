#include "ofnav/world/sampling.hpp"

#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "ofnav/common/validation.hpp"

namespace ofnav {

void StartGoalSampling::validate() const {
  validateTable(*this, "start_goal");
}

StartGoalSampler::StartGoalSampler(const PlanningMap& map)
    : map_(map), components_(traversableComponents(map)) {}

std::optional<std::pair<Pose2, Vec2>> sampleStartGoal(const PlanningMap& map,
                                                      const StartGoalSampling& options, Rng& rng) {
  return StartGoalSampler(map).sample(options, rng);
}

std::optional<std::pair<Pose2, Vec2>> StartGoalSampler::sample(const StartGoalSampling& options,
                                                               Rng& rng) const {
  options.validate();
  const PlanningMap& map = map_;
  const OccupancyGrid& g = map.grid();
  const std::vector<std::int32_t>& labels = components_;
  auto drawCell = [&]() -> std::optional<std::size_t> {
    const auto i =
        static_cast<std::size_t>(rng.uniformInt(0, static_cast<std::int64_t>(g.cellCount()) - 1));
    if (labels[i] < 0) return std::nullopt;
    if (!map.distanceField().isClear(g.cellCenter(g.cellAt(i)), options.min_clearance_m)) {
      return std::nullopt;
    }
    return i;
  };
  for (int attempt = 0; attempt < options.max_attempts; ++attempt) {
    const auto a = drawCell();
    if (!a) continue;
    const auto b = drawCell();
    if (!b || labels[*a] != labels[*b]) continue;
    const Vec2 s = g.cellCenter(g.cellAt(*a));
    const Vec2 t = g.cellCenter(g.cellAt(*b));
    if ((t - s).norm() < options.min_distance_m) continue;
    return std::make_pair(Pose2{s.x(), s.y(), std::atan2(t.y() - s.y(), t.x() - s.x())}, t);
  }
  return std::nullopt;
}

std::optional<Vec2> sampleSpawnPoint(const PlanningMap& map, const SpawnRegion& region,
                                     double radius, const std::vector<Vec2>& avoid,
                                     double keep_out_m, Rng& rng, int max_attempts) {
  const OccupancyGrid& g = map.grid();
  Vec2 lo = region.min, hi = region.max;
  if (!(hi.x() >= lo.x() && hi.y() >= lo.y())) {  // empty: the map's bounding box
    const Vec2 corners[4] = {g.gridToWorld({0, 0}), g.gridToWorld({double(g.width()), 0}),
                             g.gridToWorld({0, double(g.height())}),
                             g.gridToWorld({double(g.width()), double(g.height())})};
    lo = hi = corners[0];
    for (const Vec2& c : corners) {
      lo = lo.cwiseMin(c);
      hi = hi.cwiseMax(c);
    }
  }
  for (int attempt = 0; attempt < max_attempts; ++attempt) {
    const Vec2 p(rng.uniform(lo.x(), hi.x()), rng.uniform(lo.y(), hi.y()));
    if (!map.distanceField().isClear(p, radius)) continue;
    bool ok = true;
    for (const Vec2& q : avoid) ok = ok && (p - q).norm() >= keep_out_m;
    if (ok) return p;
  }
  return std::nullopt;
}

void PerceptionNoise::validate() const {
  validateTable(*this, "perception");
}

ObstacleState PerceptionNoise::perceive(const ObstacleState& truth, Rng& rng) const {
  ObstacleState seen = truth;
  if (position_std_m > 0.0) seen.position += position_std_m * Vec2(rng.normal(), rng.normal());
  if (velocity_std_mps > 0.0) seen.velocity += velocity_std_mps * Vec2(rng.normal(), rng.normal());
  return seen;
}

}  // namespace ofnav
