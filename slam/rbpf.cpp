#include "slam/rbpf.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <unordered_set>

#include "slam/correlative_search.hpp"
#include "slam/grid_render.hpp"
#include "slam/map_update.hpp"
#include "slam/motion_model.hpp"
#include "slam/path_tree.hpp"
#include "slam/prepared_scan.hpp"
#include "slam/proposal.hpp"
#include "slam/random.hpp"
#include "slam/resampling.hpp"
#include "slam/scan_matcher.hpp"
#include "slam/thread_pool.hpp"
#include "slam/tiled_grid.hpp"
#include "slam/update_gate.hpp"

namespace testbed::slam {

namespace {

struct Particle {
  Pose2 pose;                      // current pose x_k^i, map frame
  double log_weight = 0.0;         // log w_k^i, normalised after each update (eq. (18))
  TiledGrid map;                   // m^i, tiles shared copy-on-write with relatives
  std::shared_ptr<PathNode> path;  // newest node of x_(1:k)^i
  explicit Particle(double resolution) : map(resolution) {}
};

MotionNoise NoiseFrom(const RbpfOptions& o) {
  MotionNoise n;
  n.rot_from_rot = o.alpha_rot_from_rot;
  n.rot_from_trans = o.alpha_rot_from_trans;
  n.trans_from_trans = o.alpha_trans_from_trans;
  n.trans_from_rot = o.alpha_trans_from_rot;
  n.min_sigma_rot = o.motion_min_sigma_rot;
  n.min_sigma_trans = o.motion_min_sigma_trans;
  return n;
}

MatcherOptions MatcherFrom(const RbpfOptions& o) {
  MatcherOptions m;
  m.resolution = o.resolution;
  m.occupied_log_odds = o.occupied_log_odds;
  m.score_sigma = o.match_sigma;
  m.likelihood_sigma = o.likelihood_sigma;
  m.step_linear = o.match_step_linear;
  m.step_angular = o.match_step_angular;
  m.refinements = o.match_refinements;
  m.prior_weight = o.match_prior_weight;
  m.sweep_prior_weight = o.match_sweep_prior_weight;
  m.coarse_score_sigma = o.match_sigma_coarse;
  m.coarse_levels = o.match_coarse_levels;
  m.front_check = o.match_front_check;
  return m;
}

const RbpfOptions& Validated(const RbpfOptions& o) {
  const std::string error = RbpfOptionsError(o);
  if (!error.empty()) throw std::invalid_argument("RbpfSlam: " + error);
  return o;
}

}  // namespace

struct RbpfSlam::Impl {
  Impl(const RbpfOptions& o, std::uint64_t s, int threads)
      : options(Validated(o)),
        seed(s),
        pool(threads),
        gate(GateFor(o)),
        motion(NoiseFrom(o)),
        matcher(MatcherFrom(o)),
        prepare{o.max_range, o.max_usable_range, o.no_return_range, o.match_beams,
                o.likelihood_beams},
        log_odds{o.log_odds_occupied, o.log_odds_free, o.log_odds_clamp},
        // eq. (15) approximates an integral over poses by a sum over the lattice: its cell volume.
        log_lattice_volume(
            std::log(o.proposal_step_linear * o.proposal_step_linear * o.proposal_step_angular)),
        threshold_q(QuantiseLogOdds(o.occupied_log_odds)),
        search{o.search_sigma,      o.search_window_sigmas, o.search_min_linear,
               o.search_max_linear, o.search_min_angular,   o.search_max_angular,
               o.search_range,      o.search_prior_weight,  o.search_recover_linear} {}

  void Initialise(const LaserScan& scan, const OdometryReading& odom);
  void CheckExtent(const Pose2& odom) const;
  void Update(const LaserScan& scan, const OdometryDelta& u);
  void UpdateParticle(int i, const PreparedScan& scan, const OdometryDelta& u, double heading_sweep,
                      const Pose2* correction, std::int64_t stamp);
  bool SearchCorrection(const PreparedScan& scan, const OdometryDelta& u, Pose2* correction);
  double HeadingSweep(const OdometryDelta& u) const;
  void NormaliseAndResample();
  Pose2 WeightedMean() const;

  const RbpfOptions options;
  const std::uint64_t seed;
  ThreadPool pool;
  UpdateGate gate;  // which scans are processed
  const MotionModel motion;
  const ScanMatcher matcher;
  const PrepareOptions prepare;
  const LogOddsUpdate log_odds;
  const double log_lattice_volume;
  const int threshold_q;  // occupied_log_odds in fixed point, for the search's field
  const SearchOptions search;

