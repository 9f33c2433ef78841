// What every ofnav fuzz target shares: the input bytes written to a file (the loaders, like the
// CLI, read files), and the one outcome a loader may have besides success, io::FormatError.
// Anything else escaping the loader (another exception type, a crash, a sanitizer report, a
// timeout or running out of memory) is a finding.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "ofnav/io/format_error.hpp"

namespace ofnav::fuzz {

/// A folder of this process's own, made once and removed at exit: /tmp/ofnav-fuzz-<pid>/.
inline const std::filesystem::path& scratchFolder() {
  struct Folder {
    std::filesystem::path path =
        std::filesystem::temp_directory_path() / ("ofnav-fuzz-" + std::to_string(::getpid()));
    Folder() { std::filesystem::create_directories(path); }
    ~Folder() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Folder folder;
  return folder.path;
}

/// Writes `bytes` to scratchFolder()/name, replacing what was there, and returns the path.
inline std::filesystem::path writeScratch(const std::string& name, const std::uint8_t* data,
                                          std::size_t size) {
  const std::filesystem::path file = scratchFolder() / name;
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return file;
}

inline std::filesystem::path writeScratch(const std::string& name, const std::string& text) {
  return writeScratch(name, reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
}

/// Runs `load` and accepts the documented rejection; every other exception propagates, and
/// libFuzzer reports it (an uncaught exception aborts).
template <class Load>
int expectLoadOrFormatError(Load&& load) {
  try {
    load();
  } catch (const io::FormatError&) {
  }
  return 0;
}

}  // namespace ofnav::fuzz
