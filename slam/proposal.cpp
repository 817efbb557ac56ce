#include "slam/proposal.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cassert>
#include <cmath>

namespace testbed::slam {

namespace {

// Offsets of the 3 x 3 x 3 lattice: centre, faces, edges, corners; each group in opposite pairs.
constexpr int kOffsets[kMaxProposalSamples][3] = {
    {0, 0, 0},                                                                   // centre
    {1, 0, 0},  {-1, 0, 0},   {0, 1, 0},  {0, -1, 0},  {0, 0, 1},  {0, 0, -1},   // faces
    {1, 1, 0},  {-1, -1, 0},  {1, -1, 0}, {-1, 1, 0},  {1, 0, 1},  {-1, 0, -1},  // edges
    {1, 0, -1}, {-1, 0, 1},   {0, 1, 1},  {0, -1, -1}, {0, 1, -1}, {0, -1, 1},   //
    {1, 1, 1},  {-1, -1, -1}, {1, 1, -1}, {-1, -1, 1}, {1, -1, 1}, {-1, 1, -1},  // corners
    {-1, 1, 1}, {1, -1, -1}};

}  // namespace

std::vector<Pose2> ProposalPoints(const Pose2& center, int k, double step_linear,
                                  double step_angular) {
  assert(k >= 1 && k <= kMaxProposalSamples && k % 2 == 1);
  std::vector<Pose2> points;
  points.reserve(static_cast<std::size_t>(k));
  for (int j = 0; j < k; ++j) {
    points.push_back({center.x + kOffsets[j][0] * step_linear,
                      center.y + kOffsets[j][1] * step_linear,
                      NormalizeAngle(center.theta + kOffsets[j][2] * step_angular)});
  }
  return points;
}

GaussianProposal FitProposal(const std::vector<Pose2>& points,
                             const std::vector<double>& log_weights) {
  assert(!points.empty() && points.size() == log_weights.size());
  const double max_log = *std::max_element(log_weights.begin(), log_weights.end());
  const Pose2& ref = points.front();
  std::vector<double> w(points.size());
  double eta_shifted = 0.0;  // eq. (15) divided by exp(max_log)
  for (std::size_t j = 0; j < points.size(); ++j) {
    w[j] = std::exp(log_weights[j] - max_log);
    eta_shifted += w[j];
  }
  auto offset = [&](const Pose2& p) {
    return Eigen::Vector3d(p.x - ref.x, p.y - ref.y, NormalizeAngle(p.theta - ref.theta));
  };
  Eigen::Vector3d mu = Eigen::Vector3d::Zero();  // eq. (13), relative to ref
  for (std::size_t j = 0; j < points.size(); ++j) mu += w[j] * offset(points[j]);
  mu /= eta_shifted;
  Eigen::Matrix3d sigma = Eigen::Matrix3d::Zero();  // eq. (14)
  for (std::size_t j = 0; j < points.size(); ++j) {
    const Eigen::Vector3d d = offset(points[j]) - mu;
    sigma += w[j] * d * d.transpose();
  }
  sigma /= eta_shifted;
  GaussianProposal out;
  out.mean = {ref.x + mu[0], ref.y + mu[1], NormalizeAngle(ref.theta + mu[2])};
  out.covariance = sigma;
  out.log_eta = max_log + std::log(eta_shifted);
  return out;
}

Pose2 SampleProposal(const GaussianProposal& proposal, double min_sigma_linear,
                     double min_sigma_angular, RandomStream& rng, double scale) {
  Eigen::Matrix3d cov = proposal.covariance;
  if (scale != 1.0) cov *= scale * scale;  // 1: the paper's draw, bit for bit
  cov(0, 0) += min_sigma_linear * min_sigma_linear;
  cov(1, 1) += min_sigma_linear * min_sigma_linear;
  cov(2, 2) += min_sigma_angular * min_sigma_angular;
  const Eigen::LLT<Eigen::Matrix3d> llt(cov);
  const double n0 = rng.Gaussian(), n1 = rng.Gaussian(), n2 = rng.Gaussian();
  const Eigen::Vector3d d = llt.matrixL() * Eigen::Vector3d(n0, n1, n2);
  return {proposal.mean.x + d[0], proposal.mean.y + d[1],
          NormalizeAngle(proposal.mean.theta + d[2])};
}

}  // namespace testbed::slam
