#include "drivers/kobuki/kobuki_link.hpp"

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>

#include "drivers/kobuki/serial_port.hpp"

namespace testbed::drivers {
namespace {

constexpr double kCentidegToRad = M_PI / 18000.0;

template <typename Sample>
void PushBounded(std::deque<Sample>* queue, const Sample& sample, int max_size,
                 std::uint64_t* dropped) {
  queue->push_back(sample);
  while (static_cast<int>(queue->size()) > max_size) {
    queue->pop_front();
    ++*dropped;
  }
}

template <typename Sample>
void TakeUntil(std::deque<Sample>* queue, std::int64_t until_ns, std::vector<Sample>* out) {
  while (!queue->empty() && queue->front().stamp_ns <= until_ns) {
    out->push_back(queue->front());
    queue->pop_front();
  }
}

}  // namespace

std::shared_ptr<KobukiLink> KobukiLink::Open(const KobukiOptions& options, const hal::Clock* clock,
                                             std::string* error) {
  if (options.wheel_base_m <= 0 || options.connect_timeout_ms <= 0 ||
      options.data_timeout_ms <= 0 || options.command_period_ms <= 0 ||
      options.max_queued_samples <= 0 || !(options.max_clock_drift >= 0)) {
    *error =
        "kobuki: impossible options (wheel_base_m, timeouts, periods and queue sizes must be > 0)";
    return nullptr;
  }
  const int fd = OpenRawSerialPort(options.port, options.baud, error);
  if (fd < 0) return nullptr;
  int pipe_fds[2];
  if (::pipe2(pipe_fds, O_NONBLOCK | O_CLOEXEC) != 0) {
    *error = std::string("kobuki: cannot create a pipe: ") + std::strerror(errno);
    ::close(fd);
    return nullptr;
  }
  std::shared_ptr<KobukiLink> link(new KobukiLink(options, clock, fd, pipe_fds[0], pipe_fds[1]));
  if (!link->WaitForFirstPacket(error)) return nullptr;
  return link;
}

KobukiLink::KobukiLink(const KobukiOptions& options, const hal::Clock* clock, int fd, int wake_read,
                       int wake_write)
    : options_(options),
      clock_(clock ? clock : &own_clock_),
      fd_(fd),
      wake_read_(wake_read),
      wake_write_(wake_write),
      clock_mapper_(options.max_clock_drift) {
  last_valid_packet_ = std::chrono::steady_clock::now();
  next_command_ = last_valid_packet_;
  thread_ = std::thread([this] { Run(); });
}

KobukiLink::~KobukiLink() {
  stop_ = true;
  Wake();
  if (thread_.joinable()) thread_.join();
  bool stop_base = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_base = command_.has_value() && !failed_;
  }
  if (stop_base) {  // best effort: never leave the base driving on its last command
    const auto bytes = kobuki::EncodePacket({kobuki::EncodeBaseControl(kobuki::BaseControl{})});
    [[maybe_unused]] const ssize_t n = ::write(fd_, bytes.data(), bytes.size());
  }
  ::close(fd_);
  ::close(wake_read_);
  ::close(wake_write_);
}

bool KobukiLink::WaitForFirstPacket(std::string* error) {
  std::unique_lock<std::mutex> lock(mutex_);
  first_packet_.wait_for(lock, std::chrono::milliseconds(options_.connect_timeout_ms),
                         [this] { return got_packet_ || failed_; });
  if (got_packet_ && !failed_) return true;
  *error = failed_ ? error_ : NoPacketMessage(stats_.discarded_bytes, stats_.bad_checksums);
  return false;
}

std::string KobukiLink::NoPacketMessage(std::uint64_t discarded_bytes,
                                        std::uint64_t bad_checksums) const {
  const std::string counts = std::to_string(discarded_bytes) + " bytes discarded, " +
                             std::to_string(bad_checksums) + " bad checksums";
  if (!got_packet_) {
    return "kobuki: no valid Kobuki packet with sensor data on " + options_.port + " within " +
           std::to_string(options_.connect_timeout_ms) + " ms (" + counts + ", " +
           std::to_string(stats_.packets_without_data) +
           " packets without sensor data): is the base switched on, and is this its port?";
  }
  return "kobuki: no encoder data on " + options_.port + " for " +
         std::to_string(options_.data_timeout_ms) + " ms (" + counts + ", " +
         std::to_string(stats_.packets_without_data) +
         " packets without sensor data): base switched off, disconnected or not streaming";
}

