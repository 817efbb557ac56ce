// Eq. (L8) of docs/LOOP_CLOSURE.md: a loop's path correction as a least-squares pose graph. The
// stretch of the path a loop closes keeps its own steps as soft constraints (each weighted by the
// motion model's covariance of that step) and gains the loop as one more; Gauss-Newton moves every
// pose of the stretch: the loop's heading error comes out of the steps by their heading variances
// and the positions follow, so a path that drifted in heading is bent back, not rotated rigidly.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "slam/motion_model.hpp"
#include "slam/sensor_data.hpp"

namespace testbed::slam {

/// The path with path[from] held fixed and the poses after it placed to minimise
///   sum_j e_j^T Q_j^-1 e_j + e_L^T S^-1 e_L,
/// e_j the error of step j against the path's own step Between(path[j-1], path[j]) (Q_j:
/// MotionModel::RelativeCovariance of that step), e_L the error of Between(path[from], last pose)
/// against the loop's `relative` (covariance `s`, 3 x 3, metres and radians). Poses before `from`
/// are unchanged. At most `iterations` Gauss-Newton steps; stops once no pose moves by 1e-6.
std::vector<StampedPose> OptimiseLoopPath(const std::vector<StampedPose>& path, std::size_t from,
                                          const Pose2& relative, const Eigen::Matrix3d& s,
                                          const MotionModel& motion, int iterations = 10);

}  // namespace testbed::slam
