// Standard normal draws by the ziggurat method (Marsaglia & Tsang, "The Ziggurat Method for
// Generating Random Variables", J. Stat. Software 5(8), 2000; 128 layers). About ten times faster
// than std::normal_distribution (which needs a log and a square root per pair), which matters for
// depth noise on every pixel of every frame. Deterministic: the same generator state gives the same
// values.
//
// Each draw takes one 64-bit word: the low 7 bits pick the layer and the high 32 bits give the
// signed abscissa, so the layer index and the value are not taken from the same bits (a known
// weakness of the original 32-bit version). About 1.2 % of draws fall outside their layer's
// rectangle and take the slow path (more words, an exp, or the tail's logs).
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

namespace testbed::sim {

class ZigguratNormal {
 public:
  ZigguratNormal() {
    // Layer boundaries x_i, from the base strip (x_127 = r, the tail's start) up to the top: each
    // layer (rectangle plus its wedge under the density) has the same area v.
    const double m1 = 2147483648.0;  // 2^31: scale of the signed 32-bit abscissa
    double dn = kR, tn = kR;
    const double q = kV / std::exp(-0.5 * dn * dn);
    kn_[0] = static_cast<std::uint32_t>((dn / q) * m1);
    kn_[1] = 0;
    wn_[0] = q / m1;
    wn_[127] = dn / m1;
    fn_[0] = 1.0;
    fn_[127] = std::exp(-0.5 * dn * dn);
    for (int i = 126; i >= 1; --i) {
      dn = std::sqrt(-2.0 * std::log(kV / dn + std::exp(-0.5 * dn * dn)));
      kn_[i + 1] = static_cast<std::uint32_t>((dn / tn) * m1);
      tn = dn;
      fn_[i] = std::exp(-0.5 * dn * dn);
      wn_[i] = dn / m1;
    }
  }

  /// One N(0, 1) draw.
  double operator()(std::mt19937_64& rng) const {
    for (;;) {
      const std::uint64_t bits = rng();
      const int i = static_cast<int>(bits & 127u);
      const auto hz = static_cast<std::int32_t>(static_cast<std::uint32_t>(bits >> 32));
      const std::uint32_t magnitude =
          hz < 0 ? 0u - static_cast<std::uint32_t>(hz) : static_cast<std::uint32_t>(hz);
      const double x = hz * wn_[i];
      if (magnitude < kn_[i]) return x;  // inside the layer's rectangle: the fast path
      if (i == 0) return Tail(rng, hz < 0);
      // In the wedge between the rectangle and the density: accept under the curve.
      if (fn_[i] + Uniform(rng) * (fn_[i - 1] - fn_[i]) < std::exp(-0.5 * x * x)) return x;
    }
  }

 private:
  static constexpr double kR = 3.442619855899;       // start of the tail
  static constexpr double kV = 9.91256303526217e-3;  // area of each layer

  // Uniform in (0, 1), never 0 (it feeds a log).
  static double Uniform(std::mt19937_64& rng) {
    return (static_cast<double>(rng() >> 11) + 0.5) * (1.0 / 9007199254740992.0);  // 2^-53
  }

  // Marsaglia's tail method: x > r with density proportional to exp(-x^2 / 2).
  static double Tail(std::mt19937_64& rng, bool negative) {
    double x, y;
    do {
      x = -std::log(Uniform(rng)) / kR;
      y = -std::log(Uniform(rng));
    } while (y + y < x * x);
    return negative ? -(kR + x) : kR + x;
  }

  std::uint32_t kn_[128];
  double wn_[128];
  double fn_[128];
};

}  // namespace testbed::sim
