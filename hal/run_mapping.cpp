// RunMapping, the loop every backend shares, and LiveMapping, what another thread may read of it
// (hal/mapping_loop.hpp).
#include <chrono>
#include <exception>
#include <limits>
#include <string>

#include "hal/mapping_loop.hpp"
#include "hal/try_lock.hpp"

namespace testbed::hal {
namespace {

using SteadyClock = std::chrono::steady_clock;

double Seconds(SteadyClock::duration d) { return std::chrono::duration<double>(d).count(); }

// The scans' stamps: each checked against the previous scan's (MappingOptions::bad_stamps), and
// the sensor time summed over the plausible steps.
class StampCheck {
 public:
  enum Verdict { kUse, kDrop, kStop };
  explicit StampCheck(const MappingOptions& options) : options_(options) {}

  // `number`: the scan's 1-based position in the stream, for the message.
  Verdict Check(std::int64_t stamp_ns, long number, MappingResult* result, std::string* error) {
    if (!started_) {
      started_ = true;
      last_ns_ = stamp_ns;
      return kUse;
    }
    std::int64_t step = 0;
    const bool overflow = __builtin_sub_overflow(stamp_ns, last_ns_, &step);
    const bool jump = overflow || (options_.max_stamp_gap_s > 0 &&
                                   static_cast<double>(step) * 1e-9 > options_.max_stamp_gap_s);
    if (!overflow && step > 0 && !jump) {
      if (__builtin_add_overflow(sensor_ns_, step, &sensor_ns_))
        sensor_ns_ = std::numeric_limits<std::int64_t>::max();
      last_ns_ = stamp_ns;
      return kUse;
    }
    switch (options_.bad_stamps) {
      case MappingOptions::BadStamps::kDrop:
        ++result->stamps_dropped;
        return kDrop;
      case MappingOptions::BadStamps::kKeep:
        ++result->stamps_out_of_order;
        last_ns_ = stamp_ns;
        return kUse;
      case MappingOptions::BadStamps::kError:
        break;
    }
    *error = "scan " + std::to_string(number) + ": stamp " + std::to_string(stamp_ns * 1e-9) +
             " s is " +
             (jump ? "more than " + std::to_string(options_.max_stamp_gap_s) + " s after"
                   : "not after") +
             " the previous scan's " + std::to_string(last_ns_ * 1e-9) +
             " s (drop such scans with --bad-stamps drop, or map them in the stream's order with "
             "--bad-stamps keep)";
    return kStop;
  }
  double sensor_seconds() const { return sensor_ns_ * 1e-9; }

 private:
  const MappingOptions& options_;
  bool started_ = false;
  std::int64_t last_ns_ = 0, sensor_ns_ = 0;
};

// LiveMapping::Attach .. Detach for the scope of a run (no-op without one).
class LiveSession {
 public:
  LiveSession(LiveMapping* live, const slam::RbpfSlam* slam, const MappingResult* result)
      : live_(live) {
    if (live_) live_->Attach(slam, result);
  }
  ~LiveSession() {
    if (live_) live_->Detach();
  }
  LiveSession(const LiveSession&) = delete;
  LiveSession& operator=(const LiveSession&) = delete;
  ReadStatus Next(ScanSource* source, ScanReading* reading) {
    if (live_) live_->BeginWait();
    const ReadStatus status = source->Next(reading);
    if (live_) live_->EndWait();
    return status;
  }
  void AfterUpdate() {
    if (live_) live_->AfterUpdate();
  }

