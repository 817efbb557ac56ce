#include "slam/odometry_calibration.hpp"

#include <algorithm>
#include <cmath>

namespace testbed::slam {

void OdometryCalibration::Add(double o, const ScanStepEstimate& s, ScaleFit* fit) const {
  fit->oo += s.information * o * o;
  fit->os += s.information * o * s.value;
  // Never surer than min_scale_sigma: beyond, the old evidence is scaled down (forgotten in
  // proportion to the new evidence, not to the travel: a long corridor that says nothing keeps
  // what the last pillars taught).
  const double cap = 1.0 / (options_.min_scale_sigma * options_.min_scale_sigma);
  if (fit->oo > cap) {
    fit->os *= cap / fit->oo;
    fit->oo = cap;
  }
  // Posterior mean of k under the prior N(1, scale_sigma^2): the prior adds 1 / scale_sigma^2 to
  // both sums (the information of o o is dimensionless).
  const double prior = 1.0 / (options_.scale_sigma * options_.scale_sigma);
  const double k = (fit->os + prior) / (fit->oo + prior);
  fit->scale = std::clamp(k, 1.0 - options_.max_error, 1.0 + options_.max_error);
}

OdometryDelta OdometryCalibration::Apply(const OdometryDelta& raw) const {
  if (!options_.enabled) return raw;
  // The turn scales; the direction of travel turns by half of what the turn gained (it lies
  // midway through the turn for a base driving an arc). Not rot1 itself: a step backwards, or one
  // of a few millimetres, has a rot1 near pi, and scaling that would swing its direction.
  const double turn = NormalizeAngle(raw.rot1 + raw.rot2);
  const double extra = (rotation_.scale - 1.0) * turn;
  const double rot1 = NormalizeAngle(raw.rot1 + 0.5 * extra);
  return {rot1, raw.trans * translation_.scale, NormalizeAngle(turn + extra - rot1)};
}

void OdometryCalibration::Observe(const OdometryDelta& raw, const ScanStepEstimate& along,
                                  const ScanStepEstimate& turn) {
  if (!options_.enabled) return;
  Add(raw.trans, along, &translation_);
  Add(NormalizeAngle(raw.rot1 + raw.rot2), turn, &rotation_);
}

}  // namespace testbed::slam
