// The improved proposal, eq. (12)-(16): K poses around the scan-matched pose, each weighted by
// p(z | m, x_j) * p(x_j | x_(k-1), u); their weighted mean and covariance form a Gaussian from
// which the particle's new pose is drawn; the sum of the weights, eta, updates the particle's
// weight (eq. (17)).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "slam/pose2.hpp"
#include "slam/random.hpp"

namespace testbed::slam {

/// The largest K: the 3 x 3 x 3 lattice of offsets (x, y, theta) around the matched pose.
constexpr int kMaxProposalSamples = 27;

/// The improved proposal's lattice and floor (RbpfOptions::proposal, keys proposal_*).
struct ProposalOptions {
  int samples = 7;                   ///< K poses around the matched pose: odd, in [1, 27]
  double step_linear = 0.02;         ///< metres: offset of the K poses in x and y
  double step_angular = 0.01;        ///< radians: offset of the K poses in theta
  double min_sigma_linear = 0.005;   ///< metres: added to the fitted Gaussian's x, y sigma
  double min_sigma_angular = 0.002;  ///< radians: added to the fitted Gaussian's theta sigma
  /// In (0, 1]: eq. (16) draws from the fitted Gaussian with its standard deviations times this
  /// (the covariance times its square), the floors above then added. 1 is the paper's proposal.
  double sample_scale = 1.0;
};

/// The K poses of eq. (13)-(15) around `center`: the centre, then the lattice's offsets ordered
/// faces (6), edges (12), corners (8), in opposite pairs, so any odd K is point-symmetric about the
/// centre. Offsets are `step_linear` metres in x and y and `step_angular` radians (map frame).
/// K must be odd and in [1, kMaxProposalSamples].
std::vector<Pose2> ProposalPoints(const Pose2& center, int k, double step_linear,
                                  double step_angular);

struct GaussianProposal {
  Pose2 mean;                                            ///< mu, eq. (13)
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  ///< Sigma, eq. (14), (x, y, theta)
  double log_eta = 0.0;                                  ///< log eta, eq. (15)
};

/// Eq. (13)-(15) from the poses x_j and their log weights log(p(z | m, x_j) p(x_j | x_(k-1), u)).
/// Computed in log space (shifted by the largest weight) and with angles taken relative to
/// points[0], so neither underflow nor the +-pi wrap distorts the result.
GaussianProposal FitProposal(const std::vector<Pose2>& points,
                             const std::vector<double>& log_weights);

/// Eq. (16): x ~ N(mu, scale^2 Sigma + floors). `min_sigma_linear` / `min_sigma_angular` are added
/// to the diagonal (as variances of those deviations) so a degenerate fit (one point dominating)
/// still yields a proper Gaussian; `scale` is ProposalOptions::sample_scale (1: N(mu, Sigma)).
Pose2 SampleProposal(const GaussianProposal& proposal, double min_sigma_linear,
                     double min_sigma_angular, RandomStream& rng, double scale = 1.0);

}  // namespace testbed::slam
