// `testbed corrupt`: a benchmark case from a corrected CARMEN log (see corrupt_log.hpp).
#include <cmath>
#include <cstdio>

#include "hal/atomic_file.hpp"
#include "hal/carmen_log.hpp"
#include "hal/trajectory_io.hpp"
#include "tools/testbed/args.hpp"
#include "tools/testbed/commands.hpp"
#include "tools/testbed/corrupt_log.hpp"

namespace testbed::cli {
namespace {

struct CorruptRequest {
  CorruptOptions options;
  unsigned long long seed = 0;
  ScanSpacing spacing;
  bool crop = false;
  double fov_rad = 0, crop_range = 0;  // radians, metres
  int max_scans = 0;
  bool noise_per_scan = false;
  std::string log, out;
};

struct CorruptCase {
  hal::CarmenLog log;
  std::vector<slam::StampedPose> truth, odometry;
};

// What `testbed corrupt` was asked: 0, or the exit code of a usage error (printed).
int ReadCorruptRequest(const Args& args, CorruptRequest* r) {
  CorruptOptions& options = r->options;
  ScanSpacing& spacing = r->spacing;
  double fov_deg = 0, min_angle_deg = 0;
  if (!args.GetInt("every", &spacing.every) ||
      !args.GetDouble("min-distance", &spacing.min_distance) ||
      !args.GetDouble("min-angle", &min_angle_deg))
    return 2;
  spacing.min_angle = min_angle_deg * M_PI / 180.0;
  if (spacing.every < 1 || !(spacing.min_distance >= 0) || !(min_angle_deg >= 0)) {
    args.PrintError("--every must be >= 1, --min-distance and --min-angle >= 0");
    return 2;
  }
  if (!args.GetUint64("seed", &r->seed) || !args.GetDouble("a1", &options.a1) ||
      !args.GetDouble("a2", &options.a2) || !args.GetDouble("a3", &options.a3) ||
      !args.GetDouble("a4", &options.a4) || !args.GetDouble("trans-scale", &options.trans_scale) ||
      !args.GetDouble("rot-scale", &options.rot_scale) || !args.GetDouble("crop-fov", &fov_deg) ||
      !args.GetDouble("crop-range", &r->crop_range) || !args.GetInt("max-scans", &r->max_scans))
    return 2;
  if (options.a1 < 0 || options.a2 < 0 || options.a3 < 0 || options.a4 < 0 || r->max_scans < 0 ||
      !(fov_deg > 0 && fov_deg <= 360) || !(r->crop_range > 0)) {
    args.PrintError(
        "noise coefficients and --max-scans must be >= 0, --crop-fov in (0, 360], "
        "--crop-range > 0");
    return 2;
  }

  const std::string model = args.Get("model");
  if (model == "gmapping") {
    options.model = NoiseModel::kGmapping;
  } else if (model != "rot1-trans-rot2") {
    args.PrintError("--model must be rot1-trans-rot2 or gmapping, got '" + model + "'");
    return 2;
  }

  r->fov_rad = fov_deg * M_PI / 180.0;
  r->crop = args.Flag("crop");
  r->noise_per_scan = args.Flag("noise-per-scan");
  r->log = args.Get("log");
  r->out = args.Get("out");
  return 0;
}

// The case: the kept scans (cropped on request) with the corrupted odometry as their poses,
// the ground truth and the odometry at their stamps.
CorruptCase BuildCase(const hal::CarmenLog& log, const CorruptRequest& r) {
  const std::vector<std::size_t> kept = KeptScans(log.scan_poses, r.spacing);
  std::vector<slam::Pose2> kept_truth;
  for (const std::size_t i : kept) kept_truth.push_back(log.scan_poses[i]);
  std::vector<slam::Pose2> odometry;
  if (r.noise_per_scan) {
    const std::vector<slam::Pose2> full = CorruptOdometry(log.scan_poses, r.options, r.seed);
    for (const std::size_t i : kept) odometry.push_back(full[i]);
  } else {
    odometry = CorruptOdometry(kept_truth, r.options, r.seed);
  }
  CorruptCase c;
  for (std::size_t k = 0; k < kept.size(); ++k) {
    const std::size_t i = kept[k];
    slam::LaserScan scan = log.scans[i];
    if (r.crop) scan = CropScan(scan, r.fov_rad, r.crop_range);
    c.log.scans.push_back(scan);
    c.log.scan_odometry.push_back({scan.stamp_ns, odometry[k]});
    c.log.scan_poses.push_back(odometry[k]);
    c.truth.push_back({scan.stamp_ns, log.scan_poses[i]});
    c.odometry.push_back({scan.stamp_ns, odometry[k]});
  }
  return c;
}

}  // namespace

int RunCorrupt(int argc, char** argv) {
  Args args(
      "corrupt", "testbed corrupt --log X-corrected.log --out DIR [--seed S] [--crop] [...]",
      "Builds a benchmark case from a corrected CARMEN log as /work/shared/datasets/README.md "
      "describes:\nthe corrected laser poses are the ground truth; the relative motion between "
      "consecutive scans\n(rot1, trans, rot2), or (dx, dy, dtheta) with --model gmapping, gets "
      "seeded Gaussian noise and a\nsystematic error and is integrated into odometry. Writes "
      "DIR/log (CARMEN, laser poses = corrupted\nodometry), DIR/groundtruth.txt and "
      "DIR/odometry.txt (`t x y theta` lines).");
  args.AddOption("log", "corrected CARMEN log (FLASER/ROBOTLASER1 poses = ground truth)", "", true);
  args.AddOption("out", "output folder (created if missing)", "", true);
  args.AddOption("seed", "seed of the odometry noise", "1");
  args.AddOption("model",
                 "where the noise enters: rot1-trans-rot2 (the datasets README) or gmapping "
                 "(GMapping's motion model: dx, dy, dtheta; a1..a4 = stt, srt, srr, str)",
                 "rot1-trans-rot2");
  args.AddOption("a1", "rad/rad: rotation noise from rotation", "0.05");
  args.AddOption("a2", "rad/m: rotation noise from translation", "0.02");
  args.AddOption("a3", "m/m: translation noise from translation", "0.05");
  args.AddOption("a4", "m/rad: translation noise from rotation", "0.01");
  args.AddOption("trans-scale", "systematic translation factor", "1.01");
  args.AddOption("rot-scale", "systematic rotation factor", "0.99");
  args.AddFlag("crop", "crop scans to the central --crop-fov degrees and --crop-range metres");
  args.AddOption("crop-fov", "degrees kept by --crop (a depth camera's field of view)", "58");
  args.AddOption("crop-range", "metres kept by --crop; longer ranges become no return", "4");
  args.AddOption("max-scans", "keep only the first N scans (0: all)", "0");
  args.AddOption("every", "keep every N-th scan (update spacing)", "1");
  args.AddOption("min-distance", "metres: keep a scan only once the truth moved this far", "0");
  args.AddOption("min-angle", "degrees: ... or turned this far (with --min-distance: either)", "0");
  args.AddFlag("noise-per-scan",
               "corrupt each step of the full log, then thin it (default: corrupt the steps "
               "between kept scans, as odometry read at each kept scan)");
  if (!args.Parse(argc, argv)) return args.exit_code();
  CorruptRequest request;
  if (const int code = ReadCorruptRequest(args, &request); code != 0) return code;
  const std::string &log_path = request.log, &out = request.out;
  hal::CarmenLog log;
  std::string error;
  if (!hal::ReadCarmenLog(log_path, &log, &error)) {
    args.PrintError(error);
    return 1;
  }
  for (const std::string& w : log.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  if (request.max_scans > 0 && log.scans.size() > static_cast<std::size_t>(request.max_scans)) {
    log.scans.resize(static_cast<std::size_t>(request.max_scans));
    log.scan_poses.resize(log.scans.size());
    log.scan_odometry.resize(log.scans.size());
  }
  if (log.scans.size() < 2) {
    args.PrintError(log_path + ": expected at least 2 laser scans (FLASER or ROBOTLASER1), found " +
                    std::to_string(log.scans.size()));
    return 1;
  }

  const CorruptCase c = BuildCase(log, request);
  if (!hal::MakeDirectories(out, &error) || !hal::WriteCarmenLog(out + "/log", c.log, &error) ||
      !hal::WriteTrajectory(out + "/groundtruth.txt", c.truth, &error) ||
      !hal::WriteTrajectory(out + "/odometry.txt", c.odometry, &error)) {
    args.PrintError(error);
    return 1;
  }
  std::fprintf(stderr,
               "testbed corrupt: %zu of %zu scans (%zu beams each%s), seed %llu -> %s/{log,"
               "groundtruth.txt,odometry.txt}\n",
               c.log.scans.size(), log.scans.size(), c.log.scans[0].ranges.size(),
               request.crop ? ", cropped" : "", request.seed, out.c_str());
  return 0;
}

}  // namespace testbed::cli
