#include "hal/replay_devices.hpp"

#include <algorithm>

namespace testbed::hal {

// ---- recording replay ----

namespace {
constexpr std::int64_t kGroundTruthGapNs = 100000000;  // 100 ms
}  // namespace

struct RecordingReplay::State {
  std::unique_ptr<RecordingReader> reader;
  ReadStatus status = ReadStatus::kOk;  // of the reader: kOk until the end record or an error
  std::int64_t last_stamp = INT64_MIN;  // stamp of the last record read
  std::deque<DepthFrame> depth;
  std::deque<ColorFrame> color;
  std::deque<WheelEncoderSample> encoders;
  std::deque<GyroSample> gyro;
  std::vector<slam::StampedPose> ground_truth;  // all read so far, sorted
  Stats stats;
  Record record;

  // Reads one record into its queue. False at the end or on an error (see status).
  bool ReadOne() {
    if (status != ReadStatus::kOk) return false;
    status = reader->Next(&record);
    if (status != ReadStatus::kOk) return false;
    last_stamp = record.stamp_ns;
    switch (record.type) {
      case RecordType::kDepth:
        depth.push_back(std::move(record.depth));
        ++stats.depth_frames;
        break;
      case RecordType::kColor:
      case RecordType::kColorDeflate:  // Reader::Next reports both as kColor
        color.push_back(std::move(record.color));
        ++stats.color_frames;
        break;
      case RecordType::kEncoders:
        encoders.push_back(record.encoders);
        ++stats.encoder_samples;
        break;
      case RecordType::kGyro:
        gyro.push_back(record.gyro);
        ++stats.gyro_samples;
        break;
      case RecordType::kGroundTruth: {
        const auto at = std::upper_bound(
            ground_truth.begin(), ground_truth.end(), record.ground_truth.stamp_ns,
            [](std::int64_t t, const slam::StampedPose& p) { return t < p.stamp_ns; });
        ground_truth.insert(at, record.ground_truth);
        ++stats.ground_truth_poses;
        break;
      }
      case RecordType::kEnd:
        break;
    }
    return true;
  }

  // Reads ahead until a record stamped after `until_ns` has been read (or the file ended).
  void ReadUntil(std::int64_t until_ns) {
    while (last_stamp <= until_ns && ReadOne()) {
    }
  }

  // kOk while data may follow, kEndOfStream once the file ended and `nothing_left` (no sample given
  // nor queued), kError on a corrupt file.
  ReadStatus StreamStatus(bool nothing_left) const {
    if (status == ReadStatus::kError) return ReadStatus::kError;
    return status == ReadStatus::kEndOfStream && nothing_left ? ReadStatus::kEndOfStream
                                                              : ReadStatus::kOk;
  }

  std::string Error() const { return status == ReadStatus::kError ? reader->error() : ""; }
};

namespace {

class ReplayCamera : public DepthCamera {
 public:
  explicit ReplayCamera(RecordingReplay::State* s, const RecordingHeader* h) : s_(s), header_(h) {}
  CameraIntrinsics Intrinsics() const override { return header_->intrinsics; }
  ReadStatus Read(DepthFrame* depth, ColorFrame* color) override {
    while (s_->depth.empty() && s_->ReadOne()) {
    }
    if (s_->depth.empty())
      return s_->status == ReadStatus::kError ? ReadStatus::kError : ReadStatus::kEndOfStream;
    last_stamp_ns_ = s_->depth.front().stamp_ns;
    // Null: the frame is consumed unseen, and kept for Retrieve.
    held_ = !depth && !color;
    *(depth ? depth : &held_depth_) = std::move(s_->depth.front());
    s_->depth.pop_front();
    // The writer puts a frame's color right after its depth: read one record further to see it,
    // once the colors of earlier frames (read ahead, never asked for) are dropped.
    const auto drop_older = [&] {
      while (!s_->color.empty() && s_->color.front().stamp_ns < last_stamp_ns_)
        s_->color.pop_front();
    };
    drop_older();
    if (s_->color.empty()) s_->ReadOne();
    drop_older();
    if (color) TakeColor(color);
    return ReadStatus::kOk;
  }
  std::int64_t LastStampNs() const override { return last_stamp_ns_; }
  bool CanRetrieve() const override { return true; }
  ReadStatus Retrieve(DepthFrame* depth, ColorFrame* color) override {
    if (!held_) {
      error_ = "recording: no frame read without its images to retrieve";
      return ReadStatus::kError;
    }
    held_ = false;
    if (depth) *depth = std::move(held_depth_);
    // Its color, if recorded, is still at the queue's front (Read drops only older ones).
    if (color) TakeColor(color);
    return ReadStatus::kOk;
  }
  std::string LastError() const override { return error_.empty() ? s_->Error() : error_; }

 private:
  // The color recorded with the last frame read (empty if none).
  void TakeColor(ColorFrame* color) {
    *color = ColorFrame{};
    if (!s_->color.empty() && s_->color.front().stamp_ns == last_stamp_ns_) {
      *color = std::move(s_->color.front());
      s_->color.pop_front();
    }
  }

