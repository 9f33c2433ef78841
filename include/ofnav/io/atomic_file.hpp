// All-or-nothing output: files are written next to their destination under a temporary name,
// flushed to disk, and renamed into place only when every file of the group was written. A failure
// (or an exception before commit()) removes the temporaries, and the folders the group created, so
// no half-written output is left behind.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace ofnav::io {

class AtomicOutputGroup {
 public:
  AtomicOutputGroup() = default;
  AtomicOutputGroup(const AtomicOutputGroup&) = delete;
  AtomicOutputGroup& operator=(const AtomicOutputGroup&) = delete;
  /// Removes the temporaries of an uncommitted group, then the folders it created (deepest
  /// first, each only when empty: something else may have been put there meanwhile).
  ~AtomicOutputGroup();

  /// Creates `folder` and its missing parents (for files of the group in new folders); an
  /// uncommitted group removes them again. Throws std::runtime_error naming the folder when it
  /// cannot be created (e.g. a file is in the way).
  void createFolder(const std::filesystem::path& folder);

  /// Reserves `destination` and returns the temporary path to write it to. Throws
  /// std::runtime_error naming the file when its folder does not exist.
  std::filesystem::path add(const std::filesystem::path& destination);
  /// Writes `content` to the temporary of `destination` (add() is called for you).
  void write(const std::filesystem::path& destination, const std::string& content);
  /// Renames every temporary into place. Throws std::runtime_error on failure.
  void commit();

 private:
  struct Entry {
    std::filesystem::path temporary;
    std::filesystem::path destination;
  };
  std::vector<Entry> entries_;
  std::vector<std::filesystem::path> created_folders_;  ///< parents before children
  bool committed_ = false;
};

/// Writes `content` to `path` (created or truncated) and flushes it to disk. Throws
/// std::runtime_error naming `shown` (default: `path`) and the system's reason (no space left
/// on the device, permission denied...).
void writeAndSync(const std::filesystem::path& path, const std::string& content,
                  const std::filesystem::path& shown = {});
/// fsync of a file or folder (a folder a filesystem cannot sync is skipped). Throws
/// std::runtime_error naming `shown` and the reason.
void syncToDisk(const std::filesystem::path& path, const std::filesystem::path& shown);

/// Checks, before any work is done, that `folder` can be written in: it is a folder, or the
/// nearest folder above it that exists is one in which a folder can be made (tried with a
/// hidden probe folder, made and removed again). Throws std::runtime_error naming `shown`
/// (default: `folder`), the folder tried and the system's reason (permission denied, read-only
/// file system, ...).
void requireWritableFolder(const std::filesystem::path& folder,
                           const std::filesystem::path& shown = {});

/// Convenience: one file, all or nothing.
void writeFileAtomically(const std::filesystem::path& destination, const std::string& content);

}  // namespace ofnav::io
