#include "sim/render/ziggurat_normal.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace testbed::sim {
namespace {

// P(a < X < b) for X ~ N(0, 1).
double NormalProbability(double a, double b) {
  return 0.5 * (std::erfc(a / std::sqrt(2.0)) - std::erfc(b / std::sqrt(2.0)));
}

TEST(ZigguratNormal, MatchesTheNormalDistributionBinByBin) {
  const ZigguratNormal normal;
  std::mt19937_64 rng(2024);
  const int n = 4'000'000;
  // 0.25-wide bins over [-4.5, 4.5] plus the two tails beyond: every layer, wedge and the tail
  // (x > 3.44) are exercised. Each bin count is binomial: within 5 sigma (of 38 bins, a false alarm
  // has probability ~2e-5).
  const double lo = -4.5, width = 0.25;
  const int bins = 36;
  std::vector<int> count(bins + 2, 0);
  double sum = 0.0, sum_sq = 0.0;
  for (int k = 0; k < n; ++k) {
    const double x = normal(rng);
    sum += x;
    sum_sq += x * x;
    const int b =
        x < lo ? 0 : (x >= lo + bins * width ? bins + 1 : 1 + static_cast<int>((x - lo) / width));
    ++count[b];
  }
  const double mean = sum / n, var = sum_sq / n - mean * mean;
  EXPECT_LT(std::abs(mean), 5.0 / std::sqrt(n));
  EXPECT_LT(std::abs(var - 1.0), 5.0 * std::sqrt(2.0 / n));
  for (int b = 0; b < bins + 2; ++b) {
    const double a = b == 0 ? -INFINITY : lo + (b - 1) * width;
    const double c = b == bins + 1 ? INFINITY : lo + b * width;
    const double p = NormalProbability(a, c);
    const double expected = n * p, sigma = std::sqrt(n * p * (1.0 - p));
    EXPECT_NEAR(count[b], expected, 5.0 * sigma + 1.0) << "bin (" << a << ", " << c << ")";
  }
}

TEST(ZigguratNormal, SameSeedSameDraws) {
  const ZigguratNormal normal;
  std::mt19937_64 a(9), b(9);
  for (int k = 0; k < 1000; ++k) ASSERT_EQ(normal(a), normal(b));
}

}  // namespace
}  // namespace testbed::sim
