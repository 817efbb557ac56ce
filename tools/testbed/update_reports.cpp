#include "tools/testbed/update_reports.hpp"

#include <algorithm>

#include "hal/text_number.hpp"

namespace testbed::cli {

std::string UpdateReportsCsv(const std::vector<slam::UpdateReport>& reports) {
  using hal::FormatDouble;
  std::string out =
      "t,n_eff,resampled,odometry_disagreement_sigma,match_score_fraction,spread_xy_m,"
      "spread_theta_rad,fallbacks,search_score_fraction,search_score_average,recovery_searched,"
      "recovery_score_fraction,recovered,widen_searched,widened,odometry_frozen,"
      "free_space_returns,translation_scale,rotation_scale,odometry_trans_m,odometry_turn_rad,"
      "scan_along_m,scan_along_information,scan_turn_rad,scan_turn_information,drift_rate_rad_s\n";
  for (const slam::UpdateReport& r : reports) {
    out += FormatDouble(static_cast<double>(r.stamp_ns) * 1e-9) + ',' + FormatDouble(r.n_eff) +
           ',' + (r.resampled ? "1" : "0") + ',' + FormatDouble(r.odometry_disagreement_sigma) +
           ',' + FormatDouble(r.match_score_fraction) + ',' + FormatDouble(r.spread_xy) + ',' +
           FormatDouble(r.spread_theta) + ',' + std::to_string(r.fallbacks) + ',' +
           FormatDouble(r.search_score_fraction) + ',' + FormatDouble(r.search_score_average) +
           ',' + (r.recovery_searched ? "1" : "0") + ',' + FormatDouble(r.recovery_score_fraction) +
           ',' + (r.recovered ? "1" : "0") + ',' + (r.widen_searched ? "1" : "0") + ',' +
           (r.widened ? "1" : "0") + ',' + (r.odometry_frozen ? "1" : "0") + ',' +
           std::to_string(r.free_space_returns) + ',' + FormatDouble(r.translation_scale) + ',' +
           FormatDouble(r.rotation_scale) + ',' + FormatDouble(r.odometry_trans) + ',' +
           FormatDouble(r.odometry_turn) + ',' + FormatDouble(r.scan_along.value) + ',' +
           FormatDouble(r.scan_along.information) + ',' + FormatDouble(r.scan_turn.value) + ',' +
           FormatDouble(r.scan_turn.information) + ',' + FormatDouble(r.drift_rate) + '\n';
  }
  return out;
}

std::string UpdateReportsJson(const std::vector<slam::UpdateReport>& reports) {
  using hal::FormatDouble;
  double n_eff_sum = 0.0, n_eff_min = reports.empty() ? 0.0 : reports.front().n_eff;
  double score_sum = 0.0, score_min = reports.empty() ? 0.0 : reports.front().match_score_fraction;
  double disagreement_max = 0.0, spread_xy_max = 0.0, spread_theta_max = 0.0;
  int disagreements = 0, fallback_updates = 0, recovery_searches = 0, recoveries = 0;
  int widen_searches = 0, widenings = 0, frozen = 0;
  long long free_space = 0;
  for (const slam::UpdateReport& r : reports) {
    n_eff_sum += r.n_eff;
    n_eff_min = std::min(n_eff_min, r.n_eff);
    score_sum += r.match_score_fraction;
    score_min = std::min(score_min, r.match_score_fraction);
    disagreement_max = std::max(disagreement_max, r.odometry_disagreement_sigma);
    disagreements += r.odometry_disagreement_sigma > kDisagreementSigma;
    spread_xy_max = std::max(spread_xy_max, r.spread_xy);
    spread_theta_max = std::max(spread_theta_max, r.spread_theta);
    fallback_updates += r.fallbacks > 0;
    recovery_searches += r.recovery_searched;
    recoveries += r.recovered;
    widen_searches += r.widen_searched;
    widenings += r.widened;
    frozen += r.odometry_frozen;
    free_space += r.free_space_returns;
  }
  const double n = reports.empty() ? 1.0 : static_cast<double>(reports.size());
  return "\"updates\": {\"count\": " + std::to_string(reports.size()) +
         ", \"n_eff_mean\": " + FormatDouble(n_eff_sum / n) +
         ", \"n_eff_min\": " + FormatDouble(n_eff_min) +
         ", \"odometry_disagreements\": " + std::to_string(disagreements) +
         ", \"disagreement_threshold_sigma\": " + FormatDouble(kDisagreementSigma) +
         ", \"odometry_disagreement_max_sigma\": " + FormatDouble(disagreement_max) +
         ", \"match_score_fraction_mean\": " + FormatDouble(score_sum / n) +
         ", \"match_score_fraction_min\": " + FormatDouble(score_min) +
         ", \"spread_xy_max_m\": " + FormatDouble(spread_xy_max) +
         ", \"spread_theta_max_rad\": " + FormatDouble(spread_theta_max) +
         ", \"fallback_updates\": " + std::to_string(fallback_updates) +
         ", \"recovery_searches\": " + std::to_string(recovery_searches) +
         ", \"recoveries\": " + std::to_string(recoveries) +
         ", \"widen_searches\": " + std::to_string(widen_searches) +
         ", \"widenings\": " + std::to_string(widenings) +
         ", \"odometry_frozen_updates\": " + std::to_string(frozen) +
         ", \"free_space_returns\": " + std::to_string(free_space) +
         // The odometry's scales as the filter learnt them by the last update.
         ", \"odometry_translation_scale\": " +
         FormatDouble(reports.empty() ? 1.0 : reports.back().translation_scale) +
         ", \"odometry_rotation_scale\": " +
         FormatDouble(reports.empty() ? 1.0 : reports.back().rotation_scale) +
         ", \"odometry_drift_rate_rad_s\": " +
         FormatDouble(reports.empty() ? 0.0 : reports.back().drift_rate) + "}";
}

}  // namespace testbed::cli
