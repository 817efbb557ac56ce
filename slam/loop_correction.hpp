// Whether a loop no particle explains is plausible under the motion model over the path it closes
// (docs/LOOP_CLOSURE.md, eq. (L5)-(L6)); the correction itself is slam/loop_pose_graph.hpp.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "slam/motion_model.hpp"
#include "slam/sensor_data.hpp"

namespace testbed::slam {

/// Eq. (L5): the covariance of Between(path[from], path.back()) that the motion model gives the
/// path's own steps, propagated step by step in the frame of path[from]: Sigma <- J1 Sigma J1^T +
/// J2 Q_j J2^T, with Q_j the model's covariance of step j (MotionModel::RelativeCovariance) and
/// J1, J2 the Jacobians of composing the step. Zero when from is the last pose.
Eigen::Matrix3d PathRelativeCovariance(const std::vector<StampedPose>& path, std::size_t from,
                                       const MotionModel& motion);

}  // namespace testbed::slam
