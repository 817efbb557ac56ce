#include "loop/place_recognizer.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/core/hal/hal.hpp>
#include <utility>

namespace testbed::loop {
namespace {

// The two smallest Hamming distances from descriptor row `a` to the rows of `pool`.
void TwoNearest(const cv::Mat& a, const cv::Mat& pool, int* best_row, int* best, int* second) {
  *best = *second = 1 << 20;
  *best_row = -1;
  for (int r = 0; r < pool.rows; ++r) {
    const int d = cv::hal::normHamming(a.ptr<uchar>(0), pool.ptr<uchar>(r), a.cols);
    if (d < *best) {
      *second = *best;
      *best = d;
      *best_row = r;
    } else if (d < *second) {
      *second = d;
    }
  }
}

}  // namespace

PlaceRecognizer::PlaceRecognizer(const PlaceRecognitionOptions& options,
                                 const PinholeCamera& camera, const CameraExtrinsics& extrinsics)
    : options_(options), camera_(camera), extrinsics_(extrinsics) {}

std::vector<PointMatch> PlaceRecognizer::Match(const Keyframe& query, const Keyframe& old) const {
  std::vector<PointMatch> out;
  for (int i = 0; i < query.descriptors.rows; ++i) {
    int row = -1, best = 0, second = 0;
    TwoNearest(query.descriptors.row(i), old.descriptors, &row, &best, &second);
    if (row < 0 || best > options_.max_hamming || best >= options_.ratio * second) continue;
    const Eigen::Vector3d& q = query.points[static_cast<std::size_t>(i)];
    const Eigen::Vector3d& p = old.points[static_cast<std::size_t>(row)];
    if (std::abs(q.z() - p.z()) > options_.max_height_difference_m) continue;
    out.push_back({q, p});
  }
  return out;
}

bool PlaceRecognizer::Verify(const std::vector<PointMatch>& matches, std::uint64_t seed,
                             PlaceMatch* out) const {
  RansacOptions ransac = options_.ransac;
  ransac.seed = seed;
  const RigidFit fit = RansacRigid2(matches, ransac);
  if (!fit.ok || static_cast<int>(fit.inliers.size()) < options_.min_inliers) return false;
  out->matches = static_cast<int>(matches.size());
  out->inliers = static_cast<int>(fit.inliers.size());
  out->rms_m = fit.rms_m;
  out->relative = fit.transform;
  const double sxy = options_.sigma_floor_xy_m, st = options_.sigma_floor_theta_rad;
  out->covariance = fit.covariance;
  out->covariance(0, 0) += sxy * sxy;
  out->covariance(1, 1) += sxy * sxy;
  out->covariance(2, 2) += st * st;
  return true;
}

PlaceQuery PlaceRecognizer::AddKeyframe(const RgbdFrame& frame, double travelled_m) {
  PlaceQuery result;
  Keyframe kf = ExtractKeyframe(frame, camera_, extrinsics_, options_.keyframe);
  kf.travelled_m = travelled_m;
  result.keyframe = static_cast<int>(keyframes_.size());
  result.features = kf.descriptors.rows;
  // Retrieval: every keyframe far enough behind, ranked by its number of matches.
  std::vector<std::pair<int, int>> ranked;  // (-matches, keyframe): best first, ties by age
  std::vector<std::vector<PointMatch>> matched(keyframes_.size());
  for (std::size_t k = 0; k < keyframes_.size() && kf.descriptors.rows > 0; ++k) {
    const Keyframe& old = keyframes_[k];
    if (travelled_m - old.travelled_m < options_.min_travel_m || old.descriptors.empty()) continue;
    ++result.compared;
    matched[k] = Match(kf, old);
    const int n = static_cast<int>(matched[k].size());
    if (n >= options_.min_matches) ranked.push_back({-n, static_cast<int>(k)});
  }
  std::sort(ranked.begin(), ranked.end());
  if (static_cast<int>(ranked.size()) > options_.candidates) ranked.resize(options_.candidates);
  result.candidates = static_cast<int>(ranked.size());
  for (const auto& [neg_matches, k] : ranked) {
    PlaceMatch m;
    const std::uint64_t seed = options_.ransac.seed ^
                               (static_cast<std::uint64_t>(result.keyframe) << 20) ^
                               static_cast<std::uint64_t>(k);
    if (!Verify(matched[static_cast<std::size_t>(k)], seed, &m)) continue;
    if (result.found && m.inliers <= result.match.inliers) continue;
    m.keyframe = k;
    m.keyframe_stamp_ns = keyframes_[static_cast<std::size_t>(k)].stamp_ns;
    m.query_stamp_ns = kf.stamp_ns;
    result.match = m;
    result.found = true;
  }
  keyframes_.push_back(std::move(kf));
  return result;
}

}  // namespace testbed::loop
