// Seeded random streams for the filter. No global generator: every draw comes from a RandomStream
// whose seed is derived from (filter seed, update index, particle slot) with SplitMix64, so a
// particle's draws do not depend on which thread runs it or in which order (bit-identical for any
// thread count).
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>

namespace testbed::slam {

/// SplitMix64 step (Steele, Lea, Flood 2014): a bijective 64-bit mixer with good avalanche.
inline std::uint64_t SplitMix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// Seed of the stream for (seed, update, slot): the three words are mixed in sequence, so streams
/// of neighbouring updates or slots are unrelated.
inline std::uint64_t DeriveStreamSeed(std::uint64_t seed, std::uint64_t update,
                                      std::uint64_t slot) {
  std::uint64_t s = seed;
  std::uint64_t h = SplitMix64(s);
  s = h ^ (update * 0xD1B54A32D192ED03ULL);
  h = SplitMix64(s);
  s = h ^ (slot * 0xABC98388FB8FAC03ULL);
  return SplitMix64(s);
}

/// xoshiro256++ (Blackman, Vigna 2019), seeded through SplitMix64. A UniformRandomBitGenerator.
class RandomStream {
 public:
  using result_type = std::uint64_t;
  explicit RandomStream(std::uint64_t seed) {
    for (auto& w : s_) w = SplitMix64(seed);
  }
  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return std::numeric_limits<result_type>::max(); }

  result_type operator()() {
    const std::uint64_t result = Rotl(s_[0] + s_[3], 23) + s_[0];
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = Rotl(s_[3], 45);
    return result;
  }

  /// Uniform in [0, 1) with 53 random bits.
  double Uniform01() { return static_cast<double>((*this)() >> 11) * 0x1.0p-53; }

  /// Standard normal by the Box-Muller transform (own implementation: portable across standard
  /// libraries, unlike std::normal_distribution). The second value of each pair is kept for next
  /// call.
  double Gaussian() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - Uniform01();  // (0, 1]: log() is finite
    const double u2 = Uniform01();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * M_PI * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * M_PI * u2);
  }

 private:
  static std::uint64_t Rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace testbed::slam
