// What the odometry and the scan conversion need to know about the robot's body: the wheels and
// where the camera sits on the base. A plain struct with no parser (hal/robot_config.hpp reads it
// from a robot file), so the mapping loop does not pull in the config reader.
#pragma once

#include "hal/depth_to_scan.hpp"
#include "hal/odometry.hpp"

namespace testbed::hal {

/// The robot's body: wheel geometry (hal/odometry.hpp) and camera mount (hal/depth_to_scan.hpp).
struct RobotGeometry {
  WheelGeometry wheels;
  CameraMount camera;
};

}  // namespace testbed::hal
