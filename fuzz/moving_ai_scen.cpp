// A Moving AI scenario file (`ofnav plan --scen x.scen`: "version 1" and its query lines).
#include "fuzz_input.hpp"
#include "ofnav/io/moving_ai.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ofnav::fuzz;
  const auto file = writeScratch("input.scen", data, size);
  return expectLoadOrFormatError([&] { ofnav::io::loadMovingAiScenario(file); });
}
