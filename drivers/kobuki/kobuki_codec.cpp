#include "drivers/kobuki/kobuki_codec.hpp"

#include <cassert>
#include <cmath>
#include <limits>

namespace testbed::drivers::kobuki {
namespace {

void PutU16(std::uint16_t value, std::vector<std::uint8_t>* out) {
  out->push_back(static_cast<std::uint8_t>(value & 0xFF));
  out->push_back(static_cast<std::uint8_t>(value >> 8));
}

void PutI16(std::int16_t value, std::vector<std::uint8_t>* out) {
  PutU16(static_cast<std::uint16_t>(value), out);
}

std::uint16_t GetU16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (static_cast<unsigned>(p[1]) << 8));
}

std::int16_t GetI16(const std::uint8_t* p) { return static_cast<std::int16_t>(GetU16(p)); }

BasicSensorData ParseBasic(const std::uint8_t* p) {
  BasicSensorData d;
  d.timestamp_ms = GetU16(p + 0);
  d.bumper = p[2];
  d.wheel_drop = p[3];
  d.cliff = p[4];
  d.left_encoder = GetU16(p + 5);
  d.right_encoder = GetU16(p + 7);
  d.left_pwm = static_cast<std::int8_t>(p[9]);
  d.right_pwm = static_cast<std::int8_t>(p[10]);
  d.buttons = p[11];
  d.charger = p[12];
  d.battery = p[13];
  d.over_current = p[14];
  return d;
}

InertialSensorData ParseInertial(const std::uint8_t* p) {
  InertialSensorData d;
  d.angle_centideg = GetI16(p + 0);
  d.angle_rate_centideg_s = GetI16(p + 2);
  d.unused[0] = p[4];
  d.unused[1] = p[5];
  d.unused[2] = p[6];
  return d;
}

// Rounds to the nearest int16, saturating at its range.
std::int16_t SaturateI16(double value) {
  constexpr double kMax = std::numeric_limits<std::int16_t>::max();
  constexpr double kMin = std::numeric_limits<std::int16_t>::min();
  const double r = std::round(value);
  if (!(r < kMax)) return std::numeric_limits<std::int16_t>::max();  // also NaN: caught by caller
  if (r < kMin) return std::numeric_limits<std::int16_t>::min();
  return static_cast<std::int16_t>(r);
}

}  // namespace

std::uint8_t Checksum(const std::uint8_t* bytes, std::size_t size) {
  std::uint8_t cs = 0;
  for (std::size_t i = 0; i < size; ++i) cs ^= bytes[i];
  return cs;
}

bool PacketDecoder::ParsePayload(const std::uint8_t* payload, std::size_t size,
                                 Packet* packet) const {
  std::size_t i = 0;
  while (i < size) {
    if (size - i < 2) return false;  // a sub-payload header cut by the packet's end
    const std::uint8_t id = payload[i];
    const std::uint8_t len = payload[i + 1];
    const std::uint8_t* data = payload + i + 2;
    if (size - i - 2 < len) return false;  // data overruns the packet
    if (direction_ == Direction::kFeedback && id == kFeedbackBasicSensorData) {
      if (len != kBasicSensorDataSize) return false;
      packet->basic = ParseBasic(data);
    } else if (direction_ == Direction::kFeedback && id == kFeedbackInertialSensorData) {
      if (len != kInertialSensorDataSize) return false;
      packet->inertial = ParseInertial(data);
    } else if (direction_ == Direction::kCommand && id == kCommandBaseControl) {
      if (len != kBaseControlSize) return false;
      packet->base_control = BaseControl{GetI16(data), GetI16(data + 2)};
    } else {
      ++packet->unknown_subpayloads;
    }
    i += 2 + static_cast<std::size_t>(len);
  }
  return true;
}

void PacketDecoder::Feed(const std::uint8_t* data, std::size_t size, std::vector<Packet>* out) {
  buffer_.insert(buffer_.end(), data, data + size);
  for (;;) {
    // Find a header.
    std::size_t i = start_;
    while (i + 1 < buffer_.size() && !(buffer_[i] == kHeader0 && buffer_[i + 1] == kHeader1)) ++i;
    // A lone trailing 0xAA may be the first half of a header: keep it.
    if (i + 1 >= buffer_.size() && i < buffer_.size() && buffer_[i] != kHeader0) ++i;
    stats_.discarded_bytes += i - start_;
    start_ = i;
    if (buffer_.size() - start_ < 3) break;  // need header + length
    const std::uint8_t length = buffer_[start_ + 2];
    if (length < kMinLength) {
      ++stats_.bad_lengths;
      stats_.discarded_bytes += 1;
      start_ += 1;  // not a header after all; rescan from the next byte
      continue;
    }
    const std::size_t total = 3 + static_cast<std::size_t>(length) + 1;
    if (buffer_.size() - start_ < total) break;  // wait for the rest
    const std::uint8_t* frame = buffer_.data() + start_;
    if (Checksum(frame + 2, 1 + length) != frame[3 + length]) {
      ++stats_.bad_checksums;
      stats_.discarded_bytes += 1;
      start_ += 1;  // the header may have been garbage, or the packet truncated: rescan inside it
      continue;
    }
    Packet packet;
    if (ParsePayload(frame + 3, length, &packet)) {
      ++stats_.packets;
      out->push_back(packet);
    } else {
      ++stats_.malformed;
    }
    start_ += total;
  }
  // Compact the buffer once the consumed prefix dominates (amortised O(1) per byte).
  if (start_ > 0 && start_ * 2 >= buffer_.size()) {
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(start_));
    start_ = 0;
  }
}

