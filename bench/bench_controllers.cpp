// Per-step cost of the local controllers (docs/experiments/benchmarks.md): OFMPC, Neural-OFMPC,
// ofnav-mpc and the peer baselines RPP, DWA and MPPI with 1, 10 and 50 obstacles around the
// robot on a 512 x 512 map (ofnav-mpc also with 16, as in S3).
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "ofnav/control/controller_factory.hpp"
#include "ofnav/map/map_generators.hpp"
#include "ofnav/random/rng.hpp"

namespace {

/// The benchmark scene: a 512 x 512 map at 10 % clutter with a free 2 m band along a straight
/// reference through the middle, the robot on it, and n obstacles scattered within 4 m, moving
/// at 0.2-0.5 m/s.
struct Scene {
  explicit Scene(int n_obstacles) {
    ofnav::Rng rng(42);
    for (int i = 0; i < n_obstacles; ++i) {
      const double speed = rng.uniform(0.2, 0.5), heading = rng.uniform(-3.14159, 3.14159);
      obstacles.push_back({{30.0 + rng.uniform(-4.0, 4.0), 50.0 + rng.uniform(-4.0, 4.0)},
                           {speed * std::cos(heading), speed * std::sin(heading)},
                           0.25,
                           true});
    }
  }
  static ofnav::OccupancyGrid makeGrid() {
    ofnav::MapGeneratorOptions o;
    o.kind = ofnav::MapKind::Random;
    o.width_m = o.height_m = 512 * 0.2;
    o.density = 0.1;
    o.seed = 7;
    ofnav::OccupancyGrid g = ofnav::generateMap(o);
    // A free 2 m band along the reference (y in [49, 51)): the robot starts on free ground and
    // the controllers do their normal work (until 2026-12-13 the robot sat inside a block, so
    // every controller took its blocked/collision branch).
    for (int r = 245; r < 255; ++r) {
      for (int c = 0; c < g.width(); ++c) g.set({c, r}, ofnav::CellState::Free);
    }
    return g;
  }
  ofnav::OccupancyGrid grid = makeGrid();
  ofnav::DistanceField field{grid};
  ofnav::ReferencePath path{{{10.0, 50.0}, {90.0, 50.0}}};
  std::vector<ofnav::ObstacleState> obstacles;
  ofnav::ControlInput input() const { return {{30.0, 50.0, 0.0}, {0.6, 0.0}, obstacles}; }
};

// The timed loop every benchmark below shares: one compute() per iteration on the scene.
void timeSteps(benchmark::State& state, ofnav::Controller& ctl, const Scene& scene) {
  ctl.reset(scene.path);
  const ofnav::ControlInput input = scene.input();
  for (auto _ : state) {
    auto u = ctl.compute(input).command;
    benchmark::DoNotOptimize(u);
  }
  state.counters["obstacles"] = static_cast<double>(scene.obstacles.size());
}

// One step of a controller built by the factory with its default parameters: OFMPC and the
// peers (docs/baselines.md) on the same scene.
void BM_ControllerStep(benchmark::State& state, const char* name) {
  const int n_obstacles = static_cast<int>(state.range(0));
  const Scene scene(n_obstacles);
  const ofnav::ControllerContext context{scene.field, ofnav::UnicycleLimits{}, 0.12, 0.05, 1};
  auto ctl = ofnav::makeController(name, context);
  timeSteps(state, *ctl, scene);
}

// OFMPC + features + the 15-64-64-32-2 forward pass + the shield. The network's weights do not
// change its cost; random weights make the residual non-trivial so the shield runs its checks.
void BM_NeuralOfmpcStep(benchmark::State& state) {
  const int n_obstacles = static_cast<int>(state.range(0));
  const Scene scene(n_obstacles);
  auto model = std::make_shared<ofnav::ResidualMlp>();
  ofnav::Rng rng(3);
  const auto fill = [&](auto& m) {
    for (int r = 0; r < m.rows(); ++r) {
      for (int c = 0; c < m.cols(); ++c) m(r, c) = static_cast<float>(rng.uniform(-0.3, 0.3));
    }
  };
  fill(model->w1), fill(model->w2), fill(model->w3), fill(model->w4);
  ofnav::NeuralOfmpc ctl(scene.field, ofnav::UnicycleLimits{}, 0.12, 0.05, ofnav::OfmpcParams{},
                         model);
  timeSteps(state, ctl, scene);
}

}  // namespace

BENCHMARK_CAPTURE(BM_ControllerStep, rpp, "rpp")
    ->Name("control/rpp-step")
    ->Arg(1)
    ->Arg(10)
    ->Arg(50)
    ->Unit(benchmark::kMicrosecond);

BENCHMARK_CAPTURE(BM_ControllerStep, dwa, "dwa")
    ->Name("control/dwa-step")
    ->Arg(1)
    ->Arg(10)
    ->Arg(50)
    ->Unit(benchmark::kMicrosecond);

BENCHMARK_CAPTURE(BM_ControllerStep, ofmpc, "ofmpc")
    ->Name("control/ofmpc-step")
    ->Arg(1)
    ->Arg(10)
    ->Arg(50)
    ->Unit(benchmark::kMicrosecond);

BENCHMARK_CAPTURE(BM_ControllerStep, mppi, "mppi")
    ->Name("control/mppi-step")
    ->Arg(1)
    ->Arg(10)
    ->Arg(50)
    ->Unit(benchmark::kMicrosecond);

// ofnav-mpc: RPP, the threat check and (the scene's obstacles are all within 4 m, so usually)
// the escapes; 16 obstacles as in S3.
BENCHMARK_CAPTURE(BM_ControllerStep, ofnav_mpc, "ofnav-mpc")
    ->Name("control/ofnav-mpc-step")
    ->Arg(1)
    ->Arg(10)
    ->Arg(16)
    ->Arg(50)
    ->Unit(benchmark::kMicrosecond);

BENCHMARK(BM_NeuralOfmpcStep)
    ->Name("control/neural-ofmpc-step")
    ->Arg(1)
    ->Arg(10)
    ->Arg(50)
    ->Unit(benchmark::kMicrosecond);
