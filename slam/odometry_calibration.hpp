// Online calibration of the odometry's systematic scale errors: a base's wheels read distance a
// per cent or more off (tyre load and wear), its wheelbase or gyro scale turns every rotation a
// per cent too far or too short (UMBmark's systematic errors). The motion model's noise is zero
// mean and independent from step to step, so a scale error passes into the estimate wherever the
// scan does not fix the pose: along a corridor whose walls a narrow scan sees only in short
// stretches, every metre between two pillars keeps the wheels' error.
//
// What the scan alone says about each update's motion measures the scale: RbpfSlam gives, per
// update, the scan's own estimate of the distance moved along the direction of travel and of the
// turn, each with its Fisher information (the curvature of the tempered log-likelihood, eq. (13)
// without the prior), and none where that log-likelihood is not quadratic about the match. Not
// the filter's steps: where the scan says nothing they are the calibrated prediction, and a fit to
// them would follow its own output (the corridor then learned 1.5 % for a 1 % error). The fit is
// weighted least squares of s = k o, s the scan's estimate, o the odometry's raw step, weight the
// information, with a Gaussian prior k ~ N(1, scale_sigma^2); the evidence is capped at a posterior
// sigma of min_scale_sigma, old evidence giving way to new; k stays within 1 +- max_error.
//
// A gyro's bias turns the fused heading at a constant rate, on straights as in turns and at a
// standstill: 0.05 deg/s left after a consumer MEMS gyro's start-up calibration bends a 40 m
// corridor by 2 deg, more than the narrow scan holds the heading to along it. With drift_sigma > 0
// the turn is s = k o + c dt (dt the update's seconds, c the drift rate in rad/s, prior
// N(0, drift_sigma^2)): c is fitted to what k leaves of s, then k to what c leaves, k with its
// evidence as before. The drift's evidence is scaled by measurement, not assumed: the
// likelihood's curvature is tempered (the returns are not independent) and says a turn to a
// couple of degrees, where the scan's estimates scatter by a few hundredths of one about the fit
// (docs/ROBUSTNESS.md, the gyro's drift). Its information is divided by the variance of the
// one-step-ahead residuals (each estimate against the fit before it), a running mean over the
// last drift_memory updates. Fitting k with that information too made k follow each corner's
// scan (k 0.988-0.990 after the first corner of the corridor loop, against 0.995).
#pragma once

#include "slam/motion_model.hpp"
#include "slam/pose2.hpp"

namespace testbed::slam {

/// RbpfOptions::calibration (keys odometry_calibration, calibration_*).
struct OdometryCalibrationOptions {
  /// On in the depth-camera profile (slam/rbpf_profiles.cpp). Off for the lidar: a 180-degree,
  /// 30 m scan fixes the distance along a corridor by itself, and the fit assumes the odometry's
  /// step noise small against the step, which the CARMEN benchmark's noise at every scan is not:
  /// there both scales went to their 5 % bound (docs/ROBUSTNESS.md, the odometry's scale).
  bool enabled = false;
  /// The prior's standard deviation of a scale error (dimensionless): wheels calibrated once read
  /// within a per cent or two; a gyro's scale, or a wheelbase's, errs by as much.
  double scale_sigma = 0.02;
  /// The evidence is capped at what makes the scale this sure (its posterior standard deviation):
  /// new evidence then replaces old in proportion, so the scale follows a tyre that wears or a
  /// load that changes.
  double min_scale_sigma = 0.002;
  /// Metres: the scan's estimate uses only the returns nearer than max_usable_range less this,
  /// whose walls the scans of this much travel before saw too. A wall first mapped at the end of
  /// the last scans' range pulls the pose back along it, which reads as a short step: with every
  /// return, a corridor with no feature taught 0.990 of the wheels' 1 %-short reading
  /// (slam/rbpf_calibration_test.cpp); nearer than 1 m inside the range, 1.000.
  double established_travel = 1.0;
  /// |scale - 1| is kept at or below this (0.05: 5 %, beyond a calibrated base's wheels).
  double max_error = 0.05;
  /// rad/s: the prior's standard deviation of the heading's drift rate (a gyro's bias). 0: no
  /// drift term, the turn's fit is s = k o with the information as the scan states it.
  double drift_sigma = 0.0;
  /// rad/s: the drift's evidence is capped at what makes it this sure, so the estimate follows a
  /// bias that wanders (as min_scale_sigma does for the scales).
  double min_drift_sigma = 1e-4;
  /// Updates: the memory of the residuals' running variance (exponential, 1 - 1 / memory kept
  /// per update).
  double drift_memory = 100.0;
};

/// The scan's own estimate of one component of an update's motion (metres along the direction
/// of travel, or radians of turn) and its information (1 / variance, 1/m^2 or 1/rad^2; 0: the
/// scan says nothing).
struct ScanStepEstimate {
  double value = 0.0;
  double information = 0.0;
};

class OdometryCalibration {
 public:
  explicit OdometryCalibration(const OdometryCalibrationOptions& options) : options_(options) {}

  /// The odometry step with the current scales applied: trans * translation_scale, the turn
  /// rot1 + rot2 * rotation_scale, the direction of travel rot1 turned by half of what the turn
  /// gained. Unchanged when calibration is off.
  /// `seconds`: the step's duration, over which the drift rate turns it (drift_sigma > 0).
  OdometryDelta Apply(const OdometryDelta& raw, double seconds = 0.0) const;

  /// One update: `raw`, the odometry's step (uncalibrated), its duration (seconds), and the scan's
  /// estimates of the same motion along raw's direction of travel and of its turn.
  void Observe(const OdometryDelta& raw, const ScanStepEstimate& along,
               const ScanStepEstimate& turn, double seconds = 0.0);

  double translation_scale() const { return translation_.scale; }  ///< true / odometry distance
  double rotation_scale() const { return rotation_.scale; }        ///< true / odometry turn
  /// rad/s: the heading's drift learnt (true turn = rotation_scale * odometry turn + this * dt);
  /// 0 with drift_sigma 0.
  double drift_rate() const { return drift_.rate; }

 private:
  // One scale's fit: information-weighted sums of o o and o s, capped; and the scale.
  struct ScaleFit {
    double oo = 0.0, os = 0.0;
    double scale = 1.0;
  };
  void Add(double o, const ScanStepEstimate& s, ScaleFit* fit) const;
  // The drift's fit (drift_sigma > 0): weighted least squares of what the scale leaves of the
  // scan's turn on the update's seconds, the information divided by the measured variance; and
  // the residuals' running variance.
  struct DriftFit {
    double dd = 0.0, ds = 0.0;
    double residual_sum = 0.0, residual_count = 0.0;  // running, weighted by drift_memory
    int observations = 0;
    double rate = 0.0;  // rad/s
  };
  void AddDrift(double o, double seconds, const ScanStepEstimate& s);

  OdometryCalibrationOptions options_;
  ScaleFit translation_, rotation_;
  DriftFit drift_;
};

}  // namespace testbed::slam
