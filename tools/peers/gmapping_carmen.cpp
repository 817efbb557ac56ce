// gmapping-carmen: runs OpenSLAM GMapping (built outside the tree by tools/peers/build-gmapping) on
// a CARMEN log the way ROS slam_gmapping runs it on a laser topic, so that the benchmark can put
// GMapping's figures beside ours in the same run. Our code; GMapping is only linked.
//
//   gmapping-carmen LOG SEED OUT_TRAJECTORY [--particles N] [--every-scan | --updates LIN ANG]
//                   [--motion SRR SRT STR STT]
//
// Parameters are slam_gmapping's defaults (gmapping/src/slam_gmapping.cpp): 30 particles, sigma
// 0.05, kernelSize 1, lstep = astep = 0.05, 5 iterations, lsigma 0.075, ogain 3, lskip 0,
// minimumScore 0, srr 0.1, srt 0.2, str 0.1, stt 0.2, resampleThreshold 0.5, delta 0.05, the
// llsample/lasample ranges and steps, and by default every scan (linear/angular update 0, as the
// benchmark runs both filters). maxRange and maxUrange follow the sensor as slam_gmapping derives
// them from the scan's range_max: a FLASER (SICK, 80 m) gets maxUrange 80 and maxRange 81, a
// cropped 4 m scan maxUrange = 4 and maxRange 5. A no-return is a max-range reading (free space to
// maxUrange, as GMapping's own CARMEN reader passes it). The output is the best particle's path,
// `t x y theta` per processed scan with t = the scan's stamp as `testbed replay` writes it.
#include <gmapping/gridfastslam/gridslamprocessor.h>
#include <gmapping/sensor/sensor_range/rangereading.h>
#include <gmapping/sensor/sensor_range/rangesensor.h>
#include <gmapping/utils/stat.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "hal/carmen_log.hpp"
#include "hal/trajectory_io.hpp"

namespace {

int Fail(const std::string& message) {
  std::fprintf(stderr, "gmapping-carmen: %s\n", message.c_str());
  return 1;
}

bool ParseNumber(const char* text, double* out) {
  char* end = nullptr;
  *out = std::strtod(text, &end);
  return end != text && *end == '\0' && std::isfinite(*out);
}

// The command line: LOG SEED OUT_TRAJECTORY [--particles N] [--every-scan | --updates LIN ANG]
// [--motion SRR SRT STR STT] (GMapping's motion noise; default slam_gmapping's 0.1 0.2 0.1 0.2).
struct PeerArgs {
  double seed = 0, particles = 30, linear_update = 0, angular_update = 0;
  double srr = 0.1, srt = 0.2, str = 0.1, stt = 0.2;
};

// 0, or the exit code after printing why not.
int ParseArgs(int argc, char** argv, PeerArgs* a) {
  if (argc < 4) {
    std::fprintf(stderr,
                 "usage: gmapping-carmen LOG SEED OUT_TRAJECTORY [--particles N] "
                 "[--updates LINEAR_M ANGULAR_RAD] [--motion SRR SRT STR STT]\n");
    return 2;
  }
  if (!ParseNumber(argv[2], &a->seed) || a->seed < 0) return Fail("SEED must be >= 0");
  for (int i = 4; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--particles" && i + 1 < argc && ParseNumber(argv[i + 1], &a->particles)) {
      ++i;
    } else if (flag == "--updates" && i + 2 < argc && ParseNumber(argv[i + 1], &a->linear_update) &&
               ParseNumber(argv[i + 2], &a->angular_update)) {
      i += 2;
    } else if (flag == "--motion" && i + 4 < argc && ParseNumber(argv[i + 1], &a->srr) &&
               ParseNumber(argv[i + 2], &a->srt) && ParseNumber(argv[i + 3], &a->str) &&
               ParseNumber(argv[i + 4], &a->stt)) {
      i += 4;
    } else if (flag != "--every-scan") {
      return Fail("unknown or incomplete option " + flag);
    }
  }
  if (a->particles < 1) return Fail("--particles must be >= 1");
  if (a->srr < 0 || a->srt < 0 || a->str < 0 || a->stt < 0) return Fail("--motion must be >= 0");
  return 0;
}

// The laser of the log's first scan, as slam_gmapping builds it from a LaserScan message.
GMapping::RangeSensor* MakeLaser(const testbed::slam::LaserScan& first, double max_range) {
  const unsigned beams = static_cast<unsigned>(first.ranges.size());
  const GMapping::OrientedPoint sensor_pose(first.sensor_pose.x, first.sensor_pose.y,
                                            first.sensor_pose.theta);
  auto* laser = new GMapping::RangeSensor("FLASER", beams, first.angle_increment, sensor_pose, 0.0,
                                          max_range);
  for (unsigned i = 0; i < beams; ++i) {
    laser->beams()[i].pose.theta = first.angle_min + i * first.angle_increment;
  }
  laser->updateBeamsLookup();
  return laser;
}

