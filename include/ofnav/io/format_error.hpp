// The one exception type of every loader: it names the file, the place in it and the value.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

namespace ofnav::io {

class FormatError : public std::runtime_error {
 public:
  /// what() reads "<file>: <location>: <message>" (location may be empty, e.g. "line 3",
  /// "field 'resolution'", "pixel header").
  FormatError(const std::filesystem::path& file, const std::string& location,
              const std::string& message);

  const std::filesystem::path& file() const { return file_; }
  const std::string& location() const { return location_; }

 private:
  std::filesystem::path file_;
  std::string location_;
};

/// A file that could not be opened at all: missing, a directory, or not readable.
/// errorNumber() is the system's reason (ENOENT, EISDIR, EACCES, ...), so an adapter can tell
/// a missing file from a malformed one (the Python module raises FileNotFoundError for it).
class FileAccessError : public FormatError {
 public:
  FileAccessError(const std::filesystem::path& file, const std::string& message, int error_number)
      : FormatError(file, "", message), error_number_(error_number) {}
  int errorNumber() const { return error_number_; }

 private:
  int error_number_;
};

}  // namespace ofnav::io
