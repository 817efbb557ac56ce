// A pose at a stamp from a stamped path: what the replay backend's ground truth and the CARMEN
// reader's odometry-at-the-scan's-time both need.
#pragma once

#include <cstdint>
#include <vector>

#include "slam/sensor_data.hpp"

namespace testbed::hal {

/// The pose of `poses` (sorted by stamp) at `stamp_ns`: exact, else linear between the two around
/// it when at most `max_gap_ns` apart (heading along the shorter arc). False otherwise.
bool InterpolatePose(const std::vector<slam::StampedPose>& poses, std::int64_t stamp_ns,
                     std::int64_t max_gap_ns, slam::Pose2* pose);

}  // namespace testbed::hal
