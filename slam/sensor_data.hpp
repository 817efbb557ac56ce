// Plain sensor data the SLAM library consumes. Every timestamp in the project is an integer count
// of nanoseconds (`stamp_ns`) on the robot clock (simulated clock, device clock mapped to it, or
// log time).
#pragma once

#include <cstdint>
#include <vector>

#include "slam/pose2.hpp"

namespace testbed::slam {

/// A planar range scan with uniformly spaced beams, counter-clockwise, in the sensor frame.
/// Beam i points at angle_min + i * angle_increment (radians) from the sensor's +x axis.
/// Range values follow ROS REP 117:
///   finite in [range_min, range_max]  a return at that range (metres);
///   +infinity                          no return within range_max (free space up to it);
///   -infinity                          an object closer than range_min (no usable information);
///   NaN                                an erroneous or missing measurement (no information).
struct LaserScan {
  std::int64_t stamp_ns = 0;
  double angle_min = 0.0;        ///< radians
  double angle_increment = 0.0;  ///< radians, > 0
  double range_min = 0.0;        ///< metres
  double range_max = 0.0;        ///< metres: the sensor's maximum range
  Pose2 sensor_pose;             ///< pose of the sensor frame in the base frame
  std::vector<float> ranges;     ///< metres, size = number of beams
};

/// Cumulative wheel (or wheel + gyro) odometry: the base pose in the odometry frame. Only
/// differences between consecutive readings are used (the motion model, eq. (1)-(4)), so the
/// frame's origin is free.
struct OdometryReading {
  std::int64_t stamp_ns = 0;
  Pose2 pose;
};

/// A pose with its timestamp (trajectories, ground truth).
struct StampedPose {
  std::int64_t stamp_ns = 0;
  Pose2 pose;
};

}  // namespace testbed::slam
