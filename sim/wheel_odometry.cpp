#include "sim/wheel_odometry.hpp"

namespace testbed::sim {

std::vector<slam::StampedPose> IntegrateWheelOdometry(
    const std::vector<hal::WheelEncoderSample>& samples, const RobotProfile& profile,
    const slam::Pose2& start) {
  hal::OdometryOptions options;
  options.use_gyro = false;
  hal::WheelOdometry odometry(WheelGeometryOf(profile), options);
  std::vector<slam::StampedPose> out;
  for (const hal::WheelEncoderSample& s : samples) {
    if (!odometry.AddEncoders(s)) return {};
    out.push_back({s.stamp_ns, slam::Compose(start, odometry.Latest().pose)});
  }
  return out;
}

}  // namespace testbed::sim
