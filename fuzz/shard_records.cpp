// A shard's records (`ofnav merge`'s input, io/evaluation_shard.hpp): the fuzzed bytes are
// records.json, a NUL, then step_times.bin (JSON text holds no NUL; without one, step_times.bin
// is empty).
#include <cstring>
#include <string>

#include "fuzz_input.hpp"
#include "ofnav/io/evaluation_shard.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ofnav::fuzz;
  const auto* nul = static_cast<const std::uint8_t*>(std::memchr(data, 0, size));
  const std::size_t json_size = nul ? static_cast<std::size_t>(nul - data) : size;
  writeScratch(ofnav::io::kShardRecordsFile, data, json_size);
  writeScratch(ofnav::io::kShardStepTimesFile, nul ? nul + 1 : data,
               nul ? size - json_size - 1 : 0);
  return expectLoadOrFormatError([&] { ofnav::io::readShardFiles(scratchFolder()); });
}
