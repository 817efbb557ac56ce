#include "slam/proposal.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace testbed::slam {
namespace {

// Equal weights on the 7-point pattern: eq. (13) gives the centre, eq. (14) a diagonal covariance
// with 2 step^2 / 7 per axis (two of the seven points are one step away on each axis), eq. (15) 7
// exp(c).
TEST(Proposal, EqualWeightsOnTheSevenPointPatternByHand) {
  const Pose2 c{1.0, -2.0, 3.1};
  const double dl = 0.02, da = 0.01, log_c = -42.0;
  const std::vector<Pose2> points = ProposalPoints(c, 7, dl, da);
  ASSERT_EQ(points.size(), 7u);
  const GaussianProposal g = FitProposal(points, std::vector<double>(7, log_c));
  EXPECT_NEAR(g.mean.x, c.x, 1e-12);
  EXPECT_NEAR(g.mean.y, c.y, 1e-12);
  EXPECT_NEAR(g.mean.theta, c.theta, 1e-12);  // the +da point wraps past pi: handled
  EXPECT_NEAR(g.covariance(0, 0), 2 * dl * dl / 7, 1e-15);
  EXPECT_NEAR(g.covariance(1, 1), 2 * dl * dl / 7, 1e-15);
  EXPECT_NEAR(g.covariance(2, 2), 2 * da * da / 7, 1e-15);
  EXPECT_NEAR(g.covariance(0, 1), 0.0, 1e-15);
  EXPECT_NEAR(g.covariance(0, 2), 0.0, 1e-15);
  EXPECT_NEAR(g.log_eta, log_c + std::log(7.0), 1e-12);
}

// Two points with weights 1 and 3: mean at 3/4, variance (1/4)(3/4) of the squared distance.
TEST(Proposal, TwoWeightedPointsByHand) {
  const std::vector<Pose2> points = {{0.0, 0.0, 0.0}, {0.4, 0.2, 0.0}};
  const GaussianProposal g = FitProposal(points, {0.0, std::log(3.0)});
  EXPECT_NEAR(g.mean.x, 0.3, 1e-12);
  EXPECT_NEAR(g.mean.y, 0.15, 1e-12);
  EXPECT_NEAR(g.covariance(0, 0), 0.1875 * 0.16, 1e-12);
  EXPECT_NEAR(g.covariance(1, 1), 0.1875 * 0.04, 1e-12);
  EXPECT_NEAR(g.covariance(0, 1), 0.1875 * 0.08, 1e-12);
  EXPECT_NEAR(g.log_eta, std::log(4.0), 1e-12);
}

TEST(Proposal, PatternsOfOddSizeArePointSymmetric) {
  for (int k = 1; k <= kMaxProposalSamples; k += 2) {
    const std::vector<Pose2> points = ProposalPoints({0, 0, 0}, k, 1.0, 1.0);
    double sx = 0, sy = 0, st = 0;
    for (const Pose2& p : points) {
      sx += p.x;
      sy += p.y;
      st += p.theta;
    }
    EXPECT_NEAR(sx, 0.0, 1e-12) << k;
    EXPECT_NEAR(sy, 0.0, 1e-12) << k;
    EXPECT_NEAR(st, 0.0, 1e-12) << k;
  }
}

// Eq. (16): samples have the fitted mean and covariance (times scale^2, plus the floors). Bounds: 5
// sigma of the sample mean (sigma / sqrt(n)) and of the sample variance (variance * sqrt(2 / n)).
class ProposalSampling : public ::testing::TestWithParam<double> {};

TEST_P(ProposalSampling, SamplesHaveTheFittedMoments) {
  const double scale = GetParam();
  GaussianProposal g;
  g.mean = {2.0, 1.0, 0.5};
  g.covariance << 4e-4, 1e-4, 0, 1e-4, 2e-4, 0, 0, 0, 1e-4;
  const double floor_l = 0.01, floor_a = 0.005;
  Eigen::Matrix3d expected = scale * scale * g.covariance;
  expected(0, 0) += floor_l * floor_l;
  expected(1, 1) += floor_l * floor_l;
  expected(2, 2) += floor_a * floor_a;
  RandomStream rng(99);
  const int n = 40000;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sum_sq = Eigen::Matrix3d::Zero();
  for (int k = 0; k < n; ++k) {
    const Pose2 p = SampleProposal(g, floor_l, floor_a, rng, scale);
    const Eigen::Vector3d d(p.x - g.mean.x, p.y - g.mean.y, NormalizeAngle(p.theta - g.mean.theta));
    sum += d;
    sum_sq += d * d.transpose();
  }
  const Eigen::Vector3d mean = sum / n;
  const Eigen::Matrix3d cov = sum_sq / n - mean * mean.transpose();
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(mean[i], 0.0, 5 * std::sqrt(expected(i, i) / n)) << i;
    for (int j = 0; j < 3; ++j) {
      const double sd =
          std::sqrt((expected(i, i) * expected(j, j) + expected(i, j) * expected(i, j)) / n);
      EXPECT_NEAR(cov(i, j), expected(i, j), 5 * sd) << i << "," << j;
    }
  }
}

// 1: the paper's draw; 1/2: the depth-camera profile's (ProposalOptions::sample_scale).
INSTANTIATE_TEST_SUITE_P(Scales, ProposalSampling, ::testing::Values(1.0, 0.5));

}  // namespace
}  // namespace testbed::slam
