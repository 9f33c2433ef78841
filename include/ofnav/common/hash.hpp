// FNV-1a, 64 bits: a fast checksum for detecting changed or damaged data (model files, the
// inputs a sharded study ran on). Not cryptographic: it detects accidents, not tampering.
#pragma once

#include <cstdint>
#include <string_view>

namespace ofnav {

inline constexpr std::uint64_t kFnv1a64Offset = 0xcbf29ce484222325ULL;

/// The hash of `bytes`, continuing from `h` (chain calls to hash several pieces as one).
inline std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t h = kFnv1a64Offset) {
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

}  // namespace ofnav
