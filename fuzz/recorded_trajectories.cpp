// Recorded ETH/UCY trajectories (`frame_id track_id x y` rows), as a scenario's `recorded`
// obstacle group reads them (0.4 s a frame id, the ETH convention).
#include "ofnav/io/recorded_trajectories.hpp"

#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ofnav::fuzz;
  const auto file = writeScratch("tracks.txt", data, size);
  return expectLoadOrFormatError([&] { ofnav::io::loadRecordedTrajectories(file, 0.4); });
}
