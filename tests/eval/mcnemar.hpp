// The exact two-sided McNemar test the claim tests use (hand-worked values in
// OfnavMpcClaim.McNemarExactMatchesHandWorkedValues).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace ofnav::eval {

/// 2 P(X <= min(b, c)), X ~ Binomial(b + c, 1/2), at most 1; b and c count the discordant pairs.
inline double mcnemarExact(std::size_t b, std::size_t c) {
  const std::size_t n = b + c, k = std::min(b, c);
  double tail = 0.0;
  for (std::size_t i = 0; i <= k; ++i) {
    // C(n, i) / 2^n through logs: exact enough for n in the hundreds.
    tail += std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) -
                     static_cast<double>(n) * std::log(2.0));
  }
  return std::min(1.0, 2.0 * tail);
}

}  // namespace ofnav::eval