void KobukiLink::Wake() {
  const char byte = 1;
  [[maybe_unused]] const ssize_t n = ::write(wake_write_, &byte, 1);  // full pipe: already awake
}

void KobukiLink::Fail(const std::string& message) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!failed_) {
    failed_ = true;
    error_ = message;
  }
  first_packet_.notify_all();
}

void KobukiLink::Run() {
  while (!stop_) {
    const auto now = std::chrono::steady_clock::now();
    const auto data_deadline =
        last_valid_packet_ + std::chrono::milliseconds(got_packet_ ? options_.data_timeout_ms
                                                                   : options_.connect_timeout_ms);
    auto wake_at = std::min(data_deadline, now + std::chrono::milliseconds(50));
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (command_) wake_at = std::min(wake_at, next_command_);
    }
    const int timeout_ms = static_cast<int>(std::max<std::int64_t>(
        0, std::chrono::duration_cast<std::chrono::milliseconds>(wake_at - now).count() + 1));
    pollfd fds[2] = {{fd_, POLLIN, 0}, {wake_read_, POLLIN, 0}};
    const int ready = ::poll(fds, 2, timeout_ms);
    if (ready < 0 && errno != EINTR) {
      Fail("kobuki: poll failed on " + options_.port + ": " + std::strerror(errno));
      return;
    }
    if (ready > 0 && (fds[1].revents & POLLIN)) {
      char drain[64];
      while (::read(wake_read_, drain, sizeof drain) > 0) {
      }
    }
    if (stop_) return;
    if (ready > 0 && (fds[0].revents & POLLIN)) {
      if (!ReadAvailable()) return;
    } else if (ready > 0 && (fds[0].revents & (POLLHUP | POLLERR | POLLNVAL))) {
      Fail("kobuki: " + options_.port + " hung up (device unplugged or emulator stopped)");
      return;
    }
    const auto after = std::chrono::steady_clock::now();
    if (after > data_deadline + std::chrono::milliseconds(1)) {
      Fail(NoPacketMessage(decoder_.stats().discarded_bytes, decoder_.stats().bad_checksums));
      return;
    }
    if (!WriteCommandIfDue(after)) return;
  }
}

bool KobukiLink::ReadAvailable() {
  std::uint8_t buffer[512];
  std::vector<kobuki::Packet> packets;
  for (int chunk = 0; chunk < 16; ++chunk) {  // bounded: commands and timeouts get their turn
    const ssize_t n = ::read(fd_, buffer, sizeof buffer);
    if (n == 0) {
      Fail("kobuki: end of file on " + options_.port + " (device disconnected)");
      return false;
    }
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK) break;
      if (errno == EINTR) continue;
      Fail("kobuki: read error on " + options_.port + ": " + std::strerror(errno) +
           " (device disconnected?)");
      return false;
    }
    const std::int64_t arrival_ns = clock_->NowNs();
    packets.clear();
    decoder_.Feed(buffer, static_cast<std::size_t>(n), &packets);
    bool data = false;
    for (const kobuki::Packet& p : packets) data = HandlePacket(p, arrival_ns) || data;
    if (data) last_valid_packet_ = std::chrono::steady_clock::now();
  }
  std::lock_guard<std::mutex> lock(mutex_);
  const kobuki::DecoderStats& d = decoder_.stats();
  stats_.packets = d.packets;
  stats_.bad_checksums = d.bad_checksums;
  stats_.discarded_bytes = d.discarded_bytes;
  stats_.malformed = d.malformed;
  return true;
}

