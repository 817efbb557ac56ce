#include "slam/loop_correction.hpp"

#include <cassert>
#include <cmath>

namespace testbed::slam {

Eigen::Matrix3d PathRelativeCovariance(const std::vector<StampedPose>& path, std::size_t from,
                                       const MotionModel& motion) {
  assert(from < path.size());
  Eigen::Matrix3d sigma = Eigen::Matrix3d::Zero();
  Pose2 r;  // Between(path[from], path[j])
  for (std::size_t j = from; j + 1 < path.size(); ++j) {
    const Pose2 step = Between(path[j].pose, path[j + 1].pose);
    const double c = std::cos(r.theta), s = std::sin(r.theta);
    Eigen::Matrix3d j1 = Eigen::Matrix3d::Identity();  // d(r * step) / dr
    j1(0, 2) = -s * step.x - c * step.y;
    j1(1, 2) = c * step.x - s * step.y;
    Eigen::Matrix3d j2 = Eigen::Matrix3d::Identity();  // d(r * step) / dstep
    j2(0, 0) = c;
    j2(0, 1) = -s;
    j2(1, 0) = s;
    j2(1, 1) = c;
    const Eigen::Matrix3d q =
        motion.RelativeCovariance(DecomposeMotion(path[j].pose, path[j + 1].pose));
    sigma = j1 * sigma * j1.transpose() + j2 * q * j2.transpose();
    r = Compose(r, step);
  }
  return sigma;
}

}  // namespace testbed::slam
