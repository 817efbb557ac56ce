// The filter's per-update reports (slam::UpdateReport) as `testbed replay` and `testbed map` write
// them: DIR/updates.csv, one line per update, and a summary object for metrics.json.
#pragma once

#include <string>
#include <vector>

#include "slam/rbpf.hpp"

namespace testbed::cli {

/// Mahalanobis distances above this count as a disagreement between the scan and the odometry: a
/// 3-D Gaussian's pose lies beyond it with probability 0.7 %.
constexpr double kDisagreementSigma = 4.0;

/// CSV text: header, then `t,n_eff,resampled,odometry_disagreement_sigma,match_score_fraction,
/// spread_xy_m,spread_theta_rad,fallbacks,search_score_fraction,search_score_average,
/// recovery_searched,recovery_score_fraction,recovered,widen_searched,widened,odometry_frozen,
/// free_space_returns,translation_scale,rotation_scale,odometry_trans_m,odometry_turn_rad,
/// scan_along_m,scan_along_information,scan_turn_rad,scan_turn_information,drift_rate_rad_s` per
/// report (t in seconds; the scales are the odometry calibration's after the update, the six after
/// them the raw step and the scan's evidence for it, the last the heading's drift rate learnt,
/// rad/s; slam::UpdateReport).
std::string UpdateReportsCsv(const std::vector<slam::UpdateReport>& reports);

/// `"updates": {...}` for metrics.json (no trailing comma): the number of updates, N_eff mean and
/// minimum, how many updates disagreed with the odometry by more than kDisagreementSigma and the
/// largest disagreement, the mean match score fraction and the lowest, the largest spreads, and the
/// updates with motion-model fallbacks, whole-circle recovery searches and recoveries taken, and
/// the odometry's scales and drift rate (odometry_drift_rate_rad_s) learnt by the last update.
std::string UpdateReportsJson(const std::vector<slam::UpdateReport>& reports);

}  // namespace testbed::cli
