#include "slam/odometry_calibration.hpp"

#include <algorithm>
#include <cmath>

namespace testbed::slam {

namespace {

// Never surer than min_sigma: beyond an information of 1 / min_sigma^2 the old evidence is scaled
// down (forgotten in proportion to the new evidence, not to the travel: a long corridor that says
// nothing keeps what the last pillars taught). `information` and `moment` are a fit's sums of
// x x and x y, weighted alike.
void CapEvidence(double min_sigma, double* information, double* moment) {
  const double cap = 1.0 / (min_sigma * min_sigma);
  if (*information > cap) {
    *moment *= cap / *information;
    *information = cap;
  }
}

}  // namespace

void OdometryCalibration::Add(double o, const ScanStepEstimate& s, ScaleFit* fit) const {
  fit->oo += s.information * o * o;
  fit->os += s.information * o * s.value;
  CapEvidence(options_.min_scale_sigma, &fit->oo, &fit->os);
  // Posterior mean of k under the prior N(1, scale_sigma^2): the prior adds 1 / scale_sigma^2 to
  // both sums (the information of o o is dimensionless).
  const double prior = 1.0 / (options_.scale_sigma * options_.scale_sigma);
  const double k = (fit->os + prior) / (fit->oo + prior);
  fit->scale = std::clamp(k, 1.0 - options_.max_error, 1.0 + options_.max_error);
}

void OdometryCalibration::AddDrift(double o, double seconds, const ScanStepEstimate& s) {
  // No evidence from an update without duration (equal stamps, or out of order), nor from one
  // spanning a pause: whether a heading drifts while the base stands depends on the base (a
  // Kobuki integrates its gyro then; a base that detects standstill does not), and one such
  // update, weighed by dt^2, would outweigh minutes of driving.
  constexpr double kMaxSeconds = 5.0;
  if (!(s.information > 0.0) || !std::isfinite(s.value) || !(seconds > 0.0) ||
      seconds > kMaxSeconds) {
    return;
  }
  // The one-step-ahead residual, against the scale and drift before this estimate: its running
  // weighted mean square is the evidence's variance in units of the stated 1 / information.
  // Until ten updates have come, the stated information itself (variance 1).
  constexpr int kMinCount = 10;
  constexpr double kMinVariance = 1e-4;  // never more than 100 times surer than the scan states
  // What the turn's scale leaves, turns included: on a loop the turns go one way, and what the
  // scale, learnt slowly, has not yet taken out of them goes into the rate, so that the two
  // together turn each stretch of the loop by what the scan saw (docs/ROBUSTNESS.md, the gyro's
  // drift: weighing the turns down by the scale's uncertainty lost on held-out seeds).
  const double left = s.value - rotation_.scale * o;
  const double r = left - drift_.rate * seconds;
  const double keep = 1.0 - 1.0 / options_.drift_memory;
  drift_.residual_sum = keep * drift_.residual_sum + s.information * r * r;
  drift_.residual_count = keep * drift_.residual_count + 1.0;
  ++drift_.observations;
  const double variance = drift_.observations >= kMinCount
                              ? std::max(kMinVariance, drift_.residual_sum / drift_.residual_count)
                              : 1.0;
  // Weighted least squares of left = c dt, in the measured units, capped as the scales are.
  drift_.dd += s.information / variance * seconds * seconds;
  drift_.ds += s.information / variance * seconds * left;
  CapEvidence(options_.min_drift_sigma, &drift_.dd, &drift_.ds);
  // Posterior mean under the prior N(0, drift_sigma^2).
  drift_.rate = drift_.ds / (drift_.dd + 1.0 / (options_.drift_sigma * options_.drift_sigma));
}

OdometryDelta OdometryCalibration::Apply(const OdometryDelta& raw, double seconds) const {
  if (!options_.enabled) return raw;
  // The turn scales; the direction of travel turns by half of what the turn gained (it lies
  // midway through the turn for a base driving an arc). Not rot1 itself: a step backwards, or one
  // of a few millimetres, has a rot1 near pi, and scaling that would swing its direction.
  const double turn = NormalizeAngle(raw.rot1 + raw.rot2);
  const double extra = (rotation_.scale - 1.0) * turn + drift_.rate * seconds;
  const double rot1 = NormalizeAngle(raw.rot1 + 0.5 * extra);
  return {rot1, raw.trans * translation_.scale, NormalizeAngle(turn + extra - rot1)};
}

void OdometryCalibration::Observe(const OdometryDelta& raw, const ScanStepEstimate& along,
                                  const ScanStepEstimate& turn, double seconds) {
  if (!options_.enabled) return;
  Add(raw.trans, along, &translation_);
  const double o = NormalizeAngle(raw.rot1 + raw.rot2);
  if (!(options_.drift_sigma > 0.0)) {
    Add(o, turn, &rotation_);
    return;
  }
  // The drift from what the scale leaves of the scan's turn, then the scale from what the drift
  // leaves: the scale keeps its stated evidence (and memory), the drift its measured one.
  AddDrift(o, seconds, turn);
  Add(o, {turn.value - drift_.rate * seconds, turn.information}, &rotation_);
}

}  // namespace testbed::slam
