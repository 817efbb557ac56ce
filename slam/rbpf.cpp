#include "slam/rbpf.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <unordered_set>

#include "slam/correlative_search.hpp"
#include "slam/free_space_returns.hpp"
#include "slam/grid_render.hpp"
#include "slam/map_update.hpp"
#include "slam/motion_model.hpp"
#include "slam/path_tree.hpp"
#include "slam/prepared_scan.hpp"
#include "slam/proposal.hpp"
#include "slam/random.hpp"
#include "slam/rbpf_impl.hpp"
#include "slam/reachable_returns.hpp"
#include "slam/resampling.hpp"
#include "slam/scan_matcher.hpp"
#include "slam/thread_pool.hpp"
#include "slam/tiled_grid.hpp"
#include "slam/update_gate.hpp"

namespace testbed::slam {

namespace {

const RbpfOptions& Validated(const RbpfOptions& o) {
  const std::string error = RbpfOptionsError(o);
  if (!error.empty()) throw std::invalid_argument("RbpfSlam: " + error);
  return o;
}

}  // namespace

RbpfSlam::Impl::Impl(const RbpfOptions& o, std::uint64_t s, int threads)
    : options(Validated(o)),
      seed(s),
      pool(threads),
      gate(GateFor(o)),
      motion(o.motion),
      matcher(o.match, o.map, o.likelihood),
      // eq. (15) approximates an integral over poses by a sum over the lattice: its cell volume.
      log_lattice_volume(
          std::log(o.proposal.step_linear * o.proposal.step_linear * o.proposal.step_angular)),
      threshold_q(QuantiseLogOdds(o.map.occupied_log_odds)),
      calibration(o.calibration),
      // A max range of travel: the walls ahead of the robot were not mapped then. Eight maps
      // along it at most.
      reach_history(std::max(o.scan.max_usable_range, o.map.resolution),
                    std::max(o.scan.max_usable_range, o.map.resolution) / 8.0) {}

void RbpfSlam::Impl::Initialise(const LaserScan& scan, const OdometryReading& odom) {
  // Step 1: N particles, equal weights, at the first odometry pose (the map frame is the odometry
  // frame at the first scan); the first scan builds one map that all particles share.
  const int n = options.particles;
  Particle first(options.map.resolution);
  first.pose = odom.pose;
  IntegrateScan(first.map, first.pose, PrepareScan(scan, options.scan), options.map.log_odds);
  first.path = std::make_shared<PathNode>(StampedPose{scan.stamp_ns, first.pose}, nullptr);
  particles.assign(static_cast<std::size_t>(n), first);
  weights.assign(static_cast<std::size_t>(n), 1.0 / n);
  fell_back.assign(static_cast<std::size_t>(n), 0);
  disagreement.assign(static_cast<std::size_t>(n), 0.0);
  score_fraction.assign(static_cast<std::size_t>(n), 0.0);
  scan_along.assign(static_cast<std::size_t>(n), ScanStepEstimate{});
  scan_turn.assign(static_cast<std::size_t>(n), ScanStepEstimate{});
  n_eff = n;
  if (options.loop.enabled) kept_scans.push_back(scan);
  update_odom = first_odom = odom.pose;
  update_odom_ns = odom.stamp_ns;
  if (options.match.within_reach) {
    mapped_reach = FarthestReturn(scan, options.scan.max_usable_range);
    if (options.match.reach_history) {
      reach_history.Add(travel, first.map);
      AddRecentView(scan, first.pose);
    }
  }
  initialised = true;
  processed = 1;
}

void RbpfSlam::Impl::AddRecentView(const LaserScan& scan, const Pose2& base) {
  recent_views.push_back({travel, ViewOf(scan, base, options.scan.max_usable_range)});
  const double kept = reach_history.lag() + reach_history.spacing();
  while (recent_views.size() > kMaxRecentViews ||
         (recent_views.size() > 1 && recent_views.front().travel < travel - kept))
    recent_views.pop_front();
}

void RbpfSlam::Impl::CheckExtent(const Pose2& odom) const {
  const bool finite = std::isfinite(odom.x) && std::isfinite(odom.y) && std::isfinite(odom.theta);
  const Pose2 origin = initialised ? first_odom : odom;
  const double half = 0.5 * options.max_map_extent;
  if (finite && std::abs(odom.x - origin.x) <= half && std::abs(odom.y - origin.y) <= half) return;
  // Every scan passes here: the message is built only for the one refused.
  auto text = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return std::string(buf);
  };
  const std::string pose = "(" + text(odom.x) + ", " + text(odom.y) + ", " + text(odom.theta) + ")";
  if (!finite) throw std::out_of_range("RbpfSlam: odometry pose " + pose + " is not finite");
  throw std::out_of_range("RbpfSlam: odometry pose " + pose + " lies more than " + text(half) +
                          " m from the first scan's (max_map_extent " +
                          text(options.max_map_extent) + " m): a corrupt odometry jump?");
}

