#include "ofnav/io/format_error.hpp"

namespace ofnav::io {

namespace {
std::string compose(const std::filesystem::path& file, const std::string& location,
                    const std::string& message) {
  std::string s = file.string();
  if (!location.empty()) s += ": " + location;
  s += ": " + message;
  return s;
}
}  // namespace

FormatError::FormatError(const std::filesystem::path& file, const std::string& location,
                         const std::string& message)
    : std::runtime_error(compose(file, location, message)), file_(file), location_(location) {}

}  // namespace ofnav::io
