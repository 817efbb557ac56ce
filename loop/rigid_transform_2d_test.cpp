#include "loop/rigid_transform_2d.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace testbed::loop {
namespace {

Eigen::Vector3d Transform(const Rigid2& t, const Eigen::Vector3d& q) {
  const double c = std::cos(t.theta), s = std::sin(t.theta);
  return {c * q.x() - s * q.y() + t.x, s * q.x() + c * q.y() + t.y, q.z()};
}

TEST(FitRigid2, TwoPointsGiveTheExactTransform) {
  // q = (1, 0) and (0, 1) turned by 90 degrees and moved by (2, 3): p = (2, 4) and (1, 3).
  const std::vector<PointMatch> m = {{{1, 0, 0}, {2, 4, 0}}, {{0, 1, 0}, {1, 3, 0}}};
  Rigid2 t;
  ASSERT_TRUE(FitRigid2(m, {0, 1}, &t));
  EXPECT_NEAR(t.x, 2.0, 1e-12);
  EXPECT_NEAR(t.y, 3.0, 1e-12);
  EXPECT_NEAR(t.theta, M_PI / 2, 1e-12);
}

TEST(FitRigid2, CoincidentPointsFixNoRotation) {
  const std::vector<PointMatch> m = {{{1, 1, 0}, {2, 2, 0}}, {{1, 1, 0}, {2, 2, 0}}};
  Rigid2 t;
  EXPECT_FALSE(FitRigid2(m, {0, 1}, &t));
}

TEST(RansacRigid2, RecoversTheTransformDespiteAThirdOfOutliers) {
  const Rigid2 truth{1.0, -2.0, 0.5};
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  std::vector<PointMatch> m;
  for (int i = 0; i < 60; ++i) {
    const Eigen::Vector3d q(u(gen), u(gen), 1.0);
    m.push_back({q, Transform(truth, q)});
  }
  for (int i = 0; i < 30; ++i) m.push_back({{u(gen), u(gen), 1.0}, {u(gen), u(gen), 1.0}});
  const RigidFit fit = RansacRigid2(m, RansacOptions{});
  ASSERT_TRUE(fit.ok);
  EXPECT_NEAR(fit.transform.x, truth.x, 1e-9);
  EXPECT_NEAR(fit.transform.y, truth.y, 1e-9);
  EXPECT_NEAR(fit.transform.theta, truth.theta, 1e-9);
  // Every true match is an inlier; a random outlier lands within 0.1 m of its image with
  // probability about pi 0.1^2 / 36 each, so a few at most.
  EXPECT_GE(fit.inliers.size(), 60u);
  EXPECT_LE(fit.inliers.size(), 63u);
  EXPECT_NEAR(fit.rms_m, 0.0, 1e-9);
}

TEST(RansacRigid2, CovarianceMatchesTheNoiseOfCentredPoints) {
  // Points centred on the origin with isotropic noise sigma per coordinate: J^T J =
  // diag(n, n, sum |q|^2), so var(x) = var(y) = sigma^2 / n and var(theta) = sigma^2 / sum |q|^2.
  // The estimate sigma^2 from 2n - 3 residual coordinates has relative standard deviation
  // sqrt(2 / (2n - 3)) = 0.07 for n = 200: 0.25 is 3.5 of them.
  const int n = 200;
  const double sigma = 0.01;
  std::mt19937 gen(3);
  std::normal_distribution<double> noise(0.0, sigma);
  std::vector<PointMatch> m;
  double sum_sq = 0.0;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * i / n;
    const Eigen::Vector3d q(2.0 * std::cos(a), 2.0 * std::sin(a), 0.0);
    sum_sq += q.head<2>().squaredNorm();
    m.push_back({q, q + Eigen::Vector3d(noise(gen), noise(gen), 0.0)});
  }
  const RigidFit fit = RansacRigid2(m, RansacOptions{});
  ASSERT_TRUE(fit.ok);
  ASSERT_EQ(fit.inliers.size(), static_cast<std::size_t>(n));  // 0.1 m is 10 sigma
  EXPECT_NEAR(fit.covariance(0, 0) / (sigma * sigma / n), 1.0, 0.25);
  EXPECT_NEAR(fit.covariance(1, 1) / (sigma * sigma / n), 1.0, 0.25);
  EXPECT_NEAR(fit.covariance(2, 2) / (sigma * sigma / sum_sq), 1.0, 0.25);
}

TEST(RansacRigid2, SameSeedSameResult) {
  std::mt19937 gen(11);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  std::vector<PointMatch> m;
  for (int i = 0; i < 40; ++i) m.push_back({{u(gen), u(gen), 0}, {u(gen), u(gen), 0}});
  RansacOptions o;
  o.seed = 5;
  const RigidFit a = RansacRigid2(m, o), b = RansacRigid2(m, o);
  EXPECT_EQ(a.inliers, b.inliers);
  EXPECT_EQ(a.transform.x, b.transform.x);
}

}  // namespace
}  // namespace testbed::loop
