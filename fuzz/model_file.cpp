// A Neural-OFMPC model file (.ofnn; `ofnav run --model x.ofnn`).
#include "ofnav/io/model_file.hpp"

#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ofnav::fuzz;
  const auto file = writeScratch("model.ofnn", data, size);
  return expectLoadOrFormatError([&] { ofnav::io::loadResidualModel(file); });
}
