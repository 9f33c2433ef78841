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

}  // namespace ofnav::io
