// libFuzzer target: the Kobuki serial protocol decoder (drivers/kobuki/kobuki_codec.hpp).
//
// Input: one control byte, then the serial byte stream. The control byte's bit 0 picks the
// direction (feedback or command identifiers), the other bits a chunk size of 1..128 bytes. The
// stream is decoded twice, in one Feed and in chunks as a serial port delivers it: the decoder
// promises "any split", so packets, counters and pending bytes must be the same. Also checked:
// the buffered remainder stays below one packet (memory bounded by the protocol, not the stream),
// and every accepted packet re-encodes to a packet that decodes to the same fields.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "drivers/kobuki/kobuki_codec.hpp"
#include "fuzz/check.hpp"

namespace {

using testbed::fuzz::Check;

namespace kobuki = testbed::drivers::kobuki;

// The largest frame: 2 header bytes, the length byte, 255 payload bytes, the checksum.
constexpr std::size_t kMaxFrame = 3 + 255 + 1;

bool SameBasic(const kobuki::BasicSensorData& a, const kobuki::BasicSensorData& b) {
  return a.timestamp_ms == b.timestamp_ms && a.bumper == b.bumper && a.wheel_drop == b.wheel_drop &&
         a.cliff == b.cliff && a.left_encoder == b.left_encoder &&
         a.right_encoder == b.right_encoder && a.left_pwm == b.left_pwm &&
         a.right_pwm == b.right_pwm && a.buttons == b.buttons && a.charger == b.charger &&
         a.battery == b.battery && a.over_current == b.over_current;
}

bool SameInertial(const kobuki::InertialSensorData& a, const kobuki::InertialSensorData& b) {
  return a.angle_centideg == b.angle_centideg &&
         a.angle_rate_centideg_s == b.angle_rate_centideg_s &&
         std::memcmp(a.unused, b.unused, sizeof a.unused) == 0;
}

bool SamePacket(const kobuki::Packet& a, const kobuki::Packet& b, bool count_unknown) {
  if (a.basic.has_value() != b.basic.has_value() ||
      a.inertial.has_value() != b.inertial.has_value() ||
      a.base_control.has_value() != b.base_control.has_value())
    return false;
  if (a.basic && !SameBasic(*a.basic, *b.basic)) return false;
  if (a.inertial && !SameInertial(*a.inertial, *b.inertial)) return false;
  if (a.base_control && (a.base_control->speed_mm_s != b.base_control->speed_mm_s ||
                         a.base_control->radius_mm != b.base_control->radius_mm))
    return false;
  return !count_unknown || a.unknown_subpayloads == b.unknown_subpayloads;
}

bool SameStats(const kobuki::DecoderStats& a, const kobuki::DecoderStats& b) {
  return a.packets == b.packets && a.discarded_bytes == b.discarded_bytes &&
         a.bad_checksums == b.bad_checksums && a.bad_lengths == b.bad_lengths &&
         a.malformed == b.malformed;
}

// The packet's known sub-payloads encoded again (unknown ones are dropped: not kept by the
// decoder), then decoded: the same fields come out.
void CheckReencodes(kobuki::Direction direction, const kobuki::Packet& p) {
  std::vector<kobuki::SubPayload> subs;
  if (p.basic) subs.push_back(kobuki::EncodeBasicSensorData(*p.basic));
  if (p.inertial) subs.push_back(kobuki::EncodeInertialSensorData(*p.inertial));
  if (p.base_control) subs.push_back(kobuki::EncodeBaseControl(*p.base_control));
  if (subs.empty()) return;
  const std::vector<std::uint8_t> bytes = kobuki::EncodePacket(subs);
  kobuki::PacketDecoder decoder(direction);
  std::vector<kobuki::Packet> out;
  decoder.Feed(bytes.data(), bytes.size(), &out);
  Check(out.size() == 1 && SamePacket(out[0], p, false), "a decoded packet re-encodes");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const auto direction = (data[0] & 1) ? kobuki::Direction::kCommand : kobuki::Direction::kFeedback;
  const std::size_t chunk = 1 + (data[0] >> 1);
  const std::uint8_t* stream = data + 1;
  const std::size_t n = size - 1;

  kobuki::PacketDecoder whole(direction);
  std::vector<kobuki::Packet> whole_packets;
  whole.Feed(stream, n, &whole_packets);

  kobuki::PacketDecoder split(direction);
  std::vector<kobuki::Packet> split_packets;
  for (std::size_t at = 0; at < n; at += chunk) {
    split.Feed(stream + at, at + chunk < n ? chunk : n - at, &split_packets);
    Check(split.pending_bytes() < kMaxFrame, "less than a frame stays buffered");
  }
  Check(whole.pending_bytes() < kMaxFrame, "less than a frame stays buffered");
  Check(whole.pending_bytes() == split.pending_bytes(), "same pending bytes in one feed or split");
  Check(SameStats(whole.stats(), split.stats()), "same counters in one feed or split");
  Check(whole_packets.size() == split_packets.size(), "same packets in one feed or split");
  Check(whole.stats().packets == whole_packets.size(), "the packet counter counts packets");
  for (std::size_t i = 0; i < whole_packets.size(); ++i) {
    Check(SamePacket(whole_packets[i], split_packets[i], true), "same packet in one feed or split");
    CheckReencodes(direction, whole_packets[i]);
  }
  return 0;
}
