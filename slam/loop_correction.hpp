// Correcting a particle's path with a loop no particle explains (docs/LOOP_CLOSURE.md, eq. (L5)-
// (L7)): whether the loop is plausible under the motion model over the path it closes, and the
// path with the loop's error spread over that stretch.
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

/// Eq. (L7): the path with its last pose moved to `target` and the poses after path[from] moved
/// progressively: the world transform C taking the last pose to `target`, written as a rotation
/// about path[from]'s position and a translation, is applied to pose j in the fraction
/// f_j = (s_j - s_from) / (s_last - s_from) of its angle and translation, s the path length. Poses
/// up to `from` are unchanged; the last is exactly `target`.
std::vector<StampedPose> DistributeLoopCorrection(const std::vector<StampedPose>& path,
                                                  std::size_t from, const Pose2& target);

}  // namespace testbed::slam
