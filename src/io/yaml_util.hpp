// Private YAML helpers shared by the io loaders (not installed).
#pragma once

#include <yaml-cpp/yaml.h>

#include <optional>
#include <string>
#include <vector>

namespace ofnav::io::detail {

/// " (line N)" for a node's mark, "" when it has none.
std::string markSuffix(const YAML::Mark& mark);

/// A node as the user wrote it, for error messages: scalars quoted, sequences as [a, b], maps
/// as {k: v}, "nothing (null)" for null or missing nodes.
std::string describe(const YAML::Node& node);

/// Parses a YAML float scalar as std::strtod would, plus the YAML spellings of NaN and infinity.
/// Returns nullopt if the text is not a number.
std::optional<double> parseYamlNumber(std::string text);

/// The shortest text that reads back as exactly `v` (".inf", "-.inf", ".nan" for the others).
std::string yamlNumber(double v);

/// A configuration as a loader resolved it: every key it read, defaults included, in the order
/// it read them, under the reader's dotted paths ("obstacles[1].spawn.region"). Written back as
/// YAML it is a file the loader reads to the same values (`--print-config`).
class ResolvedConfig {
 public:
  /// Sets the value at `path` (a later set of the same path replaces it).
  void set(const std::string& path, const YAML::Node& value);
  /// The configuration as a YAML document (sequences of numbers in flow style).
  std::string yaml() const;

 private:
  YAML::Node root_{YAML::NodeType::Map};
};

/// A flow-style sequence of numbers, as ResolvedConfig stores points and ranges.
YAML::Node numberSequence(const std::vector<double>& values);

}  // namespace ofnav::io::detail
