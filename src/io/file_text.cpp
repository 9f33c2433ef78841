#include "file_text.hpp"

#include <fmt/core.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>

#include "ofnav/io/format_error.hpp"

namespace ofnav::io::detail {

std::string readWholeFile(const std::filesystem::path& file, std::string_view what) {
  const std::string prefix = what.empty() ? "cannot open" : "cannot open " + std::string(what);
  std::error_code ec;
  if (!std::filesystem::exists(file, ec))
    throw FileAccessError(file, prefix + ": file does not exist", ENOENT);
  if (std::filesystem::is_directory(file, ec)) {
    throw FileAccessError(file, prefix + ": it is a directory, not a file", EISDIR);
  }
  const auto too_large = [&] {
    return FormatError(file, "",
                       "larger than the limit of " + std::to_string(kMaxInputFileBytes) +
                           " bytes on an input file");
  };
  if (std::filesystem::is_regular_file(file, ec) &&
      std::filesystem::file_size(file, ec) > kMaxInputFileBytes && !ec) {
    throw too_large();
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    const int error = errno;
    throw FileAccessError(file, prefix + ": " + std::strerror(error), error);
  }
  // Read in blocks up to the limit: a device or pipe (/dev/zero) has no size to check first.
  std::string bytes;
  char block[1 << 16];
  while (in) {
    in.read(block, sizeof block);
    bytes.append(block, static_cast<std::size_t>(in.gcount()));
    if (bytes.size() > kMaxInputFileBytes) throw too_large();
  }
  if (in.bad()) throw FormatError(file, "", "read error");
  return bytes;
}

std::vector<std::string_view> splitFields(std::string_view line) {
  auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; };
  std::vector<std::string_view> fields;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && blank(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !blank(line[i])) ++i;
    if (i > start) fields.push_back(line.substr(start, i - start));
  }
  return fields;
}

std::string printable(std::string_view s, std::size_t max_shown) {
  std::string out;
  for (std::size_t i = 0; i < s.size() && i < max_shown; ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      out += fmt::format("\\x{:02x}", c);
    }
  }
  if (s.size() > max_shown) out += "...";
  return out;
}

}  // namespace ofnav::io::detail
