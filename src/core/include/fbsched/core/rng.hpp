// SPDX-License-Identifier: Apache-2.0
#pragma once
// Seeded, platform-independent random streams.
//
// std::normal_distribution is implementation-defined, so fbsched draws its
// Gaussian numbers itself (Box-Muller over mt19937_64): the same seed gives
// the same bits with any standard library, in any process.

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace fbsched::core {

/// One reproducible random stream, identified by (seed, stream).
class Rng {
 public:
  Rng(std::uint64_t seed, std::uint64_t stream) : engine_(mix(seed, stream)) {}

  /// Uniform on (0, 1): never exactly 0, so log() below is finite.
  double uniform() noexcept { return (static_cast<double>(engine_() >> 11) + 0.5) * 0x1.0p-53; }

  /// Standard normal N(0, 1).
  double normal() noexcept {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double r = std::sqrt(-2.0 * std::log(uniform()));
    const double phi = 2.0 * std::numbers::pi * uniform();
    spare_ = r * std::sin(phi);
    has_spare_ = true;
    return r * std::cos(phi);
  }

 private:
  // splitmix64 of (seed, stream), so neighbouring streams are unrelated.
  static std::uint64_t mix(std::uint64_t seed, std::uint64_t stream) noexcept {
    std::uint64_t z = seed * 0x9E3779B97F4A7C15ULL + (stream + 1) * 0xD1B54A32D192ED03ULL;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }

  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace fbsched::core
