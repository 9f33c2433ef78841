// The image of a ROS map (`ofnav plan --map map.yaml`): the fuzzed bytes are map.png, named by
// a fixed, valid map.yaml, so they reach the PNG reader (stb) through the loader the CLI calls.
#include "fuzz_input.hpp"
#include "ofnav/io/map_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ofnav::fuzz;
  static const auto yaml =
      writeScratch("map.yaml",
                   "image: map.png\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
                   "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  writeScratch("map.png", data, size);
  return expectLoadOrFormatError([&] { ofnav::io::loadMap(yaml); });
}
