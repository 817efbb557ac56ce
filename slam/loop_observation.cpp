#include "slam/loop_observation.hpp"

namespace testbed::slam {

const char* LoopStatusName(LoopOutcome::Status status) {
  switch (status) {
    case LoopOutcome::Status::kAccepted:
      return "accepted";
    case LoopOutcome::Status::kDisabled:
      return "disabled";
    case LoopOutcome::Status::kUnknownScan:
      return "unknown scan";
    case LoopOutcome::Status::kBadCovariance:
      return "bad covariance";
    case LoopOutcome::Status::kImplausible:
      return "implausible";
    case LoopOutcome::Status::kPending:
      return "pending";
    case LoopOutcome::Status::kCorrected:
      return "corrected";
  }
  return "?";
}

double LoopMahalanobisSq(const Pose2& from, const Pose2& to, const Pose2& observed,
                         const Eigen::Matrix3d& information) {
  const Pose2 predicted = Between(from, to);  // eq. (L1)
  const Eigen::Vector3d e(observed.x - predicted.x, observed.y - predicted.y,
                          NormalizeAngle(observed.theta - predicted.theta));
  return e.dot(information * e);  // eq. (L2)
}

}  // namespace testbed::slam