void RbpfSlam::Impl::Normalise() {
  const int n = static_cast<int>(particles.size());
  std::vector<double> log_w(particles.size());
  for (int i = 0; i < n; ++i)
    log_w[static_cast<std::size_t>(i)] = particles[static_cast<std::size_t>(i)].log_weight;
  weights = NormalizeLogWeights(log_w);        // eq. (18)
  n_eff = slam::EffectiveSampleSize(weights);  // eq. (19)
  best = static_cast<int>(std::max_element(weights.begin(), weights.end()) - weights.begin());
  for (int i = 0; i < n; ++i) {
    particles[static_cast<std::size_t>(i)].log_weight =
        std::log(weights[static_cast<std::size_t>(i)]);
  }
}

void RbpfSlam::Impl::ObserveCalibration(const OdometryDelta& raw) {
  if (!options.calibration.enabled) return;
  // Not from a step the match may have got wrong: a recovery or widened search, a lost or frozen
  // step, most particles on the motion model. Not by the match's disagreement with the odometry:
  // that keeps the updates whose odometry erred the way its noise model allows, and biases k.
  const int n = static_cast<int>(particles.size());
  if (lost_step || report.recovered || report.widened || 2 * report.fallbacks > n) return;
  // The particles' estimates, each weighted by its weight (eq. (18)) and its information.
  auto combine = [&](const std::vector<ScanStepEstimate>& e) {
    ScanStepEstimate c;
    double sum = 0.0;
    for (std::size_t i = 0; i < e.size(); ++i) {
      c.information += weights[i] * e[i].information;
      sum += weights[i] * e[i].information * e[i].value;
    }
    if (c.information > 0.0) c.value = sum / c.information;
    return c;
  };
  report.scan_along = combine(scan_along);
  report.scan_turn = combine(scan_turn);
  calibration.Observe(raw, report.scan_along, report.scan_turn, update_seconds);
}

void RbpfSlam::Impl::NormaliseAndResample(const OdometryDelta& raw) {
  Normalise();
  // The calibration weighs the particles by this update's weights, before resampling copies them.
  ObserveCalibration(raw);
  report.odometry_trans = raw.trans;
  report.odometry_turn = NormalizeAngle(raw.rot1 + raw.rot2);
  report.translation_scale = calibration.translation_scale();
  report.rotation_scale = calibration.rotation_scale();
  report.drift_rate = calibration.drift_rate();
  // Report: the best particle's own figures, before resampling moves it.
  report.odometry_disagreement_sigma = disagreement[static_cast<std::size_t>(best)];
  report.match_score_fraction = score_fraction[static_cast<std::size_t>(best)];
  // Slot n of the update's streams: no particle uses it.
  if (ResampleIfNeeded(particles.size())) report.resampled = true;
}

