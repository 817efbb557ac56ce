// Names of the RbpfOptions fields, for config readers outside slam/ (`--set key=value`, YAML).
// No parsing here: a reader calls VisitRbpfOptions with a visitor that handles int, double and
// bool.
#pragma once

#include "slam/rbpf_options.hpp"

namespace testbed::slam {

/// Calls `visit(name, field)` for every option, with field an `int&`, `double&` or `bool&`: the
/// flat key a robot file or `--set` uses, and the sub-struct field it sets.
/// Each option appears once under its own name; GMapping aliases (srr, srt, str, stt, minimumScore,
/// linearUpdate, angularUpdate, maxUrange, particles) are visited as well, pointing at the same
/// field.
template <class Options, class Visitor>
void VisitRbpfOptions(Options& o, Visitor&& visit) {
  visit("particles", o.particles);
  visit("resample_threshold", o.resample_threshold);
  visit("linear_update", o.update.linear);
  visit("max_map_extent", o.max_map_extent);
  visit("angular_update", o.update.angular);
  visit("update_every_scan", o.update.every_scan);
  visit("alpha_rot_from_rot", o.motion.rot_from_rot);
  visit("alpha_rot_from_trans", o.motion.rot_from_trans);
  visit("alpha_trans_from_trans", o.motion.trans_from_trans);
  visit("alpha_trans_from_rot", o.motion.trans_from_rot);
  visit("odometry_calibration", o.calibration.enabled);
  visit("calibration_min_scale_sigma", o.calibration.min_scale_sigma);
  visit("calibration_established_travel", o.calibration.established_travel);
  visit("calibration_scale_sigma", o.calibration.scale_sigma);
  visit("calibration_drift_sigma", o.calibration.drift_sigma);
  visit("calibration_min_drift_sigma", o.calibration.min_drift_sigma);
  visit("calibration_drift_memory", o.calibration.drift_memory);
  visit("calibration_max_error", o.calibration.max_error);
  visit("motion_min_sigma_rot", o.motion.min_sigma_rot);
  visit("motion_min_sigma_trans", o.motion.min_sigma_trans);
  visit("resolution", o.map.resolution);
  visit("max_range", o.scan.max_range);
  visit("max_usable_range", o.scan.max_usable_range);
  visit("no_return_range", o.scan.no_return_range);
  visit("log_odds_occupied", o.map.log_odds.occupied);
  visit("log_odds_free", o.map.log_odds.free);
  visit("log_odds_clamp", o.map.log_odds.clamp);
  visit("occupied_log_odds", o.map.occupied_log_odds);
  visit("min_score", o.match.min_score);
  visit("match_beams", o.scan.match_beams);
  visit("match_sigma", o.match.score_sigma);
  visit("match_front_check", o.match.front_check);
  visit("match_along_weight", o.match.along_weight);
  visit("normal_radius", o.scan.normal_radius);
  visit("normal_aspect", o.scan.normal_aspect);
  visit("match_within_reach", o.match.within_reach);
  visit("match_reach_history", o.match.reach_history);
  visit("match_free_space_log_odds", o.match.free_space_log_odds);
  visit("match_sigma_coarse", o.match.coarse_score_sigma);
  visit("match_coarse_levels", o.match.coarse_levels);
  visit("match_step_linear", o.match.step_linear);
  visit("match_step_angular", o.match.step_angular);
  visit("match_refinements", o.match.refinements);
  visit("match_prior_weight", o.match.prior_weight);
  visit("match_sweep_below_trans", o.match.sweep_below_trans);
  visit("match_sweep_max", o.match.sweep_max);
  visit("match_sweep_prior_weight", o.match.sweep_prior_weight);
  visit("search_sigma", o.search.kernel_sigma);
  visit("search_window_sigmas", o.search.window_sigmas);
  visit("search_min_linear", o.search.min_linear);
  visit("search_max_linear", o.search.max_linear);
  visit("search_min_angular", o.search.min_angular);
  visit("search_max_angular", o.search.max_angular);
  visit("search_range", o.search.range);
  visit("search_prior_weight", o.search.prior_weight);
  visit("search_widen_ratio", o.search.widen_ratio);
  visit("search_widen_factor", o.search.widen_factor);
  visit("search_widen_max_angular", o.search.widen_max_angular);
  visit("search_recover_ratio", o.search.recover_ratio);
  visit("search_recover_linear", o.search.recover_linear);
  visit("search_recover_accept", o.search.recover_accept);
  visit("likelihood_beams", o.scan.likelihood_beams);
  visit("likelihood_sigma", o.likelihood.sigma);
  visit("likelihood_temperature", o.likelihood.temperature);
  visit("proposal_samples", o.proposal.samples);
  visit("proposal_step_linear", o.proposal.step_linear);
  visit("proposal_step_angular", o.proposal.step_angular);
  visit("proposal_min_sigma_linear", o.proposal.min_sigma_linear);
  visit("proposal_min_sigma_angular", o.proposal.min_sigma_angular);
  visit("proposal_sample_scale", o.proposal.sample_scale);
  visit("loop_closure", o.loop.enabled);
  visit("loop_gate_chi2", o.loop.gate_chi2);
  visit("loop_correct_chi2", o.loop.correct_chi2);
  // GMapping aliases.
  // As GMapping's code applies them (gridfastslam/motionmodel.cpp), so that a GMapping
  // configuration means here what it does there: srr translation from translation, str translation
  // from rotation, srt rotation from translation, stt rotation from rotation. (The ROS wiki swaps
  // the descriptions of srt and str; the code decides what the numbers do.)
  visit("srr", o.motion.trans_from_trans);
  visit("str", o.motion.trans_from_rot);
  visit("srt", o.motion.rot_from_trans);
  visit("stt", o.motion.rot_from_rot);
  visit("minimumScore", o.match.min_score);
  visit("linearUpdate", o.update.linear);
  visit("angularUpdate", o.update.angular);
  visit("maxUrange", o.scan.max_usable_range);
}

}  // namespace testbed::slam
