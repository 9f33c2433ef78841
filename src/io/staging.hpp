// Names of staged output (temporaries and staging folders) and the test for a run that is gone.
// Private to the io module.
#pragma once

#include <filesystem>
#include <string>

namespace ofnav::io::detail {

/// This machine's host name, safe in a file name ("host" when unknown).
std::string stagingHost();

/// ".NAME.ofnav-KIND-HOST-": the start of the hidden names this machine's processes stage
/// `destination` under (KIND "tmp" for a file's temporaries, "staging" for an output folder);
/// the writing process's pid follows.
std::string stagedPrefix(const std::filesystem::path& destination, const char* kind);

/// True when no process `pid` runs on this machine (it was killed, or exited without cleaning
/// up); false for a running one, or when that cannot be told.
bool processGone(long pid);

/// Removes what runs killed while writing left in `folder`: the entries named `prefix` + PID,
/// optionally followed by '-' and more, whose process PID is gone (processGone).
void removeLeftovers(const std::filesystem::path& folder, const std::string& prefix);

}  // namespace ofnav::io::detail
