// Reads scenario files (YAML, documented in docs/scenarios.md) into a ready-to-run Scenario:
// the map (a file or an inline generator) and the recorded trajectories are loaded too.
//
// Validation is strict: an unknown key anywhere is an error naming the key, where it is and the
// keys allowed there; a value of the wrong type or out of range is an error naming the field,
// the value and the allowed range. Relative file names are resolved against the scenario
// file's folder.
#pragma once

#include <filesystem>
#include <string>

#include "ofnav/scenario/scenario.hpp"

namespace ofnav::io {

/// Parses and validates the spec only (no map or recorded file is read; `map.file` and
/// `recorded.file` come back resolved). Throws FormatError naming the file, the line and the
/// field.
ScenarioSpec parseScenarioSpec(const std::filesystem::path& file);

/// The fully resolved scenario (`--print-config`): every key the loader reads, with the value
/// it takes (defaults included, `base:` merged, file names absolute), as a YAML document that
/// loads to the same spec. Throws FormatError as parseScenarioSpec does.
std::string resolvedScenarioYaml(const std::filesystem::path& file);

/// The spec plus its map and recorded tracks. Throws FormatError (naming the scenario, or the
/// map/recorded file at fault).
Scenario loadScenario(const std::filesystem::path& file);

}  // namespace ofnav::io
