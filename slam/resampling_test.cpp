#include "slam/resampling.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "slam/random.hpp"

namespace testbed::slam {
namespace {

TEST(Resampling, EffectiveSampleSizeByHand) {
  EXPECT_NEAR(EffectiveSampleSize({0.25, 0.25, 0.25, 0.25}), 4.0, 1e-12);
  EXPECT_NEAR(EffectiveSampleSize({1.0, 0.0, 0.0}), 1.0, 1e-12);
  EXPECT_NEAR(EffectiveSampleSize({0.5, 0.25, 0.25}), 1.0 / 0.375, 1e-12);
}

TEST(Resampling, NormalizeLogWeightsSurvivesHugeMagnitudes) {
  const std::vector<double> w = NormalizeLogWeights({-10000.0, -10000.0 + std::log(3.0)});
  ASSERT_EQ(w.size(), 2u);
  EXPECT_NEAR(w[0], 0.25, 1e-12);
  EXPECT_NEAR(w[1], 0.75, 1e-12);
}

// Algorithm 1 copies particle i floor(N w_i) or ceil(N w_i) times, whatever u_1 is.
TEST(Resampling, SystematicCountsAreFloorOrCeilOfNW) {
  RandomStream rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + static_cast<int>(rng() % 40);
    std::vector<double> log_w(static_cast<std::size_t>(n));
    for (double& l : log_w) l = 3.0 * rng.Gaussian();
    const std::vector<double> w = NormalizeLogWeights(log_w);
    const std::vector<int> parents = SystematicResample(w, rng.Uniform01());
    ASSERT_EQ(static_cast<int>(parents.size()), n);
    std::vector<int> counts(static_cast<std::size_t>(n), 0);
    for (std::size_t k = 0; k < parents.size(); ++k) {
      ASSERT_GE(parents[k], 0);
      ASSERT_LT(parents[k], n);
      if (k > 0) {
        ASSERT_GE(parents[k], parents[k - 1]);
      }
      ++counts[static_cast<std::size_t>(parents[k])];
    }
    for (int i = 0; i < n; ++i) {
      const double nw = n * w[static_cast<std::size_t>(i)];
      // 1e-9 absorbs the rounding of the cumulative sums at interval boundaries.
      EXPECT_GE(counts[static_cast<std::size_t>(i)], std::floor(nw - 1e-9)) << "trial " << trial;
      EXPECT_LE(counts[static_cast<std::size_t>(i)], std::ceil(nw + 1e-9)) << "trial " << trial;
    }
  }
}

TEST(Resampling, ByHandWithKnownOffset) {
  // w = (0.1, 0.6, 0.3), N = 3, u_1 = 0.5 / 3: points 0.1667, 0.5, 0.8333 -> parents 1, 1, 2.
  const std::vector<int> parents = SystematicResample({0.1, 0.6, 0.3}, 0.5);
  EXPECT_EQ(parents, (std::vector<int>{1, 1, 2}));
}

}  // namespace
}  // namespace testbed::slam
