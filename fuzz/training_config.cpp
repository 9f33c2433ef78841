// A training configuration (`ofnav train --config x.yaml`), beside a base it may name
// (base: base.yaml) and a scenario it may train on (scenarios: [s.yaml]).
#include "ofnav/io/training_config.hpp"

#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ofnav::fuzz;
  static const bool beside = [] {
    writeScratch("s.yaml",
                 "name: s\nmap: {generator: {kind: random, width_m: 10, height_m: 8, "
                 "resolution: 0.1, density: 0.05, seed: 1}}\nstart_goal: {mode: fixed, start: [1, "
                 "1, 0], goal: [9, 7]}\n");
    writeScratch("base.yaml", "episodes: 2\nmax_steps: 100\nscenarios: [s.yaml]\n");
    return true;
  }();
  (void)beside;
  const auto file = writeScratch("train.yaml", data, size);
  return expectLoadOrFormatError([&] { ofnav::io::loadTrainingConfig(file); });
}
