// Place recognition over keyframes (docs/LOOP_CLOSURE.md): each new keyframe is matched against
// the older ones by ORB descriptor (Hamming distance, Lowe's ratio test), the best-matching
// candidates are verified geometrically with their 3-D points (two-point RANSAC for a planar rigid
// transform, heights compared), and a verified candidate gives the relative pose of the new
// keyframe in the old one's base frame with its covariance. What the filter does with it is
// slam::RbpfSlam::AddLoopObservation's business: this library never sees a particle.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "loop/keyframe.hpp"
#include "loop/rigid_transform_2d.hpp"

namespace testbed::loop {

struct PlaceRecognitionOptions {
  KeyframeOptions keyframe;
  /// m of travelled path (the caller's odometry) an old keyframe must lie behind the new one: the
  /// keyframes just passed look alike and say nothing about a loop.
  double min_travel_m = 8.0;
  double ratio = 0.8;    ///< Lowe's ratio test on the two nearest descriptors
  int max_hamming = 64;  ///< bits of 256: a nearer match only
  int min_matches = 25;  ///< descriptor matches a candidate needs to be verified
  int candidates = 3;    ///< the best-matching keyframes verified per query
  int min_inliers = 20;  ///< RANSAC inliers a verified loop needs
  /// m: a matched point's height may differ this much in the two frames (a planar robot sees a
  /// point at the same height from anywhere; a wrong match rarely is).
  double max_height_difference_m = 0.1;
  RansacOptions ransac;
  /// Added to the fit's covariance (m, m, rad, as standard deviations): the fit's own spread
  /// ignores errors common to all points (calibration, extrinsics, depth bias).
  double sigma_floor_xy_m = 0.05;
  double sigma_floor_theta_rad = 0.026;  // 1.5 degrees
};

/// A verified loop: the new keyframe (`query`) seen from the old one (`keyframe`).
struct PlaceMatch {
  int keyframe = -1;  ///< index of the old keyframe
  std::int64_t keyframe_stamp_ns = 0;
  std::int64_t query_stamp_ns = 0;
  int matches = 0;  ///< descriptor matches (ratio test, heights agree)
  int inliers = 0;  ///< RANSAC inliers
  double rms_m = 0.0;
  /// Pose of the query's base frame in the old keyframe's base frame (x, y m; theta rad).
  Rigid2 relative;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  ///< of (x, y, theta), floors added
};

/// What one AddKeyframe did.
struct PlaceQuery {
  int keyframe = -1;   ///< index the new keyframe got
  int features = 0;    ///< its features with a 3-D point
  int compared = 0;    ///< old keyframes far enough behind to be compared
  int candidates = 0;  ///< of those, with at least min_matches matches (verified)
  bool found = false;  ///< a candidate passed verification: `match` holds the best one
  PlaceMatch match;
};

class PlaceRecognizer {
 public:
  PlaceRecognizer(const PlaceRecognitionOptions& options, const PinholeCamera& camera,
                  const CameraExtrinsics& extrinsics);

  /// Extracts the frame's keyframe, looks for a loop against the older keyframes (those at least
  /// min_travel_m of path behind `travelled_m`), then stores it.
  PlaceQuery AddKeyframe(const RgbdFrame& frame, double travelled_m);

  const std::vector<Keyframe>& keyframes() const { return keyframes_; }
  const PlaceRecognitionOptions& options() const { return options_; }

 private:
  // The matches of `query` in keyframe `old` (ratio test and heights), as point pairs.
  std::vector<PointMatch> Match(const Keyframe& query, const Keyframe& old) const;
  bool Verify(const std::vector<PointMatch>& matches, std::uint64_t seed, PlaceMatch* out) const;

  const PlaceRecognitionOptions options_;
  const PinholeCamera camera_;
  const CameraExtrinsics extrinsics_;
  std::vector<Keyframe> keyframes_;
};

}  // namespace testbed::loop
