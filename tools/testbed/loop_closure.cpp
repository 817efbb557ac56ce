#include "tools/testbed/loop_closure.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

namespace testbed::cli {
namespace {

using SteadyClock = std::chrono::steady_clock;

// The mount's optical frame in the base frame: p_base = R_body * M * p_optical + t, M taking the
// optical axes (x right, y down, z forward) to the body's (x forward, y left, z up).
loop::CameraExtrinsics Extrinsics(const hal::CameraMount& mount) {
  double r[9];
  hal::CameraMountRotation(mount, r);
  Eigen::Matrix3d body;
  body << r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8];
  Eigen::Matrix3d optical_to_body;
  optical_to_body << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  loop::CameraExtrinsics e;
  e.rotation = body * optical_to_body;
  e.translation = {mount.x, mount.y, mount.z};
  return e;
}

std::string Fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, std::isfinite(v) ? v : 0.0);
  return buf;
}

}  // namespace

LoopClosure::LoopClosure(const hal::CameraMount& mount, const LoopClosureOptions& options)
    : options_(options), mount_(mount) {}

void LoopClosure::OnKeyframe(const hal::ScanReading& reading, slam::RbpfSlam* slam) {
  const SteadyClock::time_point t0 = SteadyClock::now();
  const hal::DepthFrame& depth = *reading.keyframe_depth;
  const hal::ColorFrame& color = *reading.keyframe_color;
  if (last_odometry_) {
    const slam::Pose2 step = slam::Between(*last_odometry_, reading.odometry.pose);
    travelled_m_ += std::hypot(step.x, step.y);
  }
  last_odometry_ = reading.odometry.pose;
  ++keyframes_;
  const hal::CameraIntrinsics& k = depth.intrinsics;
  if (color.rgb.empty() || color.width != k.width || color.height != k.height ||
      depth.depth_m.size() != static_cast<std::size_t>(k.width) * k.height) {
    ++without_color_;  // no registered color stream: nothing to recognise
    return;
  }
  if (!places_) {
    places_ = std::make_unique<loop::PlaceRecognizer>(
        options_.places, loop::PinholeCamera{k.fx, k.fy, k.cx, k.cy}, Extrinsics(mount_));
  }
  // The Mats wrap the frames' buffers (read only).
  loop::RgbdFrame frame;
  frame.stamp_ns = depth.stamp_ns;
  frame.rgb = cv::Mat(k.height, k.width, CV_8UC3, const_cast<std::uint8_t*>(color.rgb.data()));
  frame.depth = cv::Mat(k.height, k.width, CV_32FC1, const_cast<float*>(depth.depth_m.data()));
  const loop::PlaceQuery q = places_->AddKeyframe(frame, travelled_m_);
  truth_.push_back(reading.ground_truth);
  opportunity_.push_back(HadOpportunity(q.keyframe));
  features_ += q.features;
  compared_ += q.compared;
  candidates_ += q.candidates;
  if (q.found) {
    LoopEvent e;
    e.keyframe_stamp_ns = q.match.keyframe_stamp_ns;
    e.query_stamp_ns = q.match.query_stamp_ns;
    e.query_keyframe = q.keyframe;
    e.matches = q.match.matches;
    e.inliers = q.match.inliers;
    e.relative = {q.match.relative.x, q.match.relative.y, q.match.relative.theta};
    slam::LoopObservation z;
    z.from_stamp_ns = q.match.keyframe_stamp_ns;
    z.to_stamp_ns = reading.scan.stamp_ns;
    z.relative = e.relative;
    z.covariance = q.match.covariance;
    e.outcome = slam->AddLoopObservation(z);
    Score(&e, q.match.keyframe, q.keyframe);
    events_.push_back(e);
  }
  seconds_ += std::chrono::duration<double>(SteadyClock::now() - t0).count();
}

void LoopClosure::Score(LoopEvent* e, int old_keyframe, int new_keyframe) const {
  const std::optional<slam::Pose2>& a = truth_[static_cast<std::size_t>(old_keyframe)];
  const std::optional<slam::Pose2>& b = truth_[static_cast<std::size_t>(new_keyframe)];
  if (!a || !b) return;
  const slam::Pose2 truth = slam::Between(*a, *b);
  e->scored = true;
  e->error_m = std::hypot(e->relative.x - truth.x, e->relative.y - truth.y);
  e->error_rad = std::abs(slam::NormalizeAngle(e->relative.theta - truth.theta));
  e->correct =
      e->error_m <= options_.correct_within_m && e->error_rad <= options_.correct_within_rad;
}

bool LoopClosure::HadOpportunity(int new_keyframe) const {
  const std::optional<slam::Pose2>& b = truth_[static_cast<std::size_t>(new_keyframe)];
  if (!b) return false;
  const std::vector<loop::Keyframe>& kf = places_->keyframes();
  const double travelled = kf[static_cast<std::size_t>(new_keyframe)].travelled_m;
  for (int i = 0; i < new_keyframe; ++i) {
    const std::optional<slam::Pose2>& a = truth_[static_cast<std::size_t>(i)];
    const double behind = travelled - kf[static_cast<std::size_t>(i)].travelled_m;
    if (!a || behind < options_.places.min_travel_m) continue;
    if (std::hypot(a->x - b->x, a->y - b->y) <= options_.opportunity_within_m &&
        std::abs(slam::NormalizeAngle(a->theta - b->theta)) <= options_.opportunity_within_rad) {
      return true;
    }
  }
  return false;
}

