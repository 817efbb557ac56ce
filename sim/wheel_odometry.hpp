// Wheel-only dead reckoning from 16-bit encoder samples with a profile's nominal geometry: the
// reference odometry the simulation's tests and `testbed simulate` compare with ground truth. (The
// mapping pipeline's odometry, with gyro fusion, lives in hal/.)
#pragma once

#include <vector>

#include "hal/odometry.hpp"
#include "hal/sensor_data.hpp"
#include "sim/robot_profile.hpp"
#include "slam/sensor_data.hpp"

namespace testbed::sim {

/// Integrates the samples from `start` (the pose at samples[0]): per sample, wheel travel s = ticks
/// (16-bit difference, wrap-safe) x 2 pi r / ticks_per_rev, delta_s = (s_l + s_r) / 2, delta_theta
/// = (s_r - s_l) / L, position advanced along the mid-step heading. One pose per sample.
std::vector<slam::StampedPose> IntegrateWheelOdometry(
    const std::vector<hal::WheelEncoderSample>& samples, const RobotProfile& profile,
    const slam::Pose2& start = {});

using hal::TickDelta;  // the 16-bit wrap-safe counter difference, one definition (hal/odometry.hpp)

}  // namespace testbed::sim
