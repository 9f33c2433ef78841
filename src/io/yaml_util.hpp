// Private YAML helpers shared by the io loaders (not installed).
#pragma once

#include <yaml-cpp/yaml.h>

#include <optional>
#include <string>

namespace ofnav::io::detail {

/// " (line N)" for a node's mark, "" when it has none.
std::string markSuffix(const YAML::Mark& mark);

/// A node as the user wrote it, for error messages: scalars quoted, sequences as [a, b], maps
/// as {k: v}, "nothing (null)" for null or missing nodes.
std::string describe(const YAML::Node& node);

/// Parses a YAML float scalar as std::strtod would, plus the YAML spellings of NaN and infinity.
/// Returns nullopt if the text is not a number.
std::optional<double> parseYamlNumber(std::string text);

}  // namespace ofnav::io::detail
