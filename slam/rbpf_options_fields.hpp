// Names of the RbpfOptions fields, for config readers outside slam/ (`--set key=value`, YAML).
// No parsing here: a reader calls VisitRbpfOptions with a visitor that handles int, double and
// bool.
#pragma once

#include "slam/rbpf_options.hpp"

namespace testbed::slam {

/// Calls `visit(name, field)` for every option, with field an `int&`, `double&` or `bool&`.
/// Each option appears once under its own name; GMapping aliases (srr, srt, str, stt, minimumScore,
/// linearUpdate, angularUpdate, maxUrange, particles) are visited as well, pointing at the same
/// field.
template <class Options, class Visitor>
void VisitRbpfOptions(Options& o, Visitor&& visit) {
  visit("particles", o.particles);
  visit("resample_threshold", o.resample_threshold);
  visit("linear_update", o.linear_update);
  visit("max_map_extent", o.max_map_extent);
  visit("angular_update", o.angular_update);
  visit("update_every_scan", o.update_every_scan);
  visit("alpha_rot_from_rot", o.alpha_rot_from_rot);
  visit("alpha_rot_from_trans", o.alpha_rot_from_trans);
  visit("alpha_trans_from_trans", o.alpha_trans_from_trans);
  visit("alpha_trans_from_rot", o.alpha_trans_from_rot);
  visit("motion_min_sigma_rot", o.motion_min_sigma_rot);
  visit("motion_min_sigma_trans", o.motion_min_sigma_trans);
  visit("resolution", o.resolution);
  visit("max_range", o.max_range);
  visit("max_usable_range", o.max_usable_range);
  visit("no_return_range", o.no_return_range);
  visit("log_odds_occupied", o.log_odds_occupied);
  visit("log_odds_free", o.log_odds_free);
  visit("log_odds_clamp", o.log_odds_clamp);
  visit("occupied_log_odds", o.occupied_log_odds);
  visit("min_score", o.min_score);
  visit("match_beams", o.match_beams);
  visit("match_sigma", o.match_sigma);
  visit("match_front_check", o.match_front_check);
  visit("match_within_reach", o.match_within_reach);
  visit("match_sigma_coarse", o.match_sigma_coarse);
  visit("match_coarse_levels", o.match_coarse_levels);
  visit("match_step_linear", o.match_step_linear);
  visit("match_step_angular", o.match_step_angular);
  visit("match_refinements", o.match_refinements);
  visit("match_prior_weight", o.match_prior_weight);
  visit("match_sweep_below_trans", o.match_sweep_below_trans);
  visit("match_sweep_max", o.match_sweep_max);
  visit("match_sweep_prior_weight", o.match_sweep_prior_weight);
  visit("search_sigma", o.search_sigma);
  visit("search_window_sigmas", o.search_window_sigmas);
  visit("search_min_linear", o.search_min_linear);
  visit("search_max_linear", o.search_max_linear);
  visit("search_min_angular", o.search_min_angular);
  visit("search_max_angular", o.search_max_angular);
  visit("search_range", o.search_range);
  visit("search_prior_weight", o.search_prior_weight);
  visit("search_recover_ratio", o.search_recover_ratio);
  visit("search_recover_linear", o.search_recover_linear);
  visit("search_recover_accept", o.search_recover_accept);
  visit("likelihood_beams", o.likelihood_beams);
  visit("likelihood_sigma", o.likelihood_sigma);
  visit("likelihood_temperature", o.likelihood_temperature);
  visit("proposal_samples", o.proposal_samples);
  visit("proposal_step_linear", o.proposal_step_linear);
  visit("proposal_step_angular", o.proposal_step_angular);
  visit("proposal_min_sigma_linear", o.proposal_min_sigma_linear);
  visit("proposal_min_sigma_angular", o.proposal_min_sigma_angular);
  visit("loop_closure", o.loop_closure);
  visit("loop_gate_chi2", o.loop_gate_chi2);
  visit("loop_correct_chi2", o.loop_correct_chi2);
  // GMapping aliases.
  // As GMapping's code applies them (gridfastslam/motionmodel.cpp), so that a GMapping
  // configuration means here what it does there: srr translation from translation, str translation
  // from rotation, srt rotation from translation, stt rotation from rotation. (The ROS wiki swaps
  // the descriptions of srt and str; the code decides what the numbers do.)
  visit("srr", o.alpha_trans_from_trans);
  visit("str", o.alpha_trans_from_rot);
  visit("srt", o.alpha_rot_from_trans);
  visit("stt", o.alpha_rot_from_rot);
  visit("minimumScore", o.min_score);
  visit("linearUpdate", o.linear_update);
  visit("angularUpdate", o.angular_update);
  visit("maxUrange", o.max_usable_range);
}

}  // namespace testbed::slam