std::vector<std::uint8_t> EncodePacket(const std::vector<SubPayload>& subpayloads) {
  std::vector<std::uint8_t> bytes = {kHeader0, kHeader1, 0};
  for (const SubPayload& s : subpayloads) {
    assert(s.data.size() <= 255);
    bytes.push_back(s.id);
    bytes.push_back(static_cast<std::uint8_t>(s.data.size()));
    bytes.insert(bytes.end(), s.data.begin(), s.data.end());
  }
  const std::size_t length = bytes.size() - 3;
  assert(length >= kMinLength && length <= 255);
  bytes[2] = static_cast<std::uint8_t>(length);
  bytes.push_back(Checksum(bytes.data() + 2, 1 + length));
  return bytes;
}

SubPayload EncodeBasicSensorData(const BasicSensorData& d) {
  SubPayload s{kFeedbackBasicSensorData, {}};
  PutU16(d.timestamp_ms, &s.data);
  s.data.push_back(d.bumper);
  s.data.push_back(d.wheel_drop);
  s.data.push_back(d.cliff);
  PutU16(d.left_encoder, &s.data);
  PutU16(d.right_encoder, &s.data);
  s.data.push_back(static_cast<std::uint8_t>(d.left_pwm));
  s.data.push_back(static_cast<std::uint8_t>(d.right_pwm));
  s.data.push_back(d.buttons);
  s.data.push_back(d.charger);
  s.data.push_back(d.battery);
  s.data.push_back(d.over_current);
  assert(s.data.size() == kBasicSensorDataSize);
  return s;
}

SubPayload EncodeInertialSensorData(const InertialSensorData& d) {
  SubPayload s{kFeedbackInertialSensorData, {}};
  PutI16(d.angle_centideg, &s.data);
  PutI16(d.angle_rate_centideg_s, &s.data);
  s.data.insert(s.data.end(), d.unused, d.unused + 3);
  assert(s.data.size() == kInertialSensorDataSize);
  return s;
}

SubPayload EncodeBaseControl(const BaseControl& command) {
  SubPayload s{kCommandBaseControl, {}};
  PutI16(command.speed_mm_s, &s.data);
  PutI16(command.radius_mm, &s.data);
  return s;
}

BaseControl BaseControlFromVelocity(double linear_m_s, double angular_rad_s, double wheel_base_m) {
  if (!std::isfinite(linear_m_s) || !std::isfinite(angular_rad_s)) return BaseControl{};  // stop
  constexpr double kEpsilon = 1e-4;  // below 0.1 mm/s or 1e-4 rad/s the command rounds to zero
  const double v_mm = 1000.0 * linear_m_s;
  const double half_base_mm = 500.0 * wheel_base_m;
  if (std::abs(angular_rad_s) < kEpsilon) return BaseControl{SaturateI16(v_mm), 0};
  const double radius_mm = v_mm / angular_rad_s;
  // |radius| <= 1 mm is a turn on the spot; below 1.5 mm it would also round to the reserved
  // value 1.
  if (std::abs(linear_m_s) < kEpsilon || std::abs(radius_mm) < 1.5) {
    // On the spot: the right wheel's speed, b * omega / 2.
    return BaseControl{SaturateI16(half_base_mm * angular_rad_s), 1};
  }
  if (std::abs(radius_mm) > std::numeric_limits<std::int16_t>::max()) {
    return BaseControl{SaturateI16(v_mm), 0};  // a radius this large is straight to 16 bits
  }
  const std::int16_t radius = SaturateI16(radius_mm);
  // The outer wheel's speed: (R + b/2) * omega turning left, (R - b/2) * omega turning right.
  const double outer = radius > 0 ? (radius + half_base_mm) * angular_rad_s
                                  : (radius - half_base_mm) * angular_rad_s;
  return BaseControl{SaturateI16(outer), radius};
}

WheelSpeeds WheelSpeedsFromBaseControl(const BaseControl& command, double wheel_base_m) {
  const double speed = command.speed_mm_s / 1000.0;
  const double half_base = wheel_base_m / 2.0;
  if (command.radius_mm == 0) return WheelSpeeds{speed, speed};
  if (command.radius_mm == 1) return WheelSpeeds{-speed, speed};
  const double radius = command.radius_mm / 1000.0;
  const double omega = radius > 0 ? speed / (radius + half_base) : speed / (radius - half_base);
  return WheelSpeeds{(radius - half_base) * omega, (radius + half_base) * omega};
}

}  // namespace testbed::drivers::kobuki
