// The per-particle update of the filter (slam/rbpf.hpp): the correlative search before eq. (11),
// the scan match and the improved proposal, eqs. (11)-(17), and the heading sweep's width.
#include <algorithm>
#include <cmath>

#include "slam/proposal.hpp"
#include "slam/random.hpp"
#include "slam/rbpf_impl.hpp"
#include "slam/reachable_returns.hpp"

namespace testbed::slam {

bool RbpfSlam::Impl::SearchCorrection(const PreparedScan& scan, const OdometryDelta& u,
                                      Pose2* correction) {
  if (options.search.kernel_sigma <= 0.0 || scan.match_points.empty()) return false;
  const Particle& ref = particles[static_cast<std::size_t>(best)];
  // A frozen encoder: the odometry reports no translation at all (below kFrozen; the heading may
  // still change), one scan after a step that moved more than its noise (LostStepShortfall). No
  // base stops dead from speed within one scan interval, so the step is a lost one from the start:
  // searched over, and proposed from, LostStepPrior (the raw mit-csail log freezes for up to four
  // scans, then catches up in one jump; or its translation freezes while its heading keeps coming
  // in). A base standing still is not affected: its last step is within its noise. Only at every
  // scan: an update spaced by distance spans seconds, in which a base can stop and turn on the
  // spot.
  constexpr double kFrozen = 1e-9;  // metres: far under any encoder's tick (a Kobuki's is 0.085 mm)
  const bool frozen =
      options.update.every_scan && std::abs(u.trans) <= kFrozen && LostStepShortfall(u) > 0.0;
  if (frozen) {
    lost_step = true;
    report.odometry_frozen = true;
  }
  const MotionPrior prior = frozen ? LostStepPrior(ref.pose, u) : motion.Prior(ref.pose, u);
  const Eigen::Matrix3d cov = frozen ? LostStepCovariance(u) : motion.RelativeCovariance(u);
  SearchResult r = SearchMotionCorrection(ref.map, threshold_q, prior, cov, scan.match_points,
                                          options.search, false, &pool);
  // A poor match whose truth may lie outside the step's window (the motion model too sure of a
  // step): the same search over a wider window, taken when it explains much more of the scan.
  // Only where the step's window is its sigmas' (not clamped): a clamped window is a long step's,
  // whose wider one would only add aliases.
  const WindowSigmas sigmas = StepWindowSigmas(cov, options.search);
  const bool unclamped =
      sigmas.linear < options.search.max_linear && sigmas.angular < options.search.max_angular;
  if (options.search.widen_ratio > 0.0 && unclamped &&
      r.score_fraction < options.search.widen_ratio * search_average) {
    SearchOptions wider = options.search;
    wider.window_sigmas *= options.search.widen_factor;
    wider.max_angular = std::max(wider.max_angular, options.search.widen_max_angular);
    const SearchResult w = SearchMotionCorrection(ref.map, threshold_q, prior, cov,
                                                  scan.match_points, wider, false, &pool);
    report.widen_searched = true;
    if (w.score_fraction >= r.score_fraction + 0.5 * (search_average - r.score_fraction)) {
      r = w;
      report.widened = true;
    }
  }
  report.search_score_fraction = r.score_fraction;
  // Lost: the map explains far less of this scan at the best pose of the step's window than it
  // explained of the scans before. Search every heading and a wider area; take that pose only
  // where it explains as much of the scan as a normal update does.
  report.search_score_average = search_average;
  const double floor = options.search.recover_ratio * search_average;
  if (floor > 0.0 && r.score_fraction < floor) {
    report.recovery_searched = true;
    // The odometry of this step may be wrong (a frozen or late encoder): the search is judged
    // under LostStepPrior, not the step's own density, which would hold it at the odometry (a
    // frozen encoder reports no motion, and sigma is then 5 mm).
    const SearchResult wide =
        SearchMotionCorrection(ref.map, threshold_q, LostStepPrior(ref.pose, u), cov,
                               scan.match_points, options.search, true, &pool);
    report.recovery_score_fraction = wide.score_fraction;
    if (wide.score_fraction >= options.search.recover_accept * search_average &&
        wide.score_fraction > r.score_fraction) {
      r = wide;
      report.recovered = true;
      lost_step = true;
    }
  }
  *correction = r.correction;
  // An average over about the last ten updates: it follows the scene (a cropped scan explains
  // less than a full one) but not one bad update.
  search_average =
      search_average > 0.0 ? 0.9 * search_average + 0.1 * r.score_fraction : r.score_fraction;
  return true;
}

// RbpfOptions::match.within_reach: the previous update's scan mapped walls up to its farthest
// return (mapped_reach); since then the robot moved u.trans (a cell more for rounding). The search
// runs on the returns within that reach, none of which lies past what the map holds, and the
// farther returns are judged at the pose it found on the best particle's map; at the end of the
// sensor's range, besides, on its map as it was a max range of travel ago or where a recent scan
// saw them well inside its range and field of view (else a return just past the end of a wall
// the last scans mapped would count and pull the pose back). At the odometry's pose, a heading
// error would move the far returns off the walls they see and drop exactly the returns that would
// correct it. One set for every particle, chosen before any of them is scored.
bool RbpfSlam::Impl::SearchAndKeepReachable(const OdometryDelta& u, PreparedScan* prepared,
                                            Pose2* correction) {
  const double reach = mapped_reach - u.trans - options.map.resolution;
  PreparedScan near = *prepared;
  KeepReturnsWithin(reach, &near);
  const bool searched = SearchCorrection(near, u, correction);
  const Particle& ref = particles[static_cast<std::size_t>(best)];
  // The band where the last scans' walls end: beyond the reach the scans would have had, had
  // they seen to the end of the sensor's range. Nearer, the reach is short only because the last
  // scans saw little (a turn away from open space), and a wall there is well inside their range.
  const double edge =
      std::max(reach, options.scan.max_usable_range - u.trans - options.map.resolution);
  // Scored across their wall only (match.along_weight): the returns in that band, whose wall the
  // map holds only to where the last scans' range ended. Nearer, the wall runs on past them, and
  // the distance along it is as true as the one across.
  if (options.match.along_weight < 1.0) ForgetNormalsWithin(edge, prepared);
  if (!options.match.reach_history) {
    KeepReachableReturns(ref.map, static_cast<float>(options.map.occupied_log_odds),
                         SearchPose(searched, *correction, u), reach, prepared);
    return searched;
  }
  // The farther returns count on walls of the live map that the map held a max range of travel
  // ago (slam/map_history.hpp: a place seen before) or that a scan since saw well inside its
  // reach: not the end of a wall the last scans mapped.
  const TiledGrid* old_map = reach_history.At(travel + u.trans);
  std::vector<ScanView> views;
  views.reserve(recent_views.size());
  for (const RecentView& v : recent_views) views.push_back(v.view);
  KeepReachableReturns(old_map, ref.map, views, options.map.resolution,
                       static_cast<float>(options.map.occupied_log_odds),
                       SearchPose(searched, *correction, u), reach, edge, prepared);
  return searched;
}

void RbpfSlam::Impl::UpdateParticle(int i, const PreparedScan& scan, const OdometryDelta& u,
                                    double heading_sweep, const Pose2* correction,
                                    std::int64_t stamp) {
  RandomStream rng(DeriveStreamSeed(seed, update_index, static_cast<std::uint64_t>(i)));
  Particle& p = particles[static_cast<std::size_t>(i)];
  const Pose2 previous = p.pose;
  // Eq. (2): the odometry prediction x-bar, drawn from the motion model.
  const Pose2 predicted = motion.Sample(previous, u, rng);
  Pose2 x = predicted;
  double log_eta = 0.0;
  const MotionPrior prior = motion.Prior(previous, u);
  // A step whose odometry the recovery search overruled is proposed under the prior the search
  // used; `prior` (the odometry's own) still measures the disagreement reported.
  const MotionPrior step_prior = lost_step ? LostStepPrior(previous, u) : prior;
  Pose2 start = predicted;
  if (correction) {
    // The wide search's correction applied to this particle: climb from it when it scores better
    // on the particle's own map than the motion-model sample (same objective as the search).
    const Pose2 corrected = Compose(previous, *correction);
    auto objective = [&](const Pose2& x) {
      return matcher.Score(p.map, x, scan.match_points) +
             options.search.prior_weight * step_prior.LogLikelihood(x);
    };
    if (objective(corrected) > objective(predicted)) start = corrected;
  }
  const MatchResult match =
      matcher.Match(p.map, start, scan.match_points, &step_prior, heading_sweep);  // eq. (11)
  if (scan.match_points.empty() || match.score < options.match.min_score) {
    // Poor match: the motion model is the proposal, and the weight is the likelihood at the sample.
    log_eta = matcher.LogLikelihood(p.map, predicted, scan.likelihood_points);
    fell_back[static_cast<std::size_t>(i)] = 1;
    if (options.calibration.enabled) {
      scan_along[static_cast<std::size_t>(i)] = scan_turn[static_cast<std::size_t>(i)] = {};
    }
  } else {
    // Eq. (13)-(15) over K poses around the matched pose, then eq. (16).
    const std::vector<Pose2> points =
        ProposalPoints(match.pose, options.proposal.samples, options.proposal.step_linear,
                       options.proposal.step_angular);
    std::vector<double> log_w(points.size());
    for (std::size_t j = 0; j < points.size(); ++j) {
      log_w[j] = matcher.LogLikelihood(p.map, points[j], scan.likelihood_points) +
                 step_prior.LogLikelihood(points[j]);
    }
    if (options.calibration.enabled) EstimateScanStep(i, previous, match.pose, u);
    const GaussianProposal g = FitProposal(points, log_w);
    x = SampleProposal(g, options.proposal.min_sigma_linear, options.proposal.min_sigma_angular,
                       rng, options.proposal.sample_scale);
    log_eta = g.log_eta + log_lattice_volume;
    fell_back[static_cast<std::size_t>(i)] = 0;
  }
  // Eq. (17) in log space. The returns of a scan are not independent (neighbouring beams see the
  // same wall, the map has errors), so the product of their densities is far too sharp for
  // weighting particles against each other: the weight uses eta^(1 / likelihood_temperature).
  p.log_weight += log_eta / options.likelihood.temperature;
  p.pose = x;
  // Report: the Mahalanobis distance of the new pose from the prediction, log p = -d^2/2 + c.
  const double log_peak = prior.LogLikelihood(prior.Mean());
  disagreement[static_cast<std::size_t>(i)] =
      std::sqrt(std::max(0.0, 2.0 * (log_peak - prior.LogLikelihood(x))));
  score_fraction[static_cast<std::size_t>(i)] =
      scan.match_points.empty() ? 0.0 : match.score / static_cast<double>(scan.match_points.size());
  IntegrateScan(p.map, x, scan, options.map.log_odds);  // eq. (21)-(26)
  p.path = std::make_shared<PathNode>(StampedPose{stamp, x}, std::move(p.path));
}

void RbpfSlam::Impl::EstimateScanStep(int i, const Pose2& previous, const Pose2& matched,
                                      const OdometryDelta& u) {
  // The scan's own estimate of the motion, without the prior the climb and the proposal use: a
  // Newton step on the tempered log-likelihood (eq. (13)'s p(z | m, x)^(1/T), T the weights'
  // temperature: the returns are not independent) from the matched pose, along the direction of
  // travel and in heading, by central differences over the proposal's lattice steps. The
  // curvature is its information; a flat or convex likelihood (a corridor's length) gives 0.
  // Only calibration_points: returns on walls the scans of the last established_travel saw too.
  const Particle& p = particles[static_cast<std::size_t>(i)];
  const double t = options.likelihood.temperature;
  const std::vector<MatchPoint>& near = calibration_points;
  const double l0 = matcher.LogLikelihood(p.map, matched, near) / t;
  // The step and its curvature at offsets +-h along d (metres and radians per unit of h).
  auto newton = [&](const Pose2& d, double h) {
    const Pose2 plus{matched.x + h * d.x, matched.y + h * d.y,
                     NormalizeAngle(matched.theta + h * d.theta)};
    const Pose2 minus{matched.x - h * d.x, matched.y - h * d.y,
                      NormalizeAngle(matched.theta - h * d.theta)};
    const double lp = matcher.LogLikelihood(p.map, plus, near) / t;
    const double lm = matcher.LogLikelihood(p.map, minus, near) / t;
    const double curvature = -(lp - 2.0 * l0 + lm) / (h * h);
    ScanStepEstimate e;
    if (curvature > 0.0) {
      e.information = curvature;
      e.value = (lp - lm) / (2.0 * h) / curvature;  // offset from the matched pose
    }
    return e;
  };
  // Evidence only where the log-likelihood is quadratic at the scale of the offsets: the step at
  // half the offset agrees within a quarter of it, and the two curvatures within a factor of
  // two. A return's look-up (eq. (11)) sees only the 3 x 3 cells around it, so the likelihood
  // jumps where a wall enters or leaves a return's window (a pillar's edge, the wall it hid, a
  // wall's mapped end); a Newton step across such a jump is no estimate of the optimum, and the
  // jumps along a corridor lean one way: from every update, exact odometry along
  // PillarCorridor() taught a scale 1.3 % long (slam/rbpf_calibration_test.cpp).
  auto estimate = [&](const Pose2& d, double h) {
    const ScanStepEstimate full = newton(d, h);
    if (!(full.information > 0.0)) return ScanStepEstimate{};
    const ScanStepEstimate half = newton(d, 0.5 * h);
    const bool quadratic =
        half.information > 0.0 && std::abs(half.value - full.value) <= 0.25 * h &&
        half.information <= 2.0 * full.information && full.information <= 2.0 * half.information;
    return quadratic ? full : ScanStepEstimate{};
  };
  const double heading = previous.theta + u.rot1;  // the direction of travel, map frame
  const double ex = std::cos(heading), ey = std::sin(heading);
  ScanStepEstimate along = estimate({ex, ey, 0.0}, options.proposal.step_linear);
  along.value += (matched.x - previous.x) * ex + (matched.y - previous.y) * ey;
  ScanStepEstimate turn = estimate({0.0, 0.0, 1.0}, options.proposal.step_angular);
  turn.value += NormalizeAngle(matched.theta - previous.theta);
  scan_along[static_cast<std::size_t>(i)] = along;
  scan_turn[static_cast<std::size_t>(i)] = turn;
}

MotionPrior RbpfSlam::Impl::LostStepPrior(const Pose2& previous, const OdometryDelta& u) const {
  return MotionPrior(previous, ApplyMotion(Pose2{}, u), LostStepCovariance(u));
}

Eigen::Matrix3d RbpfSlam::Impl::LostStepCovariance(const OdometryDelta& u) const {
  // A base cannot brake in one update: an odometry step shorter than the filter's last one, by
  // more than the step's own translation noise explains (window_sigmas of it), is what an encoder
  // that stalled for part of the interval reports. Stalled for a fraction f, the base made about
  // f of its last step unseen (translation and turn), and that is the spread added. A longer step
  // is not widened (its own density grows with it), nor a turn on the spot from standstill: a wide
  // heading prior there lets a symmetric room's half-turn alias through.
  const double last = std::hypot(last_motion.x, last_motion.y);
  const double f = last > 0.0 ? LostStepShortfall(u) / last : 0.0;
  const double linear = f * last, angular = f * std::abs(last_motion.theta);
  Eigen::Matrix3d cov = motion.RelativeCovariance(u);
  cov += Eigen::Vector3d(linear * linear, linear * linear, angular * angular).asDiagonal();
  return cov;
}

double RbpfSlam::Impl::LostStepShortfall(const OdometryDelta& u) const {
  const double last = std::hypot(last_motion.x, last_motion.y);
  const double noise = options.search.window_sigmas * motion.Sigmas(u)(1);
  return std::max(0.0, last - u.trans - noise);
}

Pose2 RbpfSlam::Impl::SearchPose(bool searched, const Pose2& correction,
                                 const OdometryDelta& u) const {
  const Pose2& pose = particles[static_cast<std::size_t>(best)].pose;
  return searched ? Compose(pose, correction) : ApplyMotion(pose, u);
}

double RbpfSlam::Impl::HeadingSweep(const OdometryDelta& u) const {
  // Over a short translation the direction of travel, hence rot1, is ill-defined, and an odometry
  // model built on (rot1, trans, rot2) can be off by up to rot_from_rot * pi in each turn (the
  // benchmark's corruption is): sweep the heading then, and whenever 3 sigma exceeds a climb step.
  const double sigma = std::sqrt(motion.RelativeCovariance(u)(2, 2));
  double sweep = 3.0 * sigma;
  if (std::abs(u.trans) < options.match.sweep_below_trans) {
    sweep = std::max(sweep, 3.0 * std::sqrt(2.0) * options.motion.rot_from_rot * M_PI);
  }
  sweep = std::min(sweep, options.match.sweep_max);
  return sweep > options.match.step_angular ? sweep : 0.0;
}

}  // namespace testbed::slam
