// The replay backend: a testbed recording's devices, or a CARMEN log's scans.
#include <string>
#include <vector>

#include "hal/recording.hpp"
#include "hal/trajectory_io.hpp"
#include "tools/testbed/robot_impl.hpp"

namespace testbed::cli {

bool BuildReplay(const hal::RobotConfig& c, RobotImpl* r, std::string* error) {
  if (!NoEntries(c.camera, "the replay is set in the replay section", error) ||
      !NoEntries(c.base, "the replay is set in the replay section", error) ||
      !NoEntries(c.gyro, "the replay is set in the replay section", error))
    return false;
  const std::string file = c.replay.file.Path();
  hal::ReplayFormat format = c.replay.format;
  if (format == hal::ReplayFormat::kAuto)
    format = hal::IsRecording(file) ? hal::ReplayFormat::kRecording : hal::ReplayFormat::kCarmen;
  if (format == hal::ReplayFormat::kRecording) {
    if (!c.replay.ground_truth.key.empty())
      return hal::FailAt(c.replay.ground_truth, "a recording holds its own ground truth", error);
    r->recording = hal::RecordingReplay::Open(file, error);
    if (!r->recording) return false;
    const hal::RecordingHeader& h = r->recording->header();
    r->geometry_ = c.has_geometry ? c.geometry : h.geometry;
    if (c.has_geometry) r->notes_.push_back("the robot file's geometry overrides the recording's");
    r->camera_ = &r->recording->camera();
    r->base_ = &r->recording->base();
    r->gyro_ = c.gyro.backend == hal::Backend::kNone ? nullptr : &r->recording->gyro();
    hal::RecordingReplay* rec = r->recording.get();
    if (h.has_ground_truth)
      r->ground_truth_ = [rec](std::int64_t t, slam::Pose2* p) { return rec->GroundTruthAt(t, p); };
    r->description_ = "replay of the recording " + file + " (robot '" + h.robot_name + "', " +
                      std::to_string(h.intrinsics.width) + "x" +
                      std::to_string(h.intrinsics.height) + " depth)";
    r->summary_ = [rec]() {
      const auto s = rec->stats();
      return Stat("depth frames", s.depth_frames) + ", " + Stat("color frames", s.color_frames) +
             ", " + Stat("encoder samples", s.encoder_samples) + ", " +
             Stat("gyro samples", s.gyro_samples);
    };
    return true;
  }
  // A CARMEN log: scans and odometry, no depth camera (scan and odometry options do not apply).
  hal::CarmenReadOptions read;
  read.flaser_max_range = c.replay.flaser_max_range;
  r->carmen = hal::CarmenScanSource::Open(file, read, error);
  if (!r->carmen) return false;
  if (!c.replay.ground_truth.key.empty()) {
    std::vector<slam::StampedPose> truth;
    if (!hal::ReadTrajectory(c.replay.ground_truth.Path(), &truth, error)) {
      *error = c.replay.ground_truth.Where() + ": " + *error;
      return false;
    }
    r->carmen->SetGroundTruth(std::move(truth));
    hal::CarmenScanSource* source = r->carmen.get();
    r->ground_truth_ = [source](std::int64_t t, slam::Pose2* p) {
      return source->GroundTruthAt(t, p);
    };
  }
  r->source_ = r->carmen.get();
  r->description_ = "replay of the CARMEN log " + file;
  const hal::CarmenScanSource* log = r->carmen.get();
  r->summary_ = [log]() {
    const hal::CarmenStream& s = log->stream();
    std::string line = Stat("laser scans read", static_cast<long long>(log->scans_read())) + ", " +
                       Stat("lines", static_cast<long long>(s.lines())) + ", " +
                       Stat("malformed lines", static_cast<long long>(s.malformed_lines()));
    if (!s.warnings().empty()) line += " (the first: " + s.warnings().front() + ")";
    return line;
  };
  return true;
}

}  // namespace testbed::cli