  std::vector<Particle> particles;
  std::vector<double> weights;         // normalised, eq. (18)
  std::vector<char> fell_back;         // per particle, last update used the motion model
  std::vector<double> disagreement;    // per particle, Mahalanobis distance to the prediction
  std::vector<double> score_fraction;  // per particle, match score per matched return
  UpdateReport report;          // of the last update; SearchCorrection fills its search figures
  double search_average = 0.0;  // moving average of the search's score per return
  bool initialised = false;
  Pose2 update_odom;               // odometry of the last processed scan
  Pose2 first_odom;                // odometry of the first scan: the centre of the allowed extent
  std::uint64_t update_index = 0;  // derives the random streams of each update
  int processed = 0;
  int resamplings = 0;
  long long fallbacks = 0;
  double n_eff = 0.0;
  int best = 0;
};

void RbpfSlam::Impl::Initialise(const LaserScan& scan, const OdometryReading& odom) {
  // Step 1: N particles, equal weights, at the first odometry pose (the map frame is the odometry
  // frame at the first scan); the first scan builds one map that all particles share.
  const int n = options.particles;
  Particle first(options.resolution);
  first.pose = odom.pose;
  IntegrateScan(first.map, first.pose, PrepareScan(scan, prepare), log_odds);
  first.path = std::make_shared<PathNode>(StampedPose{scan.stamp_ns, first.pose}, nullptr);
  particles.assign(static_cast<std::size_t>(n), first);
  weights.assign(static_cast<std::size_t>(n), 1.0 / n);
  fell_back.assign(static_cast<std::size_t>(n), 0);
  disagreement.assign(static_cast<std::size_t>(n), 0.0);
  score_fraction.assign(static_cast<std::size_t>(n), 0.0);
  n_eff = n;
  update_odom = first_odom = odom.pose;
  initialised = true;
  processed = 1;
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

bool RbpfSlam::Impl::SearchCorrection(const PreparedScan& scan, const OdometryDelta& u,
                                      Pose2* correction) {
  if (search.kernel_sigma <= 0.0 || scan.match_points.empty()) return false;
  const Particle& ref = particles[static_cast<std::size_t>(best)];
  const MotionPrior prior = motion.Prior(ref.pose, u);
  const Eigen::Matrix3d cov = motion.RelativeCovariance(u);
  SearchResult r =
      SearchMotionCorrection(ref.map, threshold_q, prior, cov, scan.match_points, search);
  report.search_score_fraction = r.score_fraction;
  // Lost: the map explains far less of this scan at the best pose of the step's window than it
  // explained of the scans before. Search every heading and a wider area; take that pose only
  // where it explains as much of the scan as a normal update does.
  report.search_score_average = search_average;
  const double floor = options.search_recover_ratio * search_average;
  if (floor > 0.0 && r.score_fraction < floor) {
    report.recovery_searched = true;
    const SearchResult wide =
        SearchMotionCorrection(ref.map, threshold_q, prior, cov, scan.match_points, search, true);
    report.recovery_score_fraction = wide.score_fraction;
    if (wide.score_fraction >= options.search_recover_accept * search_average &&
        wide.score_fraction > r.score_fraction) {
      r = wide;
      report.recovered = true;
    }
  }
  *correction = r.correction;
  // An average over about the last ten updates: it follows the scene (a cropped scan explains
  // less than a full one) but not one bad update.
  search_average =
      search_average > 0.0 ? 0.9 * search_average + 0.1 * r.score_fraction : r.score_fraction;
  return true;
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
  Pose2 start = predicted;
  if (correction) {
    // The wide search's correction applied to this particle: climb from it when it scores better
    // on the particle's own map than the motion-model sample (same objective as the search).
    const Pose2 corrected = Compose(previous, *correction);
    auto objective = [&](const Pose2& x) {
      return matcher.Score(p.map, x, scan.match_points) +
             search.prior_weight * prior.LogLikelihood(x);
    };
    if (objective(corrected) > objective(predicted)) start = corrected;
  }
  const MatchResult match =
      matcher.Match(p.map, start, scan.match_points, &prior, heading_sweep);  // eq. (11)
  if (scan.match_points.empty() || match.score < options.min_score) {
    // Poor match: the motion model is the proposal, and the weight is the likelihood at the sample.
    log_eta = matcher.LogLikelihood(p.map, predicted, scan.likelihood_points);
    fell_back[static_cast<std::size_t>(i)] = 1;
  } else {
    // Eq. (13)-(15) over K poses around the matched pose, then eq. (16).
    const std::vector<Pose2> points =
        ProposalPoints(match.pose, options.proposal_samples, options.proposal_step_linear,
                       options.proposal_step_angular);
    std::vector<double> log_w(points.size());
    for (std::size_t j = 0; j < points.size(); ++j) {
      log_w[j] = matcher.LogLikelihood(p.map, points[j], scan.likelihood_points) +
                 prior.LogLikelihood(points[j]);
    }
    const GaussianProposal g = FitProposal(points, log_w);
    x = SampleProposal(g, options.proposal_min_sigma_linear, options.proposal_min_sigma_angular,
                       rng);
    log_eta = g.log_eta + log_lattice_volume;
    fell_back[static_cast<std::size_t>(i)] = 0;
  }
  // Eq. (17) in log space. The returns of a scan are not independent (neighbouring beams see the
  // same wall, the map has errors), so the product of their densities is far too sharp for
  // weighting particles against each other: the weight uses eta^(1 / likelihood_temperature).
  p.log_weight += log_eta / options.likelihood_temperature;
  p.pose = x;
  // Report: the Mahalanobis distance of the new pose from the prediction, log p = -d^2/2 + c.
  const double log_peak = prior.LogLikelihood(prior.Mean());
  disagreement[static_cast<std::size_t>(i)] =
      std::sqrt(std::max(0.0, 2.0 * (log_peak - prior.LogLikelihood(x))));
  score_fraction[static_cast<std::size_t>(i)] =
      scan.match_points.empty() ? 0.0 : match.score / static_cast<double>(scan.match_points.size());
  IntegrateScan(p.map, x, scan, log_odds);  // eq. (21)-(26)
  p.path = std::make_shared<PathNode>(StampedPose{stamp, x}, std::move(p.path));
}

void RbpfSlam::Impl::NormaliseAndResample() {
  const int n = static_cast<int>(particles.size());
  std::vector<double> log_w(particles.size());
  for (int i = 0; i < n; ++i)
    log_w[static_cast<std::size_t>(i)] = particles[static_cast<std::size_t>(i)].log_weight;
  weights = NormalizeLogWeights(log_w);        // eq. (18)
  n_eff = slam::EffectiveSampleSize(weights);  // eq. (19)
  best = static_cast<int>(std::max_element(weights.begin(), weights.end()) - weights.begin());
  // Report: the best particle's own figures, before resampling moves it.
  report.odometry_disagreement_sigma = disagreement[static_cast<std::size_t>(best)];
  report.match_score_fraction = score_fraction[static_cast<std::size_t>(best)];
  for (int i = 0; i < n; ++i) {
    particles[static_cast<std::size_t>(i)].log_weight =
        std::log(weights[static_cast<std::size_t>(i)]);
  }
  if (n_eff >= options.resample_threshold * n) return;
  // Algorithm 1, with its own stream (slot n: no particle uses it).
  RandomStream rng(DeriveStreamSeed(seed, update_index, static_cast<std::uint64_t>(n)));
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
  report.resampled = true;
}

double RbpfSlam::Impl::HeadingSweep(const OdometryDelta& u) const {
  // Over a short translation the direction of travel, hence rot1, is ill-defined, and an odometry
  // model built on (rot1, trans, rot2) can be off by up to rot_from_rot * pi in each turn (the
  // benchmark's corruption is): sweep the heading then, and whenever 3 sigma exceeds a climb step.
  const double sigma = std::sqrt(motion.RelativeCovariance(u)(2, 2));
  double sweep = 3.0 * sigma;
  if (std::abs(u.trans) < options.match_sweep_below_trans) {
    sweep = std::max(sweep, 3.0 * std::sqrt(2.0) * options.alpha_rot_from_rot * M_PI);
  }
  sweep = std::min(sweep, options.match_sweep_max);
  return sweep > options.match_step_angular ? sweep : 0.0;
}

void RbpfSlam::Impl::Update(const LaserScan& scan, const OdometryDelta& u) {
  const PreparedScan prepared = PrepareScan(scan, prepare);
  report = UpdateReport{};
  const int n = static_cast<int>(particles.size());
  const double sweep = HeadingSweep(u);
  Pose2 correction;
  const bool searched = SearchCorrection(prepared, u, &correction);
  pool.ParallelFor(n, [&](int i) {
    UpdateParticle(i, prepared, u, sweep, searched ? &correction : nullptr, scan.stamp_ns);
  });
  int fell = 0;
  for (char f : fell_back) fell += f;
  fallbacks += fell;
  NormaliseAndResample();
  // Report (the search, the best particle's figures and resampling are in already): the weights
  // are normalised now.
  report.stamp_ns = scan.stamp_ns;
  report.n_eff = n_eff;
  report.fallbacks = fell;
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
  const OdometryDelta u = DecomposeMotion(m.update_odom, odom.pose);
  m.update_odom = odom.pose;
  m.Update(scan, u);
  return true;
}

bool RbpfSlam::WouldUpdate(const Pose2& odometry) const {
  return impl_->gate.WouldAccept(odometry);
}

UpdateGate RbpfSlam::GateFor(const RbpfOptions& o) {
  return UpdateGate(o.linear_update, o.angular_update, o.update_every_scan);
}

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
  out.resolution = m.options.resolution;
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
