// A scenario file (`ofnav run --scenario x.yaml`, and eval, compare, reproduce): parsed, its
// layers resolved, its map generated or loaded and its obstacles drawn, as the CLI loads it.
// Beside it are a valid ROS map, a recorded-trajectory file and a base scenario that it may
// name (map: {file: map.yaml}, recorded: {file: tracks.txt}, base: base.yaml).
#include "fuzz_input.hpp"
#include "ofnav/io/scenario_loader.hpp"
#include "ofnav/map/map_generators.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ofnav::fuzz;
  static const bool beside = [] {
    writeScratch("map.pgm", std::string("P5\n40 30\n255\n") + std::string(1200, '\xfe'));
    writeScratch("map.yaml",
                 "image: map.pgm\nresolution: 0.25\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
                 "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
    writeScratch("tracks.txt",
                 "0 1 1.0 1.0\n10 1 2.0 1.5\n20 1 3.0 2.0\n0 2 8.0 6.0\n"
                 "10 2 7.0 6.0\n");
    writeScratch("base.yaml",
                 "name: base\nmap: {generator: {kind: random, width_m: 10, height_m: 8, "
                 "resolution: 0.1, density: 0.05, seed: 1}}\nstart_goal: {mode: fixed, start: [1, "
                 "1, 0], goal: [9, 7]}\n");
    return true;
  }();
  (void)beside;
  const auto file = writeScratch("scenario.yaml", data, size);
  return expectLoadOrFormatError([&] {
    // The fuzzer's budget, not a limit of ofnav's: a valid generator that asks for millions of
    // cells, or a thousand BARN draws, is legitimately slow, and libFuzzer would call it a
    // timeout. Such files are parsed and validated, and built only up to 2^22 cells' work.
    const ofnav::ScenarioSpec spec = ofnav::io::parseScenarioSpec(file);
    if (spec.map.generator) {
      const ofnav::MapGeneratorOptions& g = *spec.map.generator;
      const bool barn = g.kind == ofnav::MapKind::Barn;
      const ofnav::BarnTask task = ofnav::barnTask(g);
      const double w = barn ? task.width_m : g.width_m, h = barn ? task.height_m : g.height_m;
      const double work = (w / g.resolution) * (h / g.resolution) * (barn ? g.max_attempts : 1);
      if (work > static_cast<double>(1 << 22)) return;
    }
    const ofnav::Scenario s = ofnav::io::loadScenario(file);
    (void)s.instantiate(1);
  });
}
