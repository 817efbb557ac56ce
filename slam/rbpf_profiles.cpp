#include "slam/rbpf_profiles.hpp"

namespace testbed::slam {
namespace {

// The Xtion PRO LIVE's virtual scan (58 degrees, 4 m) on a Kobuki-class base with gyro-fused
// odometry. Chosen on scenarios/restaurant_loop.yaml seeds 1-3 (`testbed run`; issue 12's
// closing note has the variants tried); seeds 4-6 and the other scenarios were not used to
// choose.
RbpfOptions DepthCamera() {
  RbpfOptions o;
  o.particles = 30;
  o.update.linear = 0.25;         // m: a 58-degree, 4 m scan overlaps little after GMapping's 1 m
  o.update.angular = 0.2;         // rad
  o.scan.max_range = 4.0;         // m: the depth camera's useful range
  o.scan.max_usable_range = 3.5;  // m
  // The motion noise of a Kobuki-class base with gyro-fused heading, from the class's published
  // figures (the ones sim/error_presets.hpp's `realistic` follows): wheels calibrated once read
  // distance about 1 % off (UMBmark), a consumer MEMS gyro keeps about 0.05 deg/s of bias after
  // its start-up calibration (3 deg/min) and 0.5 % scale error. The sigmas below are about three
  // times those, so a unit worse than its datasheet, or slipping in a turn, stays inside them.
  o.motion.rot_from_rot = 0.03;      // rad/rad
  o.motion.rot_from_trans = 0.015;   // rad/m
  o.motion.trans_from_trans = 0.05;  // m/m
  // The narrow scan is trusted less than a lidar's: matching keeps the odometry prior (weight 1)
  // and does not sweep headings.
  o.match.prior_weight = 1.0;
  o.match.sweep_max = 0.0;  // rad
  // A 4 m scan reaches little beyond what the updates before mapped: match only what they could
  // have mapped, or what the map holds (slam/reachable_returns.hpp; issue 15's closing note).
  o.match.within_reach = true;
  // The returns at the end of the range beyond that reach count by their distance across their
  // wall only (point to line, normals fitted over 0.3 m of the scan): the wall there ends where
  // the last scans' range ended, and its distance along pulls every step short. Realistic errors,
  // seeds 49-72 (used for no choice): corridor 0.205 -> 0.150 m, the other scenarios within
  // +0.004 m (docs/ROBUSTNESS.md, far returns across their wall).
  o.scan.normal_radius = 0.3;  // m
  o.match.along_weight = 0.0;
  // People walk through the restaurant in front of the narrow scan: returns in space the map holds
  // as free are set aside (slam/free_space_returns.hpp). Busy restaurant, seeds 9-16, which no
  // choice used: docs/ROBUSTNESS.md. Not for the lidar: at its 30 m and longer steps a small pose
  // error already puts far returns in free space, and setting them aside loses the correction
  // (the CARMEN tuning cells, same page).
  o.match.free_space_log_odds = -2.0;
  // The narrow scan fixes the distance travelled only where a pillar, a door frame or a corner is
  // in view; between them the wheels' scale error passes into the path. Learn that scale from the
  // stretches the scan fixed (slam/odometry_calibration.hpp).
  o.calibration.enabled = true;
  // And the heading's drift: a gyro's bias turns the fused heading at a constant rate, 0.05 deg/s
  // after a consumer MEMS gyro's start-up calibration (3 deg/min; sim/README.md has the sources),
  // which the narrow scan cannot hold along a corridor. The prior's sigma is twice that; the
  // evidence is capped at 0.006 deg/s, under a MEMS gyro's in-run bias stability (0.007 deg/s
  // over 100 s). Seeds 1-8 chose nothing but the form; seeds 160-167 and 170-177 (used for no
  // choice of it): docs/ROBUSTNESS.md, the gyro's drift.
  o.calibration.drift_sigma = 0.00175;  // rad/s, 0.100 deg/s
  // The color image closes loops the narrow scan cannot (docs/LOOP_CLOSURE.md).
  o.loop.enabled = true;
  // Eq. (16) draws at a tenth of the fitted spread, with floors of 0.01 deg (a third to a half of
  // a MEMS gyro's angle noise over one update) and 1 mm that only keep the Gaussian proper: each
  // particle's pose is in effect its fitted mean, and the particles differ by where the motion
  // model's draw of eq. (2) started their climbs. Where the 58-degree scan says little (a heading
  // within a fraction of a degree, a distance along a wall) the fitted Gaussian is the motion
  // model's, three times and more a gyro-fused base's real error, and a draw of half of it plus
  // the lidar's floors (0.11 deg, 5 mm) walked the corridor's heading by 0.14 deg an update
  // against the truth, with realistic and perfect sensors alike (0.03 and 0.024 deg with this
  // draw). One form tried, on seeds 1-4; seeds 220-227 and 230-237 (used
  // for no choice): docs/ROBUSTNESS.md, the proposal's draw.
  o.proposal.sample_scale = 0.1;
  o.proposal.min_sigma_angular = 0.0002;  // rad
  o.proposal.min_sigma_linear = 0.001;    // m
  return o;
}

}  // namespace

bool RbpfProfile(const std::string& name, RbpfOptions* options) {
  if (name == "lidar") {
    *options = RbpfOptions{};
  } else if (name == "depth-camera") {
    *options = DepthCamera();
  } else {
    return false;
  }
  return true;
}

std::vector<std::string> RbpfProfileNames() { return {"lidar", "depth-camera"}; }

}  // namespace testbed::slam
