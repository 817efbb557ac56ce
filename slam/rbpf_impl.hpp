// The filter's state and its parts (internal to slam/rbpf.cpp and slam/rbpf_update.cpp): the
// particles, the components built from RbpfOptions, and the last update's figures.
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <vector>

#include "slam/correlative_search.hpp"
#include "slam/loop_observation.hpp"
#include "slam/map_history.hpp"
#include "slam/map_update.hpp"
#include "slam/motion_model.hpp"
#include "slam/odometry_calibration.hpp"
#include "slam/path_tree.hpp"
#include "slam/prepared_scan.hpp"
#include "slam/rbpf.hpp"
#include "slam/reachable_returns.hpp"
#include "slam/scan_matcher.hpp"
#include "slam/thread_pool.hpp"
#include "slam/tiled_grid.hpp"
#include "slam/update_gate.hpp"

namespace testbed::slam {

struct Particle {
  Pose2 pose;                      // current pose x_k^i, map frame
  double log_weight = 0.0;         // log w_k^i, normalised after each update (eq. (18))
  TiledGrid map;                   // m^i, tiles shared copy-on-write with relatives
  std::shared_ptr<PathNode> path;  // newest node of x_(1:k)^i
  explicit Particle(double resolution) : map(resolution) {}
};

struct RbpfSlam::Impl {
  Impl(const RbpfOptions& o, std::uint64_t s, int threads);

  void Initialise(const LaserScan& scan, const OdometryReading& odom);
  void CheckExtent(const Pose2& odom) const;
  // `u` is the calibrated step the filter uses; `raw` the odometry's own, for the calibration.
  void Update(const LaserScan& scan, const OdometryDelta& u, const OdometryDelta& raw);
  void UpdateParticle(int i, const PreparedScan& scan, const OdometryDelta& u, double heading_sweep,
                      const Pose2* correction, std::int64_t stamp);
  bool SearchCorrection(const PreparedScan& scan, const OdometryDelta& u, Pose2* correction);
  // RbpfOptions::match.within_reach: the search on the returns within reach, then the returns
  // kept (reachable, or on the map at the search's pose); returns whether the search ran.
  bool SearchAndKeepReachable(const OdometryDelta& u, PreparedScan* prepared, Pose2* correction);
  double HeadingSweep(const OdometryDelta& u) const;
  // The best particle's pose at this update as the search found it (its correction applied), or
  // moved by the odometry's step u when no search ran.
  Pose2 SearchPose(bool searched, const Pose2& correction, const OdometryDelta& u) const;
  // p(x | x_(k-1), u) of a step whose odometry the recovery overruled: the step's density,
  // widened by the motion a stalled encoder hid (u's shortfall against the best's last step).
  MotionPrior LostStepPrior(const Pose2& previous, const OdometryDelta& u) const;
  Eigen::Matrix3d LostStepCovariance(const OdometryDelta& u) const;  // LostStepPrior's
  // Metres: how much shorter u is than the best particle's last step, beyond u's own noise.
  double LostStepShortfall(const OdometryDelta& u) const;
  // Feeds `calibration` this update's evidence (the particles' scan-only estimates, weighted by
  // their weights and information) when the update is one whose match can be trusted.
  void ObserveCalibration(const OdometryDelta& raw);
  // scan_along[i], scan_turn[i] from particle i's matched pose and its map.
  void EstimateScanStep(int i, const Pose2& previous, const Pose2& matched, const OdometryDelta& u);
  // Eq. (18)-(19), the calibration's evidence (`raw`: the odometry's own step), Algorithm 1.
  void NormaliseAndResample(const OdometryDelta& raw);
  void Normalise();                           // eq. (18)-(19), the best particle
  bool ResampleIfNeeded(std::uint64_t slot);  // Algorithm 1 when N_eff is low; slot: its stream
  // slam/rbpf_loop.cpp: eq. (L1)-(L8).
  LoopOutcome ApplyLoop(const LoopObservation& z);
  double WeighByLoop(const std::vector<double>& d2, LoopOutcome* out);  // the best's d2 after
  void CorrectByLoop(const LoopObservation& z, LoopOutcome* out);
  void RestartFromPath(const std::vector<StampedPose>& path);
  Pose2 WeightedMean() const;
  // RbpfOptions::match.within_reach: records where the scan just processed saw (recent_views).
  void AddRecentView(const LaserScan& scan, const Pose2& base);

  const RbpfOptions options;
  const std::uint64_t seed;
  ThreadPool pool;
  UpdateGate gate;  // which scans are processed
  const MotionModel motion;
  const ScanMatcher matcher;
  const double log_lattice_volume;
  const int threshold_q;  // occupied_log_odds in fixed point, for the search's field

  std::vector<Particle> particles;
  std::vector<LaserScan> kept_scans;  // every processed scan, when options.loop.enabled
  // A loop no particle explained, waiting for a second one to confirm its correction.
  struct PendingLoop {
    int processed = -1;  // processed scans when it came; -1: none
    Pose2 pose;          // the best particle's pose then
    Pose2 target;        // where the loop put that pose
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  } pending_loop;
  std::vector<double> weights;         // normalised, eq. (18)
  std::vector<char> fell_back;         // per particle, last update used the motion model
  std::vector<double> disagreement;    // per particle, Mahalanobis distance to the prediction
  std::vector<double> score_fraction;  // per particle, match score per matched return
  // Per particle, the scan's own estimates of this update's motion along the direction of travel
  // and of its turn (only with options.calibration.enabled; information 0 on a fallback).
  std::vector<ScanStepEstimate> scan_along, scan_turn;
  // This update's likelihood returns nearer than max_usable_range less the calibration's
  // established_travel (only with options.calibration.enabled).
  std::vector<MatchPoint> calibration_points;
  OdometryCalibration calibration;  // the odometry's scales, learnt from the scan's estimates
  UpdateReport report;              // of the last update; SearchCorrection fills its search figures
  double search_average = 0.0;      // moving average of the search's score per return
  bool lost_step = false;           // this update's recovery search overruled its odometry
  Pose2 last_motion;                // last update: the motion of the particle best before it
  bool initialised = false;
  Pose2 update_odom;                // odometry of the last processed scan
  std::int64_t update_odom_ns = 0;  // its stamp
  double update_seconds = 0.0;      // this update's odometry step's duration (the drift's dt)
  // Metres: how far ahead of the robot the scans so far can have mapped walls: the last processed
  // scan's FarthestReturn, or the value before less the distance travelled since, if larger (a
  // scan that sees little does not forget what the ones before it mapped). Only with
  // RbpfOptions::match.within_reach.
  double mapped_reach = 0.0;
  // Metres travelled since the first scan (the odometry's steps), and the best particle's maps
  // along that travel: the returns beyond the reach are judged on the one a max range old
  // (slam/map_history.hpp). Only with match.within_reach and match.reach_history.
  double travel = 0.0;
  MapHistory reach_history;
  // The views of the scans processed in the last lag + spacing of travel (reach_history's),
  // oldest first, at most kMaxRecentViews.
  struct RecentView {
    double travel;
    ScanView view;
  };
  static constexpr std::size_t kMaxRecentViews = 64;
  std::deque<RecentView> recent_views;
  Pose2 first_odom;                // odometry of the first scan: the centre of the allowed extent
  std::uint64_t update_index = 0;  // derives the random streams of each update
  int processed = 0;
  int resamplings = 0;
  long long fallbacks = 0;
  double n_eff = 0.0;
  int best = 0;
};

}  // namespace testbed::slam
