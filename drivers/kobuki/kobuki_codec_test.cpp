#include "drivers/kobuki/kobuki_codec.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace testbed::drivers::kobuki {
namespace {

using Bytes = std::vector<std::uint8_t>;

// A feedback packet built by hand from the protocol document: basic sensor data (id 0x01, 15 bytes)
// then inertial sensor data (id 0x04, 7 bytes). Length 0x1A = 26 = (2 + 15) + (2 + 7).
const Bytes kFeedback = {
    0xAA, 0x55, 0x1A,        // headers, length
    0x01, 0x0F,              // basic sensor data, 15 bytes:
    0xF0, 0xFF,              //   timestamp 65520 ms (about to wrap)
    0x00, 0x00, 0x00,        //   bumper, wheel drop, cliff
    0x34, 0x12,              //   left encoder 0x1234
    0xFE, 0xFF,              //   right encoder 65534
    0x00, 0x00,              //   left, right PWM
    0x00, 0x00, 0xA0, 0x00,  //   buttons, charger, battery 16.0 V, over-current
    0x04, 0x07,              // inertial sensor data, 7 bytes:
    0xD8, 0xDC,              //   angle -9000 (-90.00 degrees)
    0xDC, 0x05,              //   angle rate 1500 (15.00 degrees/s)
    0x00, 0x00, 0x00,        //   unused
    0x42,                    // checksum: XOR of bytes [2, 29)
};

// A base control command: speed -250 mm/s, radius 1 (turn on the spot, clockwise).
const Bytes kCommand = {0xAA, 0x55, 0x06, 0x01, 0x04, 0x06, 0xFF, 0x01, 0x00, 0xFB};

std::vector<Packet> DecodeAll(Direction direction, const Bytes& bytes, DecoderStats* stats) {
  PacketDecoder decoder(direction);
  std::vector<Packet> packets;
  decoder.Feed(bytes.data(), bytes.size(), &packets);
  if (stats) *stats = decoder.stats();
  return packets;
}

Bytes Concat(std::initializer_list<Bytes> parts) {
  Bytes all;
  for (const Bytes& p : parts) all.insert(all.end(), p.begin(), p.end());
  return all;
}

TEST(KobukiCodec, DecodesRecordedFeedbackPacket) {
  DecoderStats stats;
  const auto packets = DecodeAll(Direction::kFeedback, kFeedback, &stats);
  ASSERT_EQ(packets.size(), 1u);
  ASSERT_TRUE(packets[0].basic && packets[0].inertial);
  EXPECT_FALSE(packets[0].base_control);
  const BasicSensorData& b = *packets[0].basic;
  EXPECT_EQ(b.timestamp_ms, 65520);
  EXPECT_EQ(b.left_encoder, 0x1234);
  EXPECT_EQ(b.right_encoder, 65534);
  EXPECT_EQ(b.battery, 160);
  EXPECT_EQ(packets[0].inertial->angle_centideg, -9000);
  EXPECT_EQ(packets[0].inertial->angle_rate_centideg_s, 1500);
  EXPECT_EQ(stats.packets, 1u);
  EXPECT_EQ(stats.discarded_bytes, 0u);
}

TEST(KobukiCodec, EncoderReproducesRecordedBytes) {
  BasicSensorData b;
  b.timestamp_ms = 65520;
  b.left_encoder = 0x1234;
  b.right_encoder = 65534;
  b.battery = 160;
  InertialSensorData in;
  in.angle_centideg = -9000;
  in.angle_rate_centideg_s = 1500;
  EXPECT_EQ(EncodePacket({EncodeBasicSensorData(b), EncodeInertialSensorData(in)}), kFeedback);
  EXPECT_EQ(EncodePacket({EncodeBaseControl(BaseControl{-250, 1})}), kCommand);
}

TEST(KobukiCodec, DecodesRecordedCommandPacket) {
  const auto packets = DecodeAll(Direction::kCommand, kCommand, nullptr);
  ASSERT_EQ(packets.size(), 1u);
  ASSERT_TRUE(packets[0].base_control);
  EXPECT_EQ(packets[0].base_control->speed_mm_s, -250);
  EXPECT_EQ(packets[0].base_control->radius_mm, 1);
  // The same identifier means something else in the feedback direction: there it is basic sensor
  // data, whose size (15) does not match, so the packet is rejected as malformed.
  DecoderStats stats;
  EXPECT_TRUE(DecodeAll(Direction::kFeedback, kCommand, &stats).empty());
  EXPECT_EQ(stats.malformed, 1u);
}

TEST(KobukiCodec, ResynchronisesAfterGarbage) {
  // Garbage with header look-alikes: a lone 0xAA, and 0xAA 0x55 with an impossible length (1).
  const Bytes garbage = {0x00, 0xAA, 0x13, 0xAA, 0x55, 0x01, 0x7F, 0x55};
  DecoderStats stats;
  const auto packets = DecodeAll(Direction::kFeedback, Concat({garbage, kFeedback}), &stats);
  ASSERT_EQ(packets.size(), 1u);
  EXPECT_EQ(packets[0].basic->left_encoder, 0x1234);
  EXPECT_EQ(stats.discarded_bytes, garbage.size());
  EXPECT_EQ(stats.bad_lengths, 1u);
}

TEST(KobukiCodec, RejectsBadChecksumAndKeepsGoing) {
  Bytes corrupted = kFeedback;
  corrupted[10] ^= 0x01;  // one bit of the left encoder flipped in transit
  DecoderStats stats;
  const auto packets = DecodeAll(Direction::kFeedback, Concat({corrupted, kFeedback}), &stats);
  ASSERT_EQ(packets.size(), 1u);  // only the intact copy
  EXPECT_EQ(packets[0].basic->left_encoder, 0x1234);
  EXPECT_EQ(stats.bad_checksums, 1u);
  EXPECT_EQ(stats.discarded_bytes, corrupted.size());
}

TEST(KobukiCodec, TruncatedPacketDoesNotSwallowTheNextOne) {
  // The first packet lost its last 12 bytes; its length byte reaches into the next packet.
  const Bytes truncated(kFeedback.begin(), kFeedback.end() - 12);
  DecoderStats stats;
  const auto packets = DecodeAll(Direction::kFeedback, Concat({truncated, kFeedback}), &stats);
  ASSERT_EQ(packets.size(), 1u);
  EXPECT_EQ(packets[0].basic->timestamp_ms, 65520);
  EXPECT_EQ(stats.packets, 1u);
  EXPECT_EQ(stats.bad_checksums, 1u);
  EXPECT_EQ(stats.discarded_bytes, truncated.size());
}

TEST(KobukiCodec, AnySplitOfTheStreamGivesTheSamePackets) {
  const Bytes garbage = {0x17, 0xAA};
  const Bytes stream = Concat({garbage, kFeedback, kFeedback, garbage, kFeedback});
  for (std::size_t split = 0; split <= stream.size(); ++split) {
    PacketDecoder decoder(Direction::kFeedback);
    std::vector<Packet> packets;
    decoder.Feed(stream.data(), split, &packets);
    decoder.Feed(stream.data() + split, stream.size() - split, &packets);
    ASSERT_EQ(packets.size(), 3u) << "split at " << split;
    EXPECT_EQ(decoder.stats().discarded_bytes, 2 * garbage.size()) << "split at " << split;
    EXPECT_EQ(decoder.pending_bytes(), 0u);
  }
  PacketDecoder bytewise(Direction::kFeedback);
  std::vector<Packet> packets;
  for (std::uint8_t byte : stream) bytewise.Feed(&byte, 1, &packets);
  EXPECT_EQ(packets.size(), 3u);
}

TEST(KobukiCodec, SkipsUnknownSubPayloads) {
  // A cliff sub-payload (id 0x05, 6 bytes) the project does not use, then basic sensor data.
  const Bytes packet = EncodePacket(
      {SubPayload{0x05, {1, 2, 3, 4, 5, 6}}, EncodeBasicSensorData(BasicSensorData{})});
  const auto packets = DecodeAll(Direction::kFeedback, packet, nullptr);
  ASSERT_EQ(packets.size(), 1u);
  EXPECT_EQ(packets[0].unknown_subpayloads, 1);
  EXPECT_TRUE(packets[0].basic);
}

TEST(KobukiCodec, RejectsSubPayloadOverrunningThePacket) {
  // Checksum valid, but the sub-payload claims 9 data bytes in a 5-byte payload.
  Bytes packet = {0xAA, 0x55, 0x05, 0x04, 0x09, 0x00, 0x00, 0x00};
  packet.push_back(Checksum(packet.data() + 2, 6));
  DecoderStats stats;
  EXPECT_TRUE(DecodeAll(Direction::kFeedback, packet, &stats).empty());
  EXPECT_EQ(stats.malformed, 1u);
}

TEST(KobukiCodec, BaseControlRadiusConventions) {
  constexpr double kBase = 0.230;
  // Straight: radius 0, speed = v.
  EXPECT_EQ(BaseControlFromVelocity(0.3, 0.0, kBase).radius_mm, 0);
  EXPECT_EQ(BaseControlFromVelocity(0.3, 0.0, kBase).speed_mm_s, 300);
  // On the spot: radius 1, speed = b * omega / 2 = 115 mm/s for 1 rad/s.
  EXPECT_EQ(BaseControlFromVelocity(0.0, 1.0, kBase).radius_mm, 1);
  EXPECT_EQ(BaseControlFromVelocity(0.0, 1.0, kBase).speed_mm_s, 115);
  EXPECT_EQ(BaseControlFromVelocity(0.0, -1.0, kBase).speed_mm_s, -115);
  // Arc left: R = v / omega = 400 mm, outer (right) wheel (400 + 115) * 0.5 = 257.5 -> 258 mm/s.
  EXPECT_EQ(BaseControlFromVelocity(0.2, 0.5, kBase).radius_mm, 400);
  EXPECT_EQ(BaseControlFromVelocity(0.2, 0.5, kBase).speed_mm_s, 258);
  // Arc right: R = -400 mm, outer (left) wheel (-400 - 115) * -0.5 = 257.5 -> 258 mm/s.
  EXPECT_EQ(BaseControlFromVelocity(0.2, -0.5, kBase).radius_mm, -400);
  EXPECT_EQ(BaseControlFromVelocity(0.2, -0.5, kBase).speed_mm_s, 258);
  // Reversing on an arc: the outer wheel's speed is negative.
  EXPECT_EQ(BaseControlFromVelocity(-0.2, 0.5, kBase).speed_mm_s, -258);
  // A radius beyond 16 bits (500 m) is straight; speeds saturate; non-finite input stops.
  EXPECT_EQ(BaseControlFromVelocity(0.5, 1e-3, kBase).radius_mm, 0);
  EXPECT_EQ(BaseControlFromVelocity(0.5, 1e-3, kBase).speed_mm_s, 500);
  EXPECT_EQ(BaseControlFromVelocity(100.0, 0.0, kBase).speed_mm_s, 32767);
  EXPECT_EQ(BaseControlFromVelocity(NAN, 1.0, kBase).speed_mm_s, 0);
}

TEST(KobukiCodec, WheelSpeedsRoundTripWithinQuantisation) {
  constexpr double kBase = 0.230;
  constexpr double kHalf = kBase / 2;
  for (int iv = -14; iv <= 14; ++iv) {
    for (int iw = -30; iw <= 30; ++iw) {
      const double v = 0.05 * iv, w = 0.1 * iw;
      const BaseControl c = BaseControlFromVelocity(v, w, kBase);
      const WheelSpeeds s = WheelSpeedsFromBaseControl(c, kBase);
      // Speed and radius are rounded to 1 mm(/s): |dS| <= 0.5 mm/s, |dR| <= 0.5 mm. Propagated
      // through the outer wheel (R +- b/2) w and the inner wheel S (R -+ b/2) / (R +- b/2), whose
      // ratio is <= 1 in magnitude, each wheel is off by at most 0.5 mm/s + 1.5 mm * |w| (also
      // covers the on-the-spot case, where |R| < 1.5 mm is dropped). A radius beyond 32.767 m is
      // sent straight, dropping b/2 * |w|.
      const bool beyond_16_bits = std::abs(w) > 1e-9 && std::abs(v / w) > 32.767;
      const double bound = beyond_16_bits ? 0.5e-3 + kHalf * std::abs(w) + 1e-12
                                          : 0.5e-3 + 1.5e-3 * std::abs(w) + 1e-12;
      EXPECT_NEAR(s.left_m_s, v - w * kHalf, bound) << "v " << v << " w " << w;
      EXPECT_NEAR(s.right_m_s, v + w * kHalf, bound) << "v " << v << " w " << w;
    }
  }
}

}  // namespace
}  // namespace testbed::drivers::kobuki
