#include "drivers/openni2/openni2_camera.hpp"

#include <OpenNI.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <thread>
#include <vector>

#include "drivers/common/device_clock.hpp"
#include "drivers/openni2/openni2_device.hpp"
#include "drivers/openni2/openni2_modes.hpp"

namespace testbed::drivers {
namespace {

using SteadyTime = std::chrono::steady_clock::time_point;

}  // namespace

class OpenNI2Camera::Impl {
 public:
  Impl(const OpenNI2CameraOptions& options, const hal::Clock* clock)
      : options_(options), clock_(clock ? clock : &own_clock_), mapper_(options.max_clock_drift) {}
  ~Impl() { Close(); }

  bool Open(std::string* error);
  // Open's steps: the device by URI or serial number; the depth stream in the wanted mode; the
  // color stream (optional, registered to depth where the device can); the intrinsics.
  bool OpenDevice(std::string* error);
  bool CreateDepthStream(VideoModeSpec* depth_mode, std::string* error);
  bool CreateColorStream(const VideoModeSpec& depth_mode, std::string* error);
  void SetIntrinsics(const VideoModeSpec& depth_mode);
  void Close();
  hal::ReadStatus Read(hal::DepthFrame* depth, hal::ColorFrame* color);
  hal::ReadStatus Retrieve(hal::DepthFrame* depth, hal::ColorFrame* color);
  void ConvertDepth(const openni::VideoFrameRef& frame, hal::DepthFrame* depth) const;
  void ReadColor(hal::ColorFrame* color);

