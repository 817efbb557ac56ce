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

std::vector<StampedPose> DistributeLoopCorrection(const std::vector<StampedPose>& path,
                                                  std::size_t from, const Pose2& target) {
  assert(from < path.size());
  std::vector<StampedPose> out = path;
  const std::size_t last = path.size() - 1;
  if (from == last) {
    out[last].pose = target;
    return out;
  }
  // C: p -> R(angle) (p - pivot) + pivot + shift, taking the last pose to the target.
  const Pose2& end = path[last].pose;
  const double angle = NormalizeAngle(target.theta - end.theta);
  const double px = path[from].pose.x, py = path[from].pose.y;
  const double ca = std::cos(angle), sa = std::sin(angle);
  const double shift_x = target.x - (ca * (end.x - px) - sa * (end.y - py) + px);
  const double shift_y = target.y - (sa * (end.x - px) + ca * (end.y - py) + py);
  std::vector<double> s(path.size(), 0.0);  // path length from `from`
  for (std::size_t j = from + 1; j <= last; ++j) {
    s[j] = s[j - 1] +
           std::hypot(path[j].pose.x - path[j - 1].pose.x, path[j].pose.y - path[j - 1].pose.y);
  }
  for (std::size_t j = from + 1; j <= last; ++j) {
    const double f = s[last] > 0.0 ? s[j] / s[last] : static_cast<double>(j - from) / (last - from);
    const double a = f * angle, c = std::cos(a), sn = std::sin(a);
    const Pose2& p = path[j].pose;
    out[j].pose = {c * (p.x - px) - sn * (p.y - py) + px + f * shift_x,
                   sn * (p.x - px) + c * (p.y - py) + py + f * shift_y,
                   NormalizeAngle(p.theta + a)};
  }
  out[last].pose = target;  // exactly, whatever the rounding
  return out;
}

}  // namespace testbed::slam