 private:
  LiveMapping* live_;
};

// One scan into the filter, its figures into `result`. False with `*error` when the filter throws
// (what was mapped before is kept) or the source's update mirror fell out of step.
bool MapScan(const ScanReading& reading, double sensor_s, const MappingOptions& options,
             slam::RbpfSlam* slam, MappingResult* result, std::string* error) {
  const slam::LaserScan& scan = reading.scan;
  const SteadyClock::time_point t0 = SteadyClock::now();
  bool updated = false;
  try {
    updated = slam->AddScan(scan, reading.odometry);
  } catch (const std::exception& e) {
    *error = "SLAM failed at scan " + std::to_string(result->scans_read) +
             " (t = " + std::to_string(sensor_s) + " s): " + e.what();
    return false;
  }
  if (updated && reading.without_image) {
    *error =
        "mapping loop: the filter used a frame read without its image (update policy mirror out "
        "of step with RbpfSlam::AddScan)";
    return false;
  }
  if (!updated) return true;
  result->update_ms.push_back(1e3 * Seconds(SteadyClock::now() - t0));
  if (slam->ProcessedScans() > 1) result->updates.push_back(slam->LastUpdate());
  result->odometry.push_back({scan.stamp_ns, reading.odometry.pose});
  if (reading.ground_truth) result->ground_truth.push_back({scan.stamp_ns, *reading.ground_truth});
  if (options.on_update) options.on_update(reading);
  if (reading.keyframe_color && options.on_keyframe) options.on_keyframe(reading, slam);
  return true;
}

// The loop over the source's scans. False with `*error` on a source error, an implausible stamp
// or a failed scan.
bool MapScans(ScanSource* source, const MappingOptions& options,
              const std::function<bool()>& should_stop, slam::RbpfSlam* slam, LiveSession* live,
              MappingResult* result, std::string* error) {
  StampCheck stamps(options);
  ScanReading reading;
  for (;;) {
    if (should_stop && should_stop()) {
      result->stopped = true;
      return true;
    }
    const ReadStatus status = live->Next(source, &reading);
    if (status == ReadStatus::kEndOfStream) return true;
    if (status == ReadStatus::kError) {
      *error = source->LastError();
      return false;
    }
    result->images_skipped += reading.frames_without_image;
    const long number = result->scans_read + result->stamps_dropped + 1;
    const StampCheck::Verdict verdict = stamps.Check(reading.scan.stamp_ns, number, result, error);
    if (verdict == StampCheck::kStop) return false;
    if (verdict == StampCheck::kDrop) continue;
    const double sensor_s = stamps.sensor_seconds();
    if (options.duration_s > 0.0 && sensor_s > options.duration_s) {
      result->stopped = true;
      return true;
    }
    ++result->scans_read;
    if (!MapScan(reading, sensor_s, options, slam, result, error)) return false;
    live->AfterUpdate();
    result->sensor_seconds = sensor_s;
    if (options.progress) options.progress(result->scans_read, slam->ProcessedScans(), sensor_s);
  }
}

}  // namespace

void CompleteMappingResult(const slam::RbpfSlam& slam, MappingResult* result) {
  result->trajectory = slam.BestTrajectory();
  if (slam.ProcessedScans() > 0) result->map = slam.BestMap();
  result->scans_processed = slam.ProcessedScans();
  result->resamplings = slam.Resamplings();
  result->final_n_eff = slam.EffectiveSampleSize();
  if (result->ground_truth.size() != result->trajectory.size()) result->ground_truth.clear();
}

bool RunMapping(ScanSource* source, const slam::RbpfOptions& slam_options,
                const MappingOptions& options, const std::function<bool()>& should_stop,
                MappingResult* result, std::string* error) {
  *result = MappingResult{};
  const SteadyClock::time_point start = SteadyClock::now();
  bool ok = true;
  try {
    slam::RbpfSlam slam(slam_options, options.seed, options.threads);
    LiveSession live(options.live, &slam, result);
    ok = MapScans(source, options, should_stop, &slam, &live, result, error);
    CompleteMappingResult(slam, result);
  } catch (const std::exception& e) {
    *error = std::string("SLAM failed: ") + e.what();
    ok = false;
  }
  if (result->ground_truth.size() != result->trajectory.size())
    result->ground_truth.clear();  // a throw
  result->wall_seconds = Seconds(SteadyClock::now() - start);
  return ok;
}

void LiveMapping::Attach(const slam::RbpfSlam* slam, const MappingResult* result) {
  filter_mutex_.lock();
  slam_ = slam;
  result_ = result;
  std::lock_guard<std::mutex> guard(snapshot_mutex_);
  snapshot_.reset();
}

void LiveMapping::Detach() {
  slam_ = nullptr;
  result_ = nullptr;
  filter_mutex_.unlock();
}

void LiveMapping::AfterUpdate() {
  if (slam_->ProcessedScans() == 0) return;
  const SteadyClock::time_point now = SteadyClock::now();
  {
    std::lock_guard<std::mutex> guard(snapshot_mutex_);
    if (snapshot_ && Seconds(now - snapshot_time_) < snapshot_interval_s_) return;
  }
  MappingResult copy = *result_;
  CompleteMappingResult(*slam_, &copy);
  std::lock_guard<std::mutex> guard(snapshot_mutex_);
  snapshot_ = std::move(copy);
  snapshot_time_ = now;
}

bool LiveMapping::Read(std::chrono::milliseconds wait, MappingResult* result, bool* from_snapshot) {
  std::unique_lock<std::mutex> filter(filter_mutex_, std::defer_lock);
  if (TryLockFor(&filter, wait) && slam_ != nullptr && slam_->ProcessedScans() > 0) {
    *result = *result_;
    CompleteMappingResult(*slam_, result);
    *from_snapshot = false;
    return true;
  }
  std::lock_guard<std::mutex> guard(snapshot_mutex_);
  if (!snapshot_) return false;
  *result = *snapshot_;
  *from_snapshot = true;
  return true;
}

}  // namespace testbed::hal
