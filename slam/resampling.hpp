// Weights in log space (eq. (17)-(18)), the effective sample size (eq. (19)) and systematic
// resampling (Algorithm 1).
#pragma once

#include <vector>

namespace testbed::slam {

/// Eq. (18): normalised weights exp(l_i) / sum_j exp(l_j) from log weights, computed with the
/// largest log weight subtracted first so nothing underflows to an all-zero set.
std::vector<double> NormalizeLogWeights(const std::vector<double>& log_weights);

/// Eq. (19): N_eff = 1 / sum_i w_i^2 for normalised weights w.
double EffectiveSampleSize(const std::vector<double>& weights);

/// Algorithm 1: N evenly spaced points u_k = u_1 + (k - 1) / N with u_1 = u01 / N, u01 in [0, 1);
/// particle i is copied once for each u_k in its cumulative-weight interval (s_(i-1), s_i].
/// Returns the parent index of each of the N new particles, in increasing order, so particle i is
/// copied floor(N w_i) or ceil(N w_i) times.
std::vector<int> SystematicResample(const std::vector<double>& weights, double u01);

}  // namespace testbed::slam
