// The rules of a robot file across its sections, checked once every entry is in its field
// (hal/robot_config.cpp): internal to the robot-file reader.
#pragma once

#include <set>
#include <string>
#include <vector>

#include "hal/robot_config.hpp"

namespace testbed::hal::rules {

/// Every device named; replay all-or-nothing (one recording feeds every device) and its file
/// given; the gyro with the device that carries it; a sim section only with a sim device.
bool CheckDevices(const RobotConfig& c, const std::vector<ConfigEntry>& entries,
                  const std::set<std::string>& sections_used, std::string* error);

/// A geometry section states all its required keys; the odometry, scan and slam options are in
/// range (the message points at the offending key's line when the file or a --set gave it).
bool CheckGeometryAndOptions(const RobotConfig& c, const std::vector<ConfigEntry>& entries,
                             const std::set<std::string>& geometry_keys, std::string* error);

}  // namespace testbed::hal::rules
