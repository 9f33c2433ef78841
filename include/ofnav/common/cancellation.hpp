// Cooperative cancellation: long computations (episodes, evaluations, training) take a
// std::stop_token and throw Cancelled soon after a stop is requested, so that an interrupted
// command unwinds (its staged output is discarded) instead of being killed mid-write.
#pragma once

#include <stdexcept>
#include <stop_token>

namespace ofnav {

/// Thrown by a computation whose stop token was triggered. Not an error of the input.
class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("cancelled") {}
};

/// Throws Cancelled when a stop was requested on `token` (one atomic load otherwise).
inline void throwIfStopRequested(const std::stop_token& token) {
  if (token.stop_requested()) throw Cancelled();
}

}  // namespace ofnav
