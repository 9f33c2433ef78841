// Private helpers shared by the io loaders (not installed).
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "ofnav/common/limits.hpp"

namespace ofnav::io::detail {

/// The whole file as bytes. Throws FormatError naming the file when it is missing, a directory,
/// unreadable or larger than kMaxInputFileBytes; `what` ("image", or empty) goes into the
/// message: "cannot open image: ...".
std::string readWholeFile(const std::filesystem::path& file, std::string_view what = "");

/// The whitespace-separated fields of one line (spaces, tabs, CR, VT, FF separate).
std::vector<std::string_view> splitFields(std::string_view line);

/// A token from a (possibly binary) file, safe to put in an error message: non-printable bytes
/// as \xNN, cut after `max_shown` characters.
std::string printable(std::string_view s, std::size_t max_shown);

}  // namespace ofnav::io::detail
