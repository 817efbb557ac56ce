// The planar rigid transform between two sets of matched points, robustly: RANSAC over two-point
// samples, a least-squares refit on the inliers, and the covariance of the result. The geometric
// verification of a place-recognition candidate (loop/place_recognizer.hpp) and nothing visual:
// Eigen only, hand-checkable (loop/rigid_transform_2d_test.cpp).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace testbed::loop {

/// A planar rigid transform T: p = R(theta) q + (x, y). Used as "the pose of frame q in frame p".
struct Rigid2 {
  double x = 0.0;      ///< m
  double y = 0.0;      ///< m
  double theta = 0.0;  ///< rad, in [-pi, pi)
};

/// A 3-D point seen in two frames: `q` in the newer (query) frame, `p` in the older one, both base
/// frames (x forward, y left, z up, m). z takes no part in the fit; the caller compares heights.
struct PointMatch {
  Eigen::Vector3d q;
  Eigen::Vector3d p;
};

struct RansacOptions {
  int iterations = 300;          ///< two-point samples drawn
  double inlier_distance = 0.1;  ///< m: |p - T q| in the plane below which a match is an inlier
  /// m: two sample points closer than this in either frame give no usable rotation (skipped).
  double min_sample_separation = 0.3;
  std::uint64_t seed = 1;  ///< the sampler's stream (same seed, same matches: same result)
};

struct RigidFit {
  bool ok = false;
  Rigid2 transform;
  std::vector<int> inliers;  ///< indices into the matches, ascending
  double rms_m = 0.0;        ///< root mean square planar residual of the inliers, m
  /// Covariance of (x, y, theta) (m^2, m rad, rad^2): sigma^2 (J^T J)^-1 of the least-squares fit
  /// on the inliers, sigma^2 the residual variance per coordinate; zero when !ok.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};

/// Least squares (Kabsch in the plane, closed form): the T minimising sum |p_i - T q_i|^2 over
/// `indices` (at least two, not all coincident). False when the points do not fix a rotation.
bool FitRigid2(const std::vector<PointMatch>& matches, const std::vector<int>& indices,
               Rigid2* transform);

/// RANSAC: the two-point sample with the most inliers, refit on its inliers until the inlier set
/// stops changing (at most 5 rounds), with the covariance of the final fit. ok = false when fewer
/// than two matches or no sample fixes a rotation.
RigidFit RansacRigid2(const std::vector<PointMatch>& matches, const RansacOptions& options);

}  // namespace testbed::loop