bool RbpfSlam::Impl::ResampleIfNeeded(std::uint64_t slot) {
  const int n = static_cast<int>(particles.size());
  if (n_eff >= options.resample_threshold * n) return false;
  // Algorithm 1, with its own stream.
  RandomStream rng(DeriveStreamSeed(seed, update_index, slot));
  const std::vector<int> parents = SystematicResample(weights, rng.Uniform01());
  // The last copy of each parent takes the parent itself (a move): copying a grid copies its whole
  // tile index, one reference-count increment per tile.
  std::vector<int> copies_left(particles.size(), 0);
  for (int parent : parents) ++copies_left[static_cast<std::size_t>(parent)];
  std::vector<Particle> next;
  next.reserve(particles.size());
  int new_best = -1;
  for (int k = 0; k < n; ++k) {
    const int parent = parents[static_cast<std::size_t>(k)];
    Particle& source = particles[static_cast<std::size_t>(parent)];
    if (--copies_left[static_cast<std::size_t>(parent)] == 0) {
      next.push_back(std::move(source));
    } else {
      next.push_back(source);  // copies tile pointers only
    }
    next.back().log_weight = -std::log(static_cast<double>(n));
    if (parent == best && new_best < 0) new_best = k;
  }
  particles = std::move(next);
  weights.assign(particles.size(), 1.0 / n);
  best = new_best;  // the best particle has weight >= 1/N, so it has at least one copy
  ++resamplings;
  return true;
}

void RbpfSlam::Impl::Update(const LaserScan& scan, const OdometryDelta& u,
                            const OdometryDelta& raw) {
  PreparedScan prepared = PrepareScan(scan, options.scan);
  report = UpdateReport{};
  lost_step = false;
  const int n = static_cast<int>(particles.size());
  const double sweep = HeadingSweep(u);
  Pose2 correction;
  const bool searched = options.match.within_reach
                            ? SearchAndKeepReachable(u, &prepared, &correction)
                            : SearchCorrection(prepared, u, &correction);
  if (options.match.free_space_log_odds < 0.0 &&
      report.search_score_fraction >= options.search.widen_ratio * report.search_score_average) {
    // At the search's pose on the map it searched (the particles' own poses are not known yet).
    // With no search (none configured, or no returns within reach: both scores are 0 then), at
    // the odometry's: with the reach rule the returns kept then lie on mapped walls, so only the
    // map beams can be marked.
    report.free_space_returns =
        SetAsideFreeSpaceReturns(particles[static_cast<std::size_t>(best)].map, threshold_q,
                                 QuantiseLogOdds(options.match.free_space_log_odds),
                                 SearchPose(searched, correction, u), &prepared);
  }
  if (options.match.within_reach) {
    mapped_reach =
        std::max(FarthestReturn(scan, options.scan.max_usable_range), mapped_reach - u.trans);
  }
  if (options.calibration.enabled) {
    // A return farther out lands on a wall first mapped at the end of a recent scan's range,
    // whose likelihood pulls the pose back along it (the reach rule's far returns): a bias, not
    // evidence, for the odometry's scale.
    calibration_points =
        ReturnsWithin(prepared.likelihood_points, prepared.sensor,
                      options.scan.max_usable_range - options.calibration.established_travel);
  }
  const Pose2 best_before = particles[static_cast<std::size_t>(best)].pose;
  pool.ParallelFor(n, [&](int i) {
    UpdateParticle(i, prepared, u, sweep, searched ? &correction : nullptr, scan.stamp_ns);
  });
  last_motion = Between(best_before, particles[static_cast<std::size_t>(best)].pose);
  int fell = 0;
  for (char f : fell_back) fell += f;
  fallbacks += fell;
  report.fallbacks = fell;
  NormaliseAndResample(raw);
  if (options.match.within_reach && options.match.reach_history) {
    travel += u.trans;
    reach_history.Add(travel, particles[static_cast<std::size_t>(best)].map);
    AddRecentView(scan, particles[static_cast<std::size_t>(best)].pose);
  }
  // Report (the search, the best particle's figures and resampling are in already): the weights
  // are normalised now.
  report.stamp_ns = scan.stamp_ns;
  report.n_eff = n_eff;
  const Pose2 mean = WeightedMean();
  double var_xy = 0.0, var_theta = 0.0;
  for (std::size_t k = 0; k < particles.size(); ++k) {
    const Pose2& q = particles[k].pose;
    var_xy += weights[k] * ((q.x - mean.x) * (q.x - mean.x) + (q.y - mean.y) * (q.y - mean.y));
    const double dt = NormalizeAngle(q.theta - mean.theta);
    var_theta += weights[k] * dt * dt;
  }
  report.spread_xy = std::sqrt(var_xy);
  report.spread_theta = std::sqrt(var_theta);
  ++update_index;
  ++processed;
}

