// Per-step cost of the local controllers (docs/benchmarks.md): OFMPC with 1, 10 and 50
// obstacles around the robot on a 512 x 512 map.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "ofnav/control/ofmpc.hpp"
#include "ofnav/map/map_generators.hpp"
#include "ofnav/random/rng.hpp"

namespace {

void BM_OfmpcStep(benchmark::State& state) {
  const int n_obstacles = static_cast<int>(state.range(0));
  ofnav::MapGeneratorOptions o;
  o.kind = ofnav::MapKind::Random;
  o.width_m = o.height_m = 512 * 0.2;
  o.density = 0.1;
  o.seed = 7;
  const ofnav::OccupancyGrid grid = ofnav::generateMap(o);
  const ofnav::DistanceField field(grid);
  // A straight reference through the middle, with the robot on it.
  const ofnav::ReferencePath path({{10.0, 50.0}, {90.0, 50.0}});
  ofnav::Ofmpc ctl(field, ofnav::UnicycleLimits{}, 0.12, 0.05);
  ctl.reset(path);
  // Obstacles scattered within 4 m of the robot, moving at 0.2-0.5 m/s (paper §VIII).
  ofnav::Rng rng(42);
  std::vector<ofnav::ObstacleState> obstacles;
  for (int i = 0; i < n_obstacles; ++i) {
    const double speed = rng.uniform(0.2, 0.5), heading = rng.uniform(-3.14159, 3.14159);
    obstacles.push_back({{30.0 + rng.uniform(-4.0, 4.0), 50.0 + rng.uniform(-4.0, 4.0)},
                         {speed * std::cos(heading), speed * std::sin(heading)},
                         0.25,
                         true});
  }
  const ofnav::ControlInput input{{30.0, 50.0, 0.0}, {0.6, 0.0}, obstacles};
  for (auto _ : state) {
    auto u = ctl.compute(input);
    benchmark::DoNotOptimize(u);
  }
  state.counters["obstacles"] = n_obstacles;
}

}  // namespace

BENCHMARK(BM_OfmpcStep)
    ->Name("control/ofmpc-step")
    ->Arg(1)
    ->Arg(10)
    ->Arg(50)
    ->Unit(benchmark::kMicrosecond);