  const OpenNI2CameraOptions options_;
  SteadyClock own_clock_;
  const hal::Clock* clock_;
  openni::Device device_;
  openni::VideoStream depth_, color_;
  bool open_ = false;
  bool has_color_ = false;
  bool depth_started_ = false, color_started_ = false;    // start() succeeded
  bool depth_produced_ = false, color_produced_ = false;  // a frame arrived since start()
  static constexpr int kFirstFrameWaitMs = 2000;          // bound on waiting for it at Close()
  int file_frames_ = 0;  // frames of the recording's depth stream (files only)
  int depth_scale_um_ = 1000;
  hal::CameraIntrinsics intrinsics_;
  OpenNI2CameraInfo info_;
  OpenNI2CameraStats stats_;
  std::string error_;
  DeviceClockMapper mapper_;
  bool have_stamp_ = false;
  std::uint64_t last_timestamp_us_ = 0;
  std::int64_t last_stamp_ns_ = -1;  // robot-clock stamp of the last depth frame read
  int last_frame_index_ = 0;
  bool held_ = false;                 // the last frame was read without images: held_frame_
  openni::VideoFrameRef held_frame_;  // for Retrieve
  SteadyTime last_attempt_;
};

bool OpenNI2Camera::Impl::Open(std::string* error) {
  if (!OpenDevice(error)) return false;
  const auto fail = [&](const std::string& message) {
    *error = message;
    Close();
    return false;
  };
  open_ = true;  // from here on Close() releases what was created
  VideoModeSpec depth_mode;
  if (!CreateDepthStream(&depth_mode, error) || !CreateColorStream(depth_mode, error)) {
    Close();
    return false;
  }
  SetIntrinsics(depth_mode);

  if (depth_.start() != openni::STATUS_OK) {
    return fail("openni2: cannot start the depth stream of " + info_.uri + ": " + ExtendedError());
  }
  depth_started_ = true;
  if (has_color_ && color_.start() != openni::STATUS_OK) {
    return fail("openni2: cannot start the color stream of " + info_.uri + ": " + ExtendedError());
  }
  color_started_ = has_color_;
  file_frames_ = info_.is_file && device_.getPlaybackControl()
                     ? device_.getPlaybackControl()->getNumberOfFrames(depth_)
                     : 0;
  mapper_.Reset();
  have_stamp_ = false;
  last_frame_index_ = 0;
  return true;
}

bool OpenNI2Camera::Impl::OpenDevice(std::string* error) {
  if (openni::OpenNI::initialize() != openni::STATUS_OK) {
    *error = "openni2: cannot initialise OpenNI2: " + ExtendedError();
    return false;
  }
  const std::string& uri = options_.uri;
  openni::Status rc = openni::STATUS_ERROR;
  std::string detail;
  if (uri.rfind("serial:", 0) == 0) {
    const std::string serial = uri.substr(7);
    openni::Array<openni::DeviceInfo> devices;
    openni::OpenNI::enumerateDevices(&devices);
    for (int i = 0; i < devices.getSize() && rc != openni::STATUS_OK; ++i) {
      if (device_.open(devices[i].getUri()) != openni::STATUS_OK) continue;
      char value[128] = {0};
      int size = sizeof value - 1;
      if (device_.getProperty(ONI_DEVICE_PROPERTY_SERIAL_NUMBER, value, &size) ==
              openni::STATUS_OK &&
          serial == value) {
        rc = openni::STATUS_OK;
      } else {
        device_.close();
      }
    }
    if (rc != openni::STATUS_OK) detail = "no device has serial number '" + serial + "'";
  } else {
    rc = device_.open(uri.empty() ? openni::ANY_DEVICE : uri.c_str());
  }
  if (rc != openni::STATUS_OK) {
    *error = "openni2: cannot open " + (uri.empty() ? std::string("any device") : "'" + uri + "'") +
             ": " + (detail.empty() ? ExtendedError() : detail) + ". " + DescribeDevices();
    return false;
  }
  const openni::DeviceInfo& device_info = device_.getDeviceInfo();
  info_ = OpenNI2CameraInfo{};
  info_.uri = device_info.getUri();
  info_.name = std::string(device_info.getVendor()) + " " + device_info.getName();
  info_.is_file = device_.isFile();
  if (info_.is_file && device_.getPlaybackControl()) {
    device_.getPlaybackControl()->setRepeatEnabled(false);  // a recording ends: kEndOfStream
  }
  return true;
}

bool OpenNI2Camera::Impl::CreateDepthStream(VideoModeSpec* depth_mode, std::string* error) {
  if (!device_.hasSensor(openni::SENSOR_DEPTH) ||
      depth_.create(device_, openni::SENSOR_DEPTH) != openni::STATUS_OK) {
    *error = "openni2: " + info_.uri + " has no usable depth stream: " + ExtendedError();
    return false;
  }
  if (!ApplyMode(&depth_, {options_.width, options_.height, options_.fps, 0},
                 {openni::PIXEL_FORMAT_DEPTH_1_MM, openni::PIXEL_FORMAT_DEPTH_100_UM}, "depth",
                 depth_mode, error))
    return false;
  depth_scale_um_ = depth_mode->pixel_format == openni::PIXEL_FORMAT_DEPTH_100_UM ? 100 : 1000;
  info_.depth_mode = Describe(*depth_mode);
  info_.fps = depth_mode->fps;
  depth_.setMirroringEnabled(false);  // a device that cannot is reported, not refused
  info_.mirrored = depth_.getMirroringEnabled();

  return true;
}

bool OpenNI2Camera::Impl::CreateColorStream(const VideoModeSpec& depth_mode, std::string* error) {
  if (options_.color && device_.hasSensor(openni::SENSOR_COLOR) &&
      color_.create(device_, openni::SENSOR_COLOR) == openni::STATUS_OK) {
    VideoModeSpec color_mode;
    if (!ApplyMode(&color_, {depth_mode.width, depth_mode.height, depth_mode.fps, 0},
                   {openni::PIXEL_FORMAT_RGB888}, "color", &color_mode, error))
      return false;
    has_color_ = true;
    info_.color_mode = Describe(color_mode);
    color_.setMirroringEnabled(false);
    info_.mirrored = info_.mirrored || color_.getMirroringEnabled();
    if (options_.registration &&
        device_.isImageRegistrationModeSupported(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR)) {
      device_.setImageRegistrationMode(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR);
    }
    info_.registered =
        device_.getImageRegistrationMode() == openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR;
    device_.setDepthColorSyncEnabled(true);  // best effort: frames of one instant together
  }

  return true;
}

void OpenNI2Camera::Impl::SetIntrinsics(const VideoModeSpec& depth_mode) {
  // Intrinsics from the stream's field of view; a device that reports none (Dummy) gets the
  // fallback.
  const double hfov = depth_.getHorizontalFieldOfView(), vfov = depth_.getVerticalFieldOfView();
  info_.fov_from_device = std::isfinite(hfov) && std::isfinite(vfov) && hfov > 0.1 && hfov < 3.0 &&
                          vfov > 0.1 && vfov < 3.0;
  const double to_rad = M_PI / 180.0;
  intrinsics_ =
      IntrinsicsFromFov(depth_mode.width, depth_mode.height,
                        info_.fov_from_device ? hfov : options_.fallback_hfov_deg * to_rad,
                        info_.fov_from_device ? vfov : options_.fallback_vfov_deg * to_rad);
}

void OpenNI2Camera::Impl::Close() {
  held_ = false;
  held_frame_.release();  // before its stream goes
  if (!open_) return;
  // The Dummy driver's frame thread marks itself running when it first runs: stopped before that,
  // it never stops, and crashes once the stream is destroyed (2 of 10 runs of 30 quick open-close
  // cycles; ASan: 10 of 10). So a started stream is stopped only after it has produced a frame...
  for (openni::VideoStream* stream : {&depth_, &color_}) {
    const bool started = stream == &depth_ ? depth_started_ : color_started_;
    const bool produced = stream == &depth_ ? depth_produced_ : color_produced_;
    if (stream->isValid() && started && !produced) {
      int ready = -1;
      openni::OpenNI::waitForAnyStream(&stream, 1, &ready, kFirstFrameWaitMs);
    }
    if (stream->isValid()) stream->stop();
  }
  // ... and destroyed a little later: the thread also outlives stop() by up to a frame period
  // (destroying at once crashed 3 of 60 runs, after 100 ms none of 300).
  std::this_thread::sleep_for(std::chrono::milliseconds(options_.stop_settle_ms));
  depth_started_ = color_started_ = depth_produced_ = color_produced_ = false;
  if (depth_.isValid()) depth_.destroy();
  if (color_.isValid()) color_.destroy();
  device_.close();
  has_color_ = false;
  open_ = false;
}

hal::ReadStatus OpenNI2Camera::Impl::Read(hal::DepthFrame* depth, hal::ColorFrame* color) {
  if (!open_) {
    const SteadyTime now = std::chrono::steady_clock::now();
    if (now - last_attempt_ < std::chrono::milliseconds(options_.reconnect_interval_ms)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));  // a caller's retry loop idles
      return hal::ReadStatus::kError;
    }
    last_attempt_ = now;
    std::string why;
    if (!Open(&why)) {
      error_ = "openni2: device lost; reconnecting failed: " + why;
      return hal::ReadStatus::kError;
    }
    ++stats_.reconnects;
  }
  if (info_.is_file && file_frames_ > 0 && last_frame_index_ >= file_frames_) {
    return hal::ReadStatus::kEndOfStream;
  }
  openni::VideoStream* streams[1] = {&depth_};
  int ready = -1;
  const openni::Status rc =
      openni::OpenNI::waitForAnyStream(streams, 1, &ready, options_.read_timeout_ms);
  if (rc == openni::STATUS_TIME_OUT && info_.is_file) return hal::ReadStatus::kEndOfStream;
  openni::VideoFrameRef frame;
  if (rc != openni::STATUS_OK || depth_.readFrame(&frame) != openni::STATUS_OK ||
      !frame.isValid()) {
    if (rc == openni::STATUS_TIME_OUT) ++stats_.timeouts;
    error_ = "openni2: " +
             (rc == openni::STATUS_TIME_OUT
                  ? "no depth frame from " + info_.uri + " for " +
                        std::to_string(options_.read_timeout_ms) + " ms (unplugged?)"
                  : "reading a depth frame from " + info_.uri + " failed: " + ExtendedError());
    Close();
    last_attempt_ = std::chrono::steady_clock::now();
    return hal::ReadStatus::kError;
  }
  depth_produced_ = true;
  if (frame.getWidth() != intrinsics_.width || frame.getHeight() != intrinsics_.height) {
    error_ = "openni2: frame of " + std::to_string(frame.getWidth()) + "x" +
             std::to_string(frame.getHeight()) + " from a " + info_.depth_mode + " stream";
    return hal::ReadStatus::kError;
  }
  const std::int64_t arrival_ns = clock_->NowNs();
  const std::uint64_t ts_us = frame.getTimestamp();
  if (have_stamp_)
    stats_.frames_dropped += DroppedFramesBetween(last_timestamp_us_, ts_us, info_.fps);
  have_stamp_ = true;
  last_timestamp_us_ = ts_us;
  last_frame_index_ = frame.getFrameIndex();
  const auto device_ns = static_cast<std::int64_t>(ts_us) * 1000;
  last_stamp_ns_ = info_.is_file ? device_ns : mapper_.Map(device_ns, arrival_ns);
  ++stats_.frames;
  held_ = !depth && !color;
  if (!depth) {                      // consumed without its depth image (hal/devices.hpp)
    if (held_) held_frame_ = frame;  // for Retrieve: the driver keeps it while referenced
    if (color) ReadColor(color);
    return hal::ReadStatus::kOk;
  }
  ConvertDepth(frame, depth);
  if (color) ReadColor(color);
  return hal::ReadStatus::kOk;
}

