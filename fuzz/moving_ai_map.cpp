// A Moving AI benchmark map (`ofnav plan --map x.map`: "type octile", height, width, map rows).
#include "fuzz_input.hpp"
#include "ofnav/io/map_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ofnav::fuzz;
  const auto file = writeScratch("input.map", data, size);
  return expectLoadOrFormatError([&] { ofnav::io::loadMap(file); });
}