RbpfSlam::RbpfSlam(const RbpfOptions& options, std::uint64_t seed, int threads)
    : impl_(std::make_unique<Impl>(options, seed, threads)) {}

RbpfSlam::~RbpfSlam() = default;

bool RbpfSlam::AddScan(const LaserScan& scan, const OdometryReading& odom) {
  Impl& m = *impl_;
  m.CheckExtent(odom.pose);
  if (!m.gate.Accept(odom.pose)) return false;
  if (!m.initialised) {
    m.Initialise(scan, odom);
    return true;
  }
  const OdometryDelta raw = DecomposeMotion(m.update_odom, odom.pose);
  m.update_odom = odom.pose;
  // Out of order (the mapping loops drop such readings): no time, no drift.
  m.update_seconds = std::max(0.0, 1e-9 * static_cast<double>(odom.stamp_ns - m.update_odom_ns));
  m.update_odom_ns = odom.stamp_ns;
  m.Update(scan, m.calibration.Apply(raw, m.update_seconds), raw);
  if (m.options.loop.enabled) m.kept_scans.push_back(scan);  // for a loop's map rebuild
  return true;
}

bool RbpfSlam::WouldUpdate(const Pose2& odometry) const {
  return impl_->gate.WouldAccept(odometry);
}

UpdateGate RbpfSlam::GateFor(const RbpfOptions& o) { return UpdateGate(o.update); }

Pose2 RbpfSlam::Impl::WeightedMean() const {
  if (particles.empty()) return {};
  // Eq. (20); the heading is averaged as a unit vector (a plain mean breaks across +-pi).
  double x = 0.0, y = 0.0, c = 0.0, s = 0.0;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    const Pose2& p = particles[i].pose;
    x += weights[i] * p.x;
    y += weights[i] * p.y;
    c += weights[i] * std::cos(p.theta);
    s += weights[i] * std::sin(p.theta);
  }
  return {x, y, std::atan2(s, c)};
}

Pose2 RbpfSlam::Estimate() const { return impl_->WeightedMean(); }

std::vector<StampedPose> RbpfSlam::BestTrajectory() const {
  const Impl& m = *impl_;
  if (m.particles.empty()) return {};
  return PathToRoot(m.particles[static_cast<std::size_t>(m.best)].path.get());
}

ProbabilityGrid RbpfSlam::BestMap() const {
  const Impl& m = *impl_;
  ProbabilityGrid out;
  out.resolution = m.options.map.resolution;
  if (m.particles.empty()) return out;
  return RenderProbabilityGrid(m.particles[static_cast<std::size_t>(m.best)].map);
}

double RbpfSlam::EffectiveSampleSize() const { return impl_->n_eff; }
const UpdateReport& RbpfSlam::LastUpdate() const { return impl_->report; }
int RbpfSlam::ProcessedScans() const { return impl_->processed; }
int RbpfSlam::Resamplings() const { return impl_->resamplings; }
long long RbpfSlam::MotionModelFallbacks() const { return impl_->fallbacks; }

RbpfSlam::MapMemory RbpfSlam::MapMemoryUse() const {
  MapMemory m;
  m.tile_bytes = static_cast<long long>(sizeof(GridTile));
  std::unordered_set<const GridTile*> distinct;
  for (const Particle& p : impl_->particles) {
    p.map.ForEachTile([&](const GridTile* t) {
      ++m.tile_references;
      distinct.insert(t);
    });
  }
  m.distinct_tiles = static_cast<long long>(distinct.size());
  return m;
}

}  // namespace testbed::slam
