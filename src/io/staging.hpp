// Names of staged output (temporaries and staging folders) and the test for a run that is gone.
// Private to the io module.
#pragma once

#include <string>

namespace ofnav::io::detail {

/// This machine's host name, safe in a file name ("host" when unknown).
std::string stagingHost();

/// True when no process `pid` runs on this machine (it was killed, or exited without cleaning
/// up); false for a running one, or when that cannot be told.
bool processGone(long pid);

}  // namespace ofnav::io::detail