  RecordingReplay::State* s_;
  const RecordingHeader* header_;
  std::int64_t last_stamp_ns_ = -1;
  bool held_ = false;  // the last frame was read without images and is kept in held_depth_
  DepthFrame held_depth_;
  std::string error_;  // the camera's own (a Retrieve out of turn); else the reader's
};

template <class Sample>
ReadStatus Drain(RecordingReplay::State* s, std::deque<Sample>* queue, std::int64_t until_ns,
                 std::vector<Sample>* out) {
  s->ReadUntil(until_ns);
  bool appended = false;
  while (!queue->empty() && queue->front().stamp_ns <= until_ns) {
    out->push_back(queue->front());
    queue->pop_front();
    appended = true;
  }
  return s->StreamStatus(queue->empty() && !appended);
}

class ReplayBase : public Base {
 public:
  explicit ReplayBase(RecordingReplay::State* s) : s_(s) {}
  ReadStatus ReadEncoders(std::int64_t until_ns, std::vector<WheelEncoderSample>* out) override {
    return Drain(s_, &s_->encoders, until_ns, out);
  }
  void SetVelocity(const VelocityCommand&) override {}  // a recording cannot be driven
  std::string LastError() const override { return s_->Error(); }

 private:
  RecordingReplay::State* s_;
};

class ReplayGyro : public Gyro {
 public:
  explicit ReplayGyro(RecordingReplay::State* s) : s_(s) {}
  ReadStatus Read(std::int64_t until_ns, std::vector<GyroSample>* out) override {
    return Drain(s_, &s_->gyro, until_ns, out);
  }
  std::string LastError() const override { return s_->Error(); }

 private:
  RecordingReplay::State* s_;
};

class ReplayClock : public Clock {
 public:
  explicit ReplayClock(RecordingReplay::State* s) : s_(s) {}
  std::int64_t NowNs() const override { return s_->last_stamp == INT64_MIN ? 0 : s_->last_stamp; }

 private:
  RecordingReplay::State* s_;
};

}  // namespace

struct RecordingReplayDevices {
  std::unique_ptr<DepthCamera> camera;
  std::unique_ptr<Base> base;
  std::unique_ptr<Gyro> gyro;
  std::unique_ptr<Clock> clock;
};

std::unique_ptr<RecordingReplay> RecordingReplay::Open(const std::string& path,
                                                       std::string* error) {
  auto state = std::make_unique<State>();
  state->reader = RecordingReader::Open(path, error);
  if (!state->reader) return nullptr;
  return std::unique_ptr<RecordingReplay>(new RecordingReplay(std::move(state)));
}

RecordingReplay::RecordingReplay(std::unique_ptr<State> state) : state_(std::move(state)) {
  devices_ = std::make_unique<RecordingReplayDevices>();
  devices_->camera = std::make_unique<ReplayCamera>(state_.get(), &state_->reader->header());
  devices_->base = std::make_unique<ReplayBase>(state_.get());
  devices_->gyro = std::make_unique<ReplayGyro>(state_.get());
  devices_->clock = std::make_unique<ReplayClock>(state_.get());
}

RecordingReplay::~RecordingReplay() = default;

DepthCamera& RecordingReplay::camera() { return *devices_->camera; }
Base& RecordingReplay::base() { return *devices_->base; }
Gyro& RecordingReplay::gyro() { return *devices_->gyro; }
Clock& RecordingReplay::clock() { return *devices_->clock; }
const RecordingHeader& RecordingReplay::header() const { return state_->reader->header(); }
RecordingReplay::Stats RecordingReplay::stats() const { return state_->stats; }

bool RecordingReplay::GroundTruthAt(std::int64_t stamp_ns, slam::Pose2* pose) const {
  return InterpolatePose(state_->ground_truth, stamp_ns, kGroundTruthGapNs, pose);
}

// ---- CARMEN ----

std::unique_ptr<CarmenScanSource> CarmenScanSource::Open(const std::string& path,
                                                         const CarmenReadOptions& options,
                                                         std::string* error) {
  std::unique_ptr<CarmenScanSource> s(new CarmenScanSource());
  s->path_ = path;
  s->file_ = std::make_unique<std::ifstream>(path);
  if (!*s->file_) {
    *error = path + ": cannot open the CARMEN log";
    return nullptr;
  }
  s->stream_ = std::make_unique<CarmenStream>(s->file_.get(), path, options);
  return s;
}

ReadStatus CarmenScanSource::Next(ScanReading* reading) {
  CarmenScan message;
  const ReadStatus status = stream_->Next(&message);
  if (status == ReadStatus::kError) error_ = stream_->error();
  if (status == ReadStatus::kEndOfStream && scans_read_ == 0) {
    error_ = path_ + ": no laser scans (FLASER or ROBOTLASER1) in " +
             std::to_string(stream_->lines()) + " lines";
    return ReadStatus::kError;
  }
  if (status != ReadStatus::kOk) return status;
  ++scans_read_;
  reading->scan = std::move(message.scan);
  reading->odometry = message.odometry;
  reading->ground_truth.reset();
  slam::Pose2 truth;
  if (GroundTruthAt(reading->scan.stamp_ns, &truth)) reading->ground_truth = truth;
  reading->without_image = false;
  reading->frames_without_image = 0;
  return ReadStatus::kOk;
}

bool CarmenScanSource::GroundTruthAt(std::int64_t stamp_ns, slam::Pose2* pose) const {
  return InterpolatePose(ground_truth_, stamp_ns, 0, pose);
}

void CarmenScanSource::SetGroundTruth(std::vector<slam::StampedPose> poses) {
  std::stable_sort(poses.begin(), poses.end(),
                   [](const slam::StampedPose& a, const slam::StampedPose& b) {
                     return a.stamp_ns < b.stamp_ns;
                   });
  ground_truth_ = std::move(poses);
}

}  // namespace testbed::hal