hal::ReadStatus OpenNI2Camera::Impl::Retrieve(hal::DepthFrame* depth, hal::ColorFrame* color) {
  if (!held_ || !open_) {
    error_ = "openni2: no frame read without its images to retrieve";
    return hal::ReadStatus::kError;
  }
  held_ = false;
  if (depth) ConvertDepth(held_frame_, depth);
  held_frame_.release();
  if (color) ReadColor(color);
  return hal::ReadStatus::kOk;
}

void OpenNI2Camera::Impl::ConvertDepth(const openni::VideoFrameRef& frame,
                                       hal::DepthFrame* depth) const {
  depth->stamp_ns = last_stamp_ns_;
  depth->intrinsics = intrinsics_;
  depth->depth_m.resize(static_cast<std::size_t>(intrinsics_.width) * intrinsics_.height);
  const auto* bytes = static_cast<const std::uint8_t*>(frame.getData());
  const float scale = static_cast<float>(depth_scale_um_) * 1e-6f;  // units -> metres
  for (int v = 0; v < intrinsics_.height; ++v) {
    const auto* row = reinterpret_cast<const openni::DepthPixel*>(
        bytes + static_cast<std::size_t>(v) * frame.getStrideInBytes());
    float* out = depth->depth_m.data() + static_cast<std::size_t>(v) * intrinsics_.width;
    for (int u = 0; u < intrinsics_.width; ++u) out[u] = row[u] * scale;  // 0 stays "no return"
  }
}

