// The image of a ROS map (`ofnav plan --map map.yaml`): the fuzzed bytes are map.pgm (target
// ros_map_pgm: the PGM reader, P2 and P5) or map.png (ros_map_png: the PNG reader, stb), as
// OFNAV_FUZZ_IMAGE says, named by a fixed, valid map.yaml, so they reach the reader through the
// loader the CLI calls.
#include "fuzz_input.hpp"
#include "ofnav/io/map_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ofnav::fuzz;
  static const std::string image = std::string("map.") + OFNAV_FUZZ_IMAGE;
  static const auto yaml =
      writeScratch("map.yaml", "image: " + image +
                                   "\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
                                   "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  writeScratch(image, data, size);
  return expectLoadOrFormatError([&] { ofnav::io::loadMap(yaml); });
}