// slam_gmapping's defaults (the header above), started at the first scan's odometry.
void Configure(const PeerArgs& a, const testbed::hal::CarmenLog& log, GMapping::RangeSensor* laser,
               double max_urange, double max_range, GMapping::GridSlamProcessor* gsp) {
  GMapping::SensorMap sensors;
  sensors.insert({laser->getName(), laser});
  gsp->setSensorMap(sensors);
  gsp->setMatchingParameters(max_urange, max_range, 0.05, 1, 0.05, 0.05, 5, 0.075, 3.0, 0);
  gsp->setMotionModelParameters(a.srr, a.srt, a.str, a.stt);
  gsp->setUpdateDistances(a.linear_update, a.angular_update, 0.5);
  gsp->setUpdatePeriod(-1.0);
  gsp->setgenerateMap(false);
  const testbed::slam::Pose2& start = log.scan_odometry.front().pose;
  gsp->GridSlamProcessor::init(static_cast<unsigned>(a.particles), -100, -100, 100, 100, 0.05,
                               GMapping::OrientedPoint(start.x, start.y, start.theta));
  gsp->setllsamplerange(0.01);
  gsp->setllsamplestep(0.01);
  gsp->setlasamplerange(0.005);
  gsp->setlasamplestep(0.005);
  gsp->setminimumScore(0.0);
  GMapping::sampleGaussian(1, static_cast<unsigned long>(a.seed));  // seeds GMapping's RNG
}

// The best particle's path, `t` = the scans' stamps (GMapping's time holds the scan's index).
std::vector<testbed::slam::StampedPose> BestPath(const GMapping::GridSlamProcessor& gsp,
                                                 const testbed::hal::CarmenLog& log) {
  const auto& particles = gsp.getParticles();
  const auto& best = particles[static_cast<std::size_t>(gsp.getBestParticleIndex())];
  std::vector<testbed::slam::StampedPose> path;
  for (const GMapping::GridSlamProcessor::TNode* n = best.node; n; n = n->parent) {
    if (!n->reading) continue;
    const auto index = static_cast<std::size_t>(n->reading->getTime());
    path.push_back({log.scans[index].stamp_ns, {n->pose.x, n->pose.y, n->pose.theta}});
  }
  std::reverse(path.begin(), path.end());
  return path;
}

}  // namespace

int main(int argc, char** argv) {
  PeerArgs a;
  if (const int code = ParseArgs(argc, argv, &a); code != 0) return code;
  testbed::hal::CarmenLog log;
  std::string error;
  if (!testbed::hal::ReadCarmenLog(argv[1], &log, &error)) return Fail(error);
  if (log.scans.empty()) return Fail(std::string(argv[1]) + ": no laser scans");
  const testbed::slam::LaserScan& first = log.scans.front();
  const unsigned beams = static_cast<unsigned>(first.ranges.size());

  const double max_urange = std::min(80.0, first.range_max);
  const double max_range = first.range_max + 1.0;
  const auto t0 = std::chrono::steady_clock::now();
  std::ostream quiet(nullptr);
  GMapping::GridSlamProcessor gsp(quiet);
  GMapping::RangeSensor* laser = MakeLaser(first, max_range);
  Configure(a, log, laser, max_urange, max_range, &gsp);

  // GMapping reports progress on std::cout: silence it while it runs, our summary follows.
  std::streambuf* const cout_buffer = std::cout.rdbuf(nullptr);
  std::vector<double> ranges(beams);
  int processed = 0, skipped = 0;
  for (std::size_t k = 0; k < log.scans.size(); ++k) {
    const testbed::slam::LaserScan& scan = log.scans[k];
    if (scan.ranges.size() != beams) {
      ++skipped;
      continue;
    }
    for (unsigned i = 0; i < beams; ++i) {
      const double r = scan.ranges[i];
      ranges[i] = std::isfinite(r) && r < max_urange ? r : max_range;
    }
    // GMapping's time is a double in seconds; the stamp is written back from the index below.
    GMapping::RangeReading reading(beams, ranges.data(), laser, static_cast<double>(k));
    const testbed::slam::Pose2& o = log.scan_odometry[k].pose;
    reading.setPose(GMapping::OrientedPoint(o.x, o.y, o.theta));
    if (gsp.processScan(reading)) ++processed;
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout.rdbuf(cout_buffer);

  const std::vector<testbed::slam::StampedPose> path = BestPath(gsp, log);
  if (!testbed::hal::WriteTrajectory(argv[3], path, &error)) return Fail(error);
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  std::printf(
      "{\"scans_read\": %zu, \"scans_processed\": %d, \"size_mismatch\": %d, \"poses\": %zu, "
      "\"wall_seconds\": %.3f, \"peak_rss_mb\": %.1f}\n",
      log.scans.size(), processed, skipped, path.size(), wall_s, usage.ru_maxrss / 1024.0);
  return 0;
}
