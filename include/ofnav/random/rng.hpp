// Explicit, portable random number generation.
//
// std::uniform_*_distribution differ between standard libraries, so the same seed would give a
// different map on libc++ and libstdc++. Rng implements its own distributions on top of
// xoshiro256** (seeded through SplitMix64), so a seed means the same stream everywhere.
// An Rng is always passed in explicitly; there is no global generator.
#pragma once

#include <cstdint>

namespace ofnav {

class Rng {
 public:
  explicit Rng(std::uint64_t seed);

  /// Next raw 64-bit value.
  std::uint64_t next();
  /// Uniform double in [0, 1).
  double uniform01();
  /// Uniform double in [lo, hi).
  double uniform(double lo, double hi);
  /// Uniform integer in [lo, hi] (inclusive), unbiased.
  std::int64_t uniformInt(std::int64_t lo, std::int64_t hi);
  /// Standard normal N(0, 1) (Box–Muller, the second value is cached).
  double normal();
  /// A child generator for an independent stream, e.g. one per run: Rng(seed).split(run_index).
  Rng split(std::uint64_t stream) const;

 private:
  std::uint64_t s_[4];
  double cached_normal_ = 0.0;
  bool has_cached_normal_ = false;
};

}  // namespace ofnav
