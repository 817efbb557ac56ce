// Named SLAM option sets, one per sensor class, in one place: a robot file names one
// (`slam: {profile: depth-camera}`) and sets only what differs from it. Each starts from the
// library's defaults (slam/rbpf_options.hpp), which are the lidar's.
#pragma once

#include <string>
#include <vector>

#include "slam/rbpf_options.hpp"

namespace testbed::slam {

/// `*options` = the profile `name`'s options; false (options unchanged) for an unknown name.
///   lidar         RbpfOptions{}: a 180-degree, 80 m laser (the CARMEN logs, docs/ROBUSTNESS.md).
///   depth-camera  the virtual 58-degree, 4 m scan of an Xtion on a Kobuki-class base with
///                 gyro-fused odometry (the four Xtion + Kobuki robot files; reasons in the .cpp).
bool RbpfProfile(const std::string& name, RbpfOptions* options);

/// The profiles' names, for help texts and error messages.
std::vector<std::string> RbpfProfileNames();

}  // namespace testbed::slam