void OpenNI2Camera::Impl::ReadColor(hal::ColorFrame* color) {
  color->width = color->height = 0;
  color->rgb.clear();
  if (!has_color_) return;
  // The color frame of the same instant arrives within a frame period of the depth frame.
  openni::VideoStream* streams[1] = {&color_};
  int ready = -1;
  const int period_ms = info_.fps > 0 ? 1000 / info_.fps + 1 : 40;
  openni::VideoFrameRef frame;
  if (openni::OpenNI::waitForAnyStream(streams, 1, &ready, period_ms) != openni::STATUS_OK ||
      color_.readFrame(&frame) != openni::STATUS_OK || !frame.isValid()) {
    return;  // no color this time: color is optional
  }
  color_produced_ = true;
  const auto device_ns = static_cast<std::int64_t>(frame.getTimestamp()) * 1000;
  color->stamp_ns = info_.is_file ? device_ns : device_ns + mapper_.offset_ns();
  color->width = frame.getWidth();
  color->height = frame.getHeight();
  const std::size_t row_bytes = static_cast<std::size_t>(color->width) * 3;
  color->rgb.resize(row_bytes * color->height);
  const auto* bytes = static_cast<const std::uint8_t*>(frame.getData());
  for (int v = 0; v < color->height; ++v) {
    std::memcpy(color->rgb.data() + v * row_bytes,
                bytes + static_cast<std::size_t>(v) * frame.getStrideInBytes(), row_bytes);
  }
}

OpenNI2Camera::OpenNI2Camera(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
OpenNI2Camera::~OpenNI2Camera() = default;

hal::CameraIntrinsics OpenNI2Camera::Intrinsics() const { return impl_->intrinsics_; }

hal::ReadStatus OpenNI2Camera::Read(hal::DepthFrame* depth, hal::ColorFrame* color) {
  return impl_->Read(depth, color);
}

std::int64_t OpenNI2Camera::LastStampNs() const { return impl_->last_stamp_ns_; }
hal::ReadStatus OpenNI2Camera::Retrieve(hal::DepthFrame* depth, hal::ColorFrame* color) {
  return impl_->Retrieve(depth, color);
}
std::string OpenNI2Camera::LastError() const { return impl_->error_; }
const OpenNI2CameraInfo& OpenNI2Camera::info() const { return impl_->info_; }
OpenNI2CameraStats OpenNI2Camera::stats() const { return impl_->stats_; }

std::unique_ptr<OpenNI2Camera> MakeOpenNI2Camera(const OpenNI2CameraOptions& options,
                                                 const hal::Clock* clock, std::string* error) {
  if (options.width <= 0 || options.height <= 0 || options.fps <= 0 ||
      options.read_timeout_ms <= 0 || options.reconnect_interval_ms < 0 ||
      !(options.fallback_hfov_deg > 0 && options.fallback_hfov_deg < 180) ||
      !(options.fallback_vfov_deg > 0 && options.fallback_vfov_deg < 180) ||
      options.stop_settle_ms < 0) {
    *error =
        "openni2: impossible options (sizes, rate and timeouts must be > 0, fields of view in "
        "(0, 180) degrees)";
    return nullptr;
  }
  auto impl = std::make_unique<OpenNI2Camera::Impl>(options, clock);
  if (!impl->Open(error)) return nullptr;
  return std::unique_ptr<OpenNI2Camera>(new OpenNI2Camera(std::move(impl)));
}

}  // namespace testbed::drivers
