// Trajectory text files: one pose a line, `t x y theta` (t seconds, x y metres, theta radians), '#'
// comments and blank lines allowed. trajectory.txt, groundtruth.txt and odometry.txt use it.
#pragma once

#include <string>
#include <vector>

#include "slam/sensor_data.hpp"

namespace testbed::hal {

/// Formats `poses` as trajectory text (exact: the stamps and values read back bit for bit).
std::string FormatTrajectory(const std::vector<slam::StampedPose>& poses);

/// Writes `poses` to `path` atomically. Returns false with `*error` on failure.
bool WriteTrajectory(const std::string& path, const std::vector<slam::StampedPose>& poses,
                     std::string* error);

/// Formats `poses` in the TUM RGB-D format (`timestamp tx ty tz qx qy qz qw` a line, seconds and
/// metres, the heading as a unit quaternion about +z, tz = qx = qy = 0), which evo and the TUM
/// tools read: stamps with 9 decimals (exact ns), positions and quaternions to 1e-9.
std::string FormatTrajectoryTum(const std::vector<slam::StampedPose>& poses);

/// Writes `poses` in the TUM format to `path` atomically. Returns false with `*error` on failure.
bool WriteTrajectoryTum(const std::string& path, const std::vector<slam::StampedPose>& poses,
                        std::string* error);

/// Reads a trajectory file. Any malformed line is an error "path:line: expected ...".
bool ReadTrajectory(const std::string& path, std::vector<slam::StampedPose>* poses,
                    std::string* error);

}  // namespace testbed::hal
