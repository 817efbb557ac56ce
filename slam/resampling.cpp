#include "slam/resampling.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace testbed::slam {

std::vector<double> NormalizeLogWeights(const std::vector<double>& log_weights) {
  assert(!log_weights.empty());
  const double max_log = *std::max_element(log_weights.begin(), log_weights.end());
  std::vector<double> w(log_weights.size());
  double sum = 0.0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    w[i] = std::exp(log_weights[i] - max_log);
    sum += w[i];
  }
  for (double& v : w) v /= sum;
  return w;
}

double EffectiveSampleSize(const std::vector<double>& weights) {
  double sum_sq = 0.0;
  for (double v : weights) sum_sq += v * v;
  return 1.0 / sum_sq;
}

std::vector<int> SystematicResample(const std::vector<double>& weights, double u01) {
  const int n = static_cast<int>(weights.size());
  assert(n > 0 && u01 >= 0.0 && u01 < 1.0);
  std::vector<int> parents;
  parents.reserve(weights.size());
  const double step = 1.0 / n;
  double cumulative = weights[0];  // s_i
  int i = 0;
  for (int k = 0; k < n; ++k) {
    const double u = (u01 + k) * step;  // u_k
    while (u > cumulative && i < n - 1) cumulative += weights[++i];
    parents.push_back(i);
  }
  return parents;
}

}  // namespace testbed::slam