LoopClosure::Counts LoopClosure::Tally() const {
  Counts c;
  std::vector<char> recalled(opportunity_.size(), 0);
  for (char o : opportunity_) c.opportunities += o;
  for (const LoopEvent& e : events_) {
    const bool accepted = e.outcome.used();  // weighing the particles or correcting the path
    c.accepted += accepted;
    c.pending += e.outcome.status == slam::LoopOutcome::Status::kPending;
    c.corrected += e.outcome.status == slam::LoopOutcome::Status::kCorrected;
    c.implausible += e.outcome.status == slam::LoopOutcome::Status::kImplausible;
    if (!e.scored) continue;
    ++c.scored;
    c.verified_correct += e.correct;
    if (accepted) {
      ++c.accepted_scored;
      c.accepted_correct += e.correct;
      if (e.correct && opportunity_[static_cast<std::size_t>(e.query_keyframe)])
        recalled[static_cast<std::size_t>(e.query_keyframe)] = 1;
    }
  }
  for (char r : recalled) c.recalled += r;
  return c;
}

std::string LoopClosure::MetricsJson() const {
  const Counts c = Tally();
  const long verified = static_cast<long>(events_.size());
  std::string s =
      ",\n  \"loop_closure\": {\"keyframes\": " + std::to_string(keyframes_) +
      ", \"keyframes_without_color\": " + std::to_string(without_color_) +
      ", \"features_per_keyframe\": " +
      Fixed(keyframes_ > 0 ? static_cast<double>(features_) / keyframes_ : 0.0, 1) +
      ", \"compared\": " + std::to_string(compared_) +
      ", \"candidates\": " + std::to_string(candidates_) +
      ", \"verified\": " + std::to_string(verified) +
      ", \"accepted\": " + std::to_string(c.accepted) +
      ", \"corrections\": " + std::to_string(c.corrected) +
      ", \"pending\": " + std::to_string(c.pending) +
      ", \"rejected_implausible\": " + std::to_string(c.implausible) +
      ", \"rejected_other\": " + std::to_string(verified - c.accepted - c.pending - c.implausible) +
      ", \"ms_per_keyframe\": " + Fixed(keyframes_ > 0 ? 1e3 * seconds_ / keyframes_ : 0.0, 2);
  if (!truth_.empty() && truth_.front()) {
    const auto ratio = [](long a, long b) {
      return b > 0 ? Fixed(static_cast<double>(a) / b, 3) : "null";
    };
    s += ", \"truth\": {\"verified_correct\": " + std::to_string(c.verified_correct) +
         ", \"accepted_correct\": " + std::to_string(c.accepted_correct) +
         ", \"opportunities\": " + std::to_string(c.opportunities) +
         ", \"opportunities_closed\": " + std::to_string(c.recalled) +
         ", \"precision_verified\": " + ratio(c.verified_correct, c.scored) +
         ", \"precision_accepted\": " + ratio(c.accepted_correct, c.accepted_scored) +
         ", \"recall_accepted\": " + ratio(c.recalled, c.opportunities) + "}";
  }
  return s + "}";
}

std::string LoopClosure::Csv() const {
  std::string s =
      "keyframe_stamp_ns,query_stamp_ns,matches,inliers,x_m,y_m,theta_rad,status,"
      "min_mahalanobis_sq,path_mahalanobis_sq,consistent_particles,n_eff_before,n_eff_after,"
      "true_loop,error_m,error_rad\n";
  for (const LoopEvent& e : events_) {
    char row[512];
    std::snprintf(row, sizeof row, "%lld,%lld,%d,%d,%.4f,%.4f,%.5f,%s,%.3f,%.3f,%d,%.3f,%.3f,",
                  static_cast<long long>(e.keyframe_stamp_ns),
                  static_cast<long long>(e.query_stamp_ns), e.matches, e.inliers, e.relative.x,
                  e.relative.y, e.relative.theta, slam::LoopStatusName(e.outcome.status),
                  e.outcome.min_mahalanobis_sq, e.outcome.path_mahalanobis_sq,
                  e.outcome.consistent_particles, e.outcome.n_eff_before, e.outcome.n_eff_after);
    s += row;
    if (e.scored) {
      std::snprintf(row, sizeof row, "%s,%.4f,%.5f\n", e.correct ? "yes" : "no", e.error_m,
                    e.error_rad);
      s += row;
    } else {
      s += ",,\n";
    }
  }
  return s;
}

bool LoopClosure::Scored(long* true_loops, long* false_loops) const {
  const Counts c = Tally();
  *true_loops = c.accepted_correct;
  *false_loops = c.accepted_scored - c.accepted_correct;
  return !truth_.empty() && truth_.front();
}

std::string LoopClosure::Summary() const {
  const Counts c = Tally();
  std::string s = "loops: " + std::to_string(keyframes_) + " keyframes, " +
                  std::to_string(events_.size()) + " verified, " + std::to_string(c.accepted) +
                  " accepted (" + std::to_string(c.corrected) + " path corrections), " +
                  std::to_string(c.pending) + " pending, " + std::to_string(c.implausible) +
                  " implausible";
  if (c.scored > 0) {
    s += "; true: " + std::to_string(c.verified_correct) + " of the verified, " +
         std::to_string(c.accepted_correct) + " of the accepted; " + std::to_string(c.recalled) +
         " of " + std::to_string(c.opportunities) + " chances taken";
  }
  return s;
}

}  // namespace testbed::cli
