// The Kobuki serial protocol: packet framing, the sub-payloads this project uses, and the base
// control command's (speed, radius) convention. Pure byte manipulation: no I/O, no threads.
//
// Framing (both directions): 0xAA 0x55, a length byte L (size of the payload, >= 3), L payload
// bytes, and a checksum byte, the XOR of the length byte and every payload byte. The payload is a
// sequence of sub-payloads: identifier byte, size byte, data. Multi-byte fields are little-endian.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace testbed::drivers::kobuki {

inline constexpr std::uint8_t kHeader0 = 0xAA;
inline constexpr std::uint8_t kHeader1 = 0x55;
/// Smallest legal length byte (one sub-payload with at least one data byte).
inline constexpr std::uint8_t kMinLength = 3;

// Sub-payload identifiers. Feedback (robot -> host) and commands (host -> robot) have separate
// spaces.
inline constexpr std::uint8_t kFeedbackBasicSensorData = 0x01;
inline constexpr std::uint8_t kFeedbackInertialSensorData = 0x04;
inline constexpr std::uint8_t kCommandBaseControl = 0x01;

inline constexpr std::uint8_t kBasicSensorDataSize = 15;
inline constexpr std::uint8_t kInertialSensorDataSize = 7;
inline constexpr std::uint8_t kBaseControlSize = 4;

/// Feedback id 0x01, streamed at 50 Hz.
struct BasicSensorData {
  std::uint16_t timestamp_ms = 0;   ///< robot clock, milliseconds, wraps at 65536
  std::uint8_t bumper = 0;          ///< bit 0 right, 1 centre, 2 left
  std::uint8_t wheel_drop = 0;      ///< bit 0 right, 1 left
  std::uint8_t cliff = 0;           ///< bit 0 right, 1 centre, 2 left
  std::uint16_t left_encoder = 0;   ///< ticks, wraps at 65536
  std::uint16_t right_encoder = 0;  ///< ticks, wraps at 65536
  std::int8_t left_pwm = 0;         ///< percent of full power, signed
  std::int8_t right_pwm = 0;        ///< percent of full power, signed
  std::uint8_t buttons = 0;         ///< bit 0 B0, 1 B1, 2 B2
  std::uint8_t charger = 0;         ///< charging state (0 discharging)
  std::uint8_t battery = 0;         ///< battery voltage, 0.1 V
  std::uint8_t over_current = 0;    ///< bit 0 left wheel, 1 right wheel
};

/// Feedback id 0x04: the factory-calibrated gyro's integrated heading and rate.
struct InertialSensorData {
  std::int16_t angle_centideg = 0;         ///< heading, 0.01 degree, counter-clockwise positive
  std::int16_t angle_rate_centideg_s = 0;  ///< yaw rate, 0.01 degree/s, counter-clockwise positive
  std::uint8_t unused[3] = {0, 0, 0};
};

/// Command id 0x01. Radius conventions: 0 drives straight at `speed_mm_s`; 1 turns on the spot with
/// `speed_mm_s` the right wheel's speed (positive: counter-clockwise); any other value is the
/// turning radius (positive: centre of rotation on the left) and `speed_mm_s` the outer wheel's
/// speed.
struct BaseControl {
  std::int16_t speed_mm_s = 0;
  std::int16_t radius_mm = 0;
};

/// One decoded packet: the sub-payloads this project understands. Unknown identifiers are skipped.
struct Packet {
  std::optional<BasicSensorData> basic;
  std::optional<InertialSensorData> inertial;
  std::optional<BaseControl> base_control;  ///< in a command packet (emulator side)
  int unknown_subpayloads = 0;
};

/// Which identifier space the decoder interprets (ids overlap between the two directions).
enum class Direction { kFeedback, kCommand };

/// Counters of everything the decoder threw away.
struct DecoderStats {
  std::uint64_t packets = 0;          ///< packets accepted
  std::uint64_t discarded_bytes = 0;  ///< bytes skipped while searching for a header
  std::uint64_t bad_checksums = 0;    ///< framed packets whose checksum did not match
  std::uint64_t bad_lengths = 0;      ///< length byte below kMinLength
  std::uint64_t malformed = 0;        ///< checksum ok but sub-payloads overran or had wrong sizes
};

/// Incremental decoder: bytes in (any split), packets out. After garbage, a bad checksum or a
/// truncated packet it resynchronises on the next 0xAA 0x55 (scanning from the byte after the
/// rejected header, so a real packet that follows a truncated one is not lost).
class PacketDecoder {
 public:
  explicit PacketDecoder(Direction direction) : direction_(direction) {}

  /// Consumes `size` bytes and appends every complete, valid packet to `out`.
  void Feed(const std::uint8_t* data, std::size_t size, std::vector<Packet>* out);

  const DecoderStats& stats() const { return stats_; }
  /// Bytes buffered waiting for the rest of a packet.
  std::size_t pending_bytes() const { return buffer_.size() - start_; }

 private:
  bool ParsePayload(const std::uint8_t* payload, std::size_t size, Packet* packet) const;

  Direction direction_;
  std::vector<std::uint8_t> buffer_;
  std::size_t start_ = 0;  // first unconsumed byte of buffer_
  DecoderStats stats_;
};

/// A sub-payload to encode: identifier and data bytes.
struct SubPayload {
  std::uint8_t id = 0;
  std::vector<std::uint8_t> data;
};

/// Frames sub-payloads into one packet (header, length, payload, checksum). The payload must fit in
/// 255 bytes (asserted).
std::vector<std::uint8_t> EncodePacket(const std::vector<SubPayload>& subpayloads);

SubPayload EncodeBasicSensorData(const BasicSensorData& data);
SubPayload EncodeInertialSensorData(const InertialSensorData& data);
SubPayload EncodeBaseControl(const BaseControl& command);

/// XOR of the length byte and the payload bytes (`bytes` starts at the length byte).
std::uint8_t Checksum(const std::uint8_t* bytes, std::size_t size);

/// (v, omega) -> base control, with the protocol's radius conventions: omega ~ 0 -> straight
/// (radius 0); v ~ 0 or |radius| <= 1 mm -> pure rotation (radius 1); a radius beyond the 16-bit
/// range
/// -> straight. `wheel_base_m` is the distance between the wheels (Kobuki: 0.230 m). Speeds
/// saturate at the 16-bit range. v in m/s (forward), omega in rad/s (counter-clockwise).
BaseControl BaseControlFromVelocity(double linear_m_s, double angular_rad_s, double wheel_base_m);

/// The wheel speeds a base executes for a base control command (the inverse of the above, as the
/// robot's firmware applies it), in m/s, forward positive.
struct WheelSpeeds {
  double left_m_s = 0.0;
  double right_m_s = 0.0;
};
WheelSpeeds WheelSpeedsFromBaseControl(const BaseControl& command, double wheel_base_m);

}  // namespace testbed::drivers::kobuki
