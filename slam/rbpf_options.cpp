#include "slam/rbpf_options.hpp"

#include <cmath>
#include <sstream>
#include <string>

#include "slam/tiled_grid.hpp"

namespace testbed::slam {

namespace {

template <class T>
std::string Bad(const char* name, const char* expected, T value) {
  std::ostringstream s;
  s << name << " must be " << expected << ", got " << value;
  return s.str();
}

bool FiniteNonNegative(double v) { return std::isfinite(v) && v >= 0.0; }

// Bounds that keep a typo from allocating without end (issue 13): each particle holds a map.
std::string BoundsError(const RbpfOptions& o) {
  if (o.particles < 1 || o.particles > 10000) return Bad("particles", "in [1, 10000]", o.particles);
  if (!(o.map.resolution >= 0.001 && o.map.resolution <= 10.0))
    return Bad("resolution", "in [0.001, 10] metres", o.map.resolution);
  if (!(o.resample_threshold >= 0.0 && o.resample_threshold <= 1.0))
    return Bad("resample_threshold", "in [0, 1]", o.resample_threshold);
  if (!FiniteNonNegative(o.update.linear)) return Bad("linear_update", ">= 0", o.update.linear);
  if (!(o.loop.gate_chi2 > 0.0 && o.loop.gate_chi2 <= 1e6))
    return Bad("loop_gate_chi2", "in (0, 1e6]", o.loop.gate_chi2);
  if (!(o.loop.correct_chi2 > 0.0 && o.loop.correct_chi2 <= 1e6))
    return Bad("loop_correct_chi2", "in (0, 1e6]", o.loop.correct_chi2);
  if (!FiniteNonNegative(o.update.angular)) return Bad("angular_update", ">= 0", o.update.angular);
  return {};
}

// The fields that must be >= 0, and those that must be > 0.
std::string SignsError(const RbpfOptions& o) {
  const struct {
    const char* name;
    double value;
  } non_negative[] = {{"alpha_rot_from_rot", o.motion.rot_from_rot},
                      {"alpha_rot_from_trans", o.motion.rot_from_trans},
                      {"alpha_trans_from_trans", o.motion.trans_from_trans},
                      {"alpha_trans_from_rot", o.motion.trans_from_rot},
                      {"min_score", o.match.min_score},
                      {"no_return_range", o.scan.no_return_range},
                      {"match_sigma_coarse", o.match.coarse_score_sigma},
                      {"match_prior_weight", o.match.prior_weight},
                      {"match_sweep_below_trans", o.match.sweep_below_trans},
                      {"match_sweep_max", o.match.sweep_max},
                      {"match_sweep_prior_weight", o.match.sweep_prior_weight},
                      {"search_sigma", o.search.kernel_sigma},
                      {"search_window_sigmas", o.search.window_sigmas},
                      {"search_min_linear", o.search.min_linear},
                      {"search_min_angular", o.search.min_angular},
                      {"search_prior_weight", o.search.prior_weight},
                      {"search_recover_ratio", o.search.recover_ratio},
                      {"search_recover_linear", o.search.recover_linear},
                      {"search_recover_accept", o.search.recover_accept},
                      {"search_widen_ratio", o.search.widen_ratio},
                      {"proposal_min_sigma_linear", o.proposal.min_sigma_linear},
                      {"proposal_min_sigma_angular", o.proposal.min_sigma_angular},
                      {"calibration_max_error", o.calibration.max_error},
                      {"calibration_established_travel", o.calibration.established_travel},
                      {"calibration_drift_sigma", o.calibration.drift_sigma}};
  for (const auto& f : non_negative) {
    if (!FiniteNonNegative(f.value)) return Bad(f.name, ">= 0", f.value);
  }
  const struct {
    const char* name;
    double value;
  } positive[] = {{"motion_min_sigma_rot", o.motion.min_sigma_rot},
                  {"motion_min_sigma_trans", o.motion.min_sigma_trans},
                  {"resolution", o.map.resolution},
                  {"max_map_extent", o.max_map_extent},
                  {"max_range", o.scan.max_range},
                  {"max_usable_range", o.scan.max_usable_range},
                  {"log_odds_occupied", o.map.log_odds.occupied},
                  {"log_odds_clamp", o.map.log_odds.clamp},
                  {"match_sigma", o.match.score_sigma},
                  {"match_step_linear", o.match.step_linear},
                  {"match_step_angular", o.match.step_angular},
                  {"likelihood_sigma", o.likelihood.sigma},
                  {"search_max_linear", o.search.max_linear},
                  {"search_max_angular", o.search.max_angular},
                  {"search_range", o.search.range},
                  {"search_widen_factor", o.search.widen_factor},
                  {"search_widen_max_angular", o.search.widen_max_angular},
                  {"proposal_step_linear", o.proposal.step_linear},
                  {"proposal_step_angular", o.proposal.step_angular},
                  {"calibration_min_scale_sigma", o.calibration.min_scale_sigma},
                  {"calibration_scale_sigma", o.calibration.scale_sigma},
                  {"calibration_min_drift_sigma", o.calibration.min_drift_sigma}};
  for (const auto& f : positive) {
    if (!(std::isfinite(f.value) && f.value > 0.0)) return Bad(f.name, "> 0", f.value);
  }
  return {};
}

// Ranges between fields, the grid's fixed point, and the counts.
std::string ConsistencyError(const RbpfOptions& o) {
  if (!(o.calibration.drift_memory >= 1.0))  // updates; NaN fails too
    return Bad("calibration_drift_memory", ">= 1", o.calibration.drift_memory);
  if (o.calibration.max_error >= 1.0)
    return Bad("calibration_max_error", "< 1", o.calibration.max_error);
  if (o.search.widen_ratio > 1.0) return Bad("search_widen_ratio", "<= 1", o.search.widen_ratio);
  if (o.search.widen_factor < 1.0) return Bad("search_widen_factor", ">= 1", o.search.widen_factor);
  if (o.search.widen_max_angular > M_PI)
    return Bad("search_widen_max_angular", "<= pi", o.search.widen_max_angular);
  if (o.scan.max_usable_range > o.scan.max_range) {
    return "max_usable_range must be <= max_range (" + std::to_string(o.scan.max_range) +
           "), got " + std::to_string(o.scan.max_usable_range);
  }
  // The grid stores log-odds in fixed point up to kMaxLogOddsQ (slam/tiled_grid.hpp).
  constexpr double kMaxLogOdds = kMaxLogOddsQ / kLogOddsScale;
  static_assert(kMaxLogOdds == 15.0, "the messages below say 15");
  if (o.map.log_odds.clamp > kMaxLogOdds)
    return Bad("log_odds_clamp", "<= 15", o.map.log_odds.clamp);
  if (!(std::isfinite(o.map.log_odds.free) && o.map.log_odds.free < 0.0))
    return Bad("log_odds_free", "< 0", o.map.log_odds.free);
  if (!(std::abs(o.map.occupied_log_odds) < kMaxLogOdds))
    return Bad("occupied_log_odds", "in (-15, 15)", o.map.occupied_log_odds);
  if (!(o.match.free_space_log_odds <= 0.0 && o.match.free_space_log_odds > -kMaxLogOdds))
    return Bad("match_free_space_log_odds", "in (-15, 0]", o.match.free_space_log_odds);
  if (!(std::isfinite(o.likelihood.temperature) && o.likelihood.temperature >= 1.0))
    return Bad("likelihood_temperature", ">= 1", o.likelihood.temperature);
  if (!(o.match.along_weight >= 0.0 && o.match.along_weight <= 1.0))
    return Bad("match_along_weight", "in [0, 1]", o.match.along_weight);
  if (o.match.along_weight < 1.0 && !(o.scan.normal_radius > 0.0))
    return "match_along_weight below 1 needs normals: normal_radius must be > 0";
  if (o.match.along_weight < 1.0 && o.match.front_check)
    return "match_along_weight below 1 and match_front_check cannot be combined";
  if (!(std::isfinite(o.scan.normal_radius) && o.scan.normal_radius >= 0.0))
    return Bad("normal_radius", ">= 0", o.scan.normal_radius);
  if (!(o.scan.normal_aspect > 0.0 && o.scan.normal_aspect <= 1.0))
    return Bad("normal_aspect", "in (0, 1]", o.scan.normal_aspect);
  if (!(o.proposal.sample_scale > 0.0 && o.proposal.sample_scale <= 1.0))
    return Bad("proposal_sample_scale", "in (0, 1]", o.proposal.sample_scale);
  if (o.scan.match_beams < 0) return Bad("match_beams", ">= 0", o.scan.match_beams);
  if (o.scan.likelihood_beams < 0) return Bad("likelihood_beams", ">= 0", o.scan.likelihood_beams);
  if (o.match.refinements < 0) return Bad("match_refinements", ">= 0", o.match.refinements);
  if (o.match.coarse_levels < 0) return Bad("match_coarse_levels", ">= 0", o.match.coarse_levels);
  if (o.proposal.samples < 1 || o.proposal.samples > 27 || o.proposal.samples % 2 == 0)
    return Bad("proposal_samples", "odd and in [1, 27]", o.proposal.samples);
  return {};
}

}  // namespace

std::string RbpfOptionsError(const RbpfOptions& o) {
  for (std::string (*check)(const RbpfOptions&) : {BoundsError, SignsError, ConsistencyError}) {
    std::string error = check(o);
    if (!error.empty()) return error;
  }
  return {};
}

}  // namespace testbed::slam