bool KobukiLink::HandlePacket(const kobuki::Packet& packet, std::int64_t arrival_ns) {
  if (!packet.basic && !packet.inertial) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.packets_without_data;
    return false;
  }
  std::int64_t stamp_ns;
  if (packet.basic) {
    const std::int64_t device_ms = timestamp_unwrapper_.Unwrap(packet.basic->timestamp_ms);
    stamp_ns = clock_mapper_.Map(device_ms * 1000000, arrival_ns);
  } else {
    stamp_ns = std::max(arrival_ns, last_stamp_ns_ + 1);  // no device time in this packet
  }
  last_stamp_ns_ = stamp_ns;
  hal::GyroSample gyro;
  if (packet.inertial) {
    const double raw = packet.inertial->angle_centideg * kCentidegToRad;
    if (have_yaw_) {
      yaw_ += std::remainder(raw - last_raw_yaw_, 2.0 * M_PI);  // continuous across +-180 degrees
    } else {
      yaw_ = raw;
      have_yaw_ = true;
    }
    last_raw_yaw_ = raw;
    gyro.stamp_ns = stamp_ns;
    gyro.yaw_rate = packet.inertial->angle_rate_centideg_s * kCentidegToRad;
    gyro.has_angle = true;
    gyro.yaw_angle = yaw_;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (packet.basic) {
    const hal::WheelEncoderSample sample{stamp_ns, packet.basic->left_encoder,
                                         packet.basic->right_encoder};
    // Steps of the 16-bit counters, wrapping; at least one 20 ms packet period of allowance.
    const double dt = std::max(0.02, (stamp_ns - last_ticks_.stamp_ns) * 1e-9);
    const auto step = [](std::uint16_t a, std::uint16_t b) {
      return std::abs(
          static_cast<int>(static_cast<std::int16_t>(static_cast<std::uint16_t>(a - b))));
    };
    const bool jump = have_ticks_ && std::max(step(sample.left_ticks, last_ticks_.left_ticks),
                                              step(sample.right_ticks, last_ticks_.right_ticks)) >
                                         options_.max_ticks_per_second * dt;
    if (jump) {
      ++stats_.rejected_jumps;
    } else {
      have_ticks_ = true;
      last_ticks_ = sample;
      PushBounded(&encoders_, sample, options_.max_queued_samples, &stats_.dropped_samples);
    }
  }
  if (packet.inertial) {
    PushBounded(&gyro_, gyro, options_.max_queued_samples, &stats_.dropped_samples);
  }
  if (!got_packet_) {
    got_packet_ = true;
    first_packet_.notify_all();
  }
  return packet.basic.has_value();
}

bool KobukiLink::WriteCommandIfDue(SteadyTime now) {
  kobuki::BaseControl command;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!command_ || (!command_dirty_ && now < next_command_)) return true;
    command = *command_;
    command_dirty_ = false;
    next_command_ = now + std::chrono::milliseconds(options_.command_period_ms);
  }
  const auto bytes = kobuki::EncodePacket({kobuki::EncodeBaseControl(command)});
  const ssize_t n = ::write(fd_, bytes.data(), bytes.size());
  if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
    Fail("kobuki: write error on " + options_.port + ": " + std::strerror(errno));
    return false;
  }
  // A full output buffer (n < 0 with EAGAIN, or a short write) loses at most this copy: the command
  // is re-sent next period, and the decoder on the other side resynchronises on a cut packet.
  if (n == static_cast<ssize_t>(bytes.size())) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.commands_sent;
  }
  return true;
}

hal::ReadStatus KobukiLink::TakeEncoders(std::int64_t until_ns,
                                         std::vector<hal::WheelEncoderSample>* out) {
  std::lock_guard<std::mutex> lock(mutex_);
  TakeUntil(&encoders_, until_ns, out);
  return failed_ ? hal::ReadStatus::kError : hal::ReadStatus::kOk;
}

hal::ReadStatus KobukiLink::TakeGyro(std::int64_t until_ns, std::vector<hal::GyroSample>* out) {
  std::lock_guard<std::mutex> lock(mutex_);
  TakeUntil(&gyro_, until_ns, out);
  return failed_ ? hal::ReadStatus::kError : hal::ReadStatus::kOk;
}

void KobukiLink::SetCommand(const kobuki::BaseControl& command) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    command_ = command;
    command_dirty_ = true;
  }
  Wake();
}

std::string KobukiLink::LastError() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return error_;
}

KobukiStats KobukiLink::Stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

}  // namespace testbed::drivers
