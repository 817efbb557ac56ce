// Wheel-only dead reckoning from 16-bit encoder samples with a profile's nominal geometry: the
// reference odometry the simulation's tests and `testbed simulate` compare with ground truth,
// integrated by hal's odometry (hal/odometry.hpp) with the gyro off.
#pragma once

#include <vector>

#include "hal/odometry.hpp"
#include "hal/sensor_data.hpp"
#include "sim/robot_profile.hpp"
#include "slam/sensor_data.hpp"

namespace testbed::sim {

/// Integrates the samples from `start` (the pose at samples[0]) with hal::WheelOdometry, wheels
/// only (no gyro), the profile's geometry: the mapping pipeline's own integrator. One pose per
/// sample (none when a sample is out of order: an error for the caller's data).
std::vector<slam::StampedPose> IntegrateWheelOdometry(
    const std::vector<hal::WheelEncoderSample>& samples, const RobotProfile& profile,
    const slam::Pose2& start = {});

}  // namespace testbed::sim
