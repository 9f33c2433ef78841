// `base:` for ofnav's YAML files (scenarios, training configurations): a file may name the file
// it builds on and give only what differs. Private to ofnav::io (not installed).
//
// The rules, applied from the innermost base outwards:
//   - `base: FILE` (relative to the file naming it) is read first, itself with its own `base:`;
//     at most 8 deep, and a file may not be its own base, however indirectly;
//   - a map merges key by key: a key the file gives replaces the base's value, except that a map
//     given for a map merges into it (recursively);
//   - `KEY[i]` addresses element i of the base's sequence KEY: a map given there merges into
//     that element, anything else replaces it; a sequence given whole replaces the base's;
//   - keys stay in the base's order, new ones follow.
// Every node keeps the file it came from, so errors and relative paths (a map file, a recorded
// track, a training scenario) are reported and resolved against that file.
#pragma once

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <string_view>
#include <utility>
#include <vector>

namespace ofnav::io::detail {

struct LayeredYaml {
  YAML::Node doc;  ///< the merged document, without `base:`
  /// Each file's own document, innermost base first, the file itself last.
  std::vector<std::pair<YAML::Node, std::filesystem::path>> sources;

  /// The file a node of `doc` came from (the outermost file for nodes the merge created).
  std::filesystem::path fileOf(const YAML::Node& node) const;
};

/// Reads `file` (`what` names it in messages: "scenario") and its bases. Throws FormatError
/// naming the file and line for unreadable files, invalid YAML, a duplicate key, a bad `base:`
/// or `KEY[i]`, and a base chain that loops or is too deep.
LayeredYaml loadLayeredYaml(const std::filesystem::path& file, std::string_view what);

}  // namespace ofnav::io::detail
