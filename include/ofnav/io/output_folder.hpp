// A command's output folder, replaced as a whole. Every file is written to a hidden staging
// folder next to the destination (".NAME.ofnav-staging-HOST-PID"), flushed to disk, and the
// staging folder is swapped in by one rename (renameat2 RENAME_EXCHANGE when the destination
// exists). A reader, or a run killed at any instant, sees the previous complete folder or the
// new one, never a mix and never a half-written file. A staging folder left by a killed run is
// removed by the next OutputFolder for the same destination.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace ofnav::io {

/// The file that marks a folder as an ofnav output (which a later run may replace).
inline constexpr const char* kOutputMarker = ".ofnav-output";

class OutputFolder {
 public:
  /// Checks that `destination` may be replaced: it does not exist, or it is an empty folder, or
  /// it holds kOutputMarker (an earlier ofnav output). Throws std::invalid_argument naming the
  /// folder otherwise (a file, or a folder of other files: replacing it would delete them), and
  /// when the folder it would be made in cannot be written in (requireWritableFolder).
  /// `provenance` is written into the marker (e.g. the command line).
  OutputFolder(const std::filesystem::path& destination, std::string provenance);
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;
  /// The moved-from object owns nothing (its destructor removes nothing).
  OutputFolder(OutputFolder&& other) noexcept;
  OutputFolder& operator=(OutputFolder&&) = delete;
  /// Without commit(): removes the staging folder and the parents this object created.
  ~OutputFolder();

  /// The destination, absolute and normalised.
  const std::filesystem::path& destination() const { return destination_; }
  /// The path to write `relative` (a path inside the folder) to, its folders created in the
  /// staging folder. Throws std::invalid_argument for an absolute path or one leaving the folder.
  std::filesystem::path add(const std::filesystem::path& relative);
  /// Writes `content` to `relative`. Throws std::runtime_error naming the destination file and
  /// the system's reason (no space left, permission denied...).
  void write(const std::filesystem::path& relative, const std::string& content);
  /// Flushes every staged file to disk and swaps the staging folder in. Throws
  /// std::runtime_error naming the folder on failure, leaving the previous output in place.
  void commit();

 private:
  void stage();  ///< creates the parents and the staging folder, once

  std::filesystem::path destination_;
  std::filesystem::path staging_;
  std::string provenance_;
  std::vector<std::filesystem::path> created_parents_;  ///< parents before children
  bool staged_ = false;
  bool committed_ = false;
};

}  // namespace ofnav::io
