// The Kobuki driver against the emulator over a real pseudo-terminal (hardware in the loop): the
// driver is the one a robot uses; only the far end of the serial line is emulated.
#include "drivers/kobuki/kobuki_base.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "drivers/common/device_clock.hpp"
#include "drivers/kobuki/kinematic_world.hpp"
#include "drivers/kobuki/kobuki_emulator.hpp"

namespace testbed::drivers {
namespace {

constexpr double kWheelRadius = 0.035;  // m, Kobuki
constexpr double kWheelBase = 0.230;    // m, Kobuki
constexpr double kTicksPerRev = 2578.33;
constexpr double kTicksPerRad = kTicksPerRev / (2 * M_PI);

struct Rig {
  explicit Rig(KobukiEmulatorOptions emulator_options = {}, double start_angle = 0.0)
      : world(KinematicWorldOptions{kWheelRadius, kWheelBase, kTicksPerRev, start_angle}) {
    std::string error;
    emulator = KobukiEmulator::Create(emulator_options, &world, &error);
    EXPECT_TRUE(emulator) << error;
    if (emulator) emulator->Start();
  }
  std::unique_ptr<KobukiBase> Connect(KobukiOptions options = {}) {
    options.port = emulator->slave_path();
    std::string error;
    auto base = MakeKobukiBase(options, &clock, &error);
    EXPECT_TRUE(base) << error;
    return base;
  }
  KinematicWorld world;
  SteadyClock clock;
  std::unique_ptr<KobukiEmulator> emulator;
};

// Waits (bounded) for `done`, polling; the bound only guards against a hang.
template <typename Pred>
bool WaitFor(Pred done, int max_ms = 5000) {
  for (int i = 0; i < max_ms / 5; ++i) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return done();
}

TEST(KobukiBase, CommandedVelocityComesBackAsTicksAndGyro) {
  // Start 1 cm of wheel travel before the 16-bit counter wraps, so the run crosses the wrap.
  KobukiEmulatorOptions exact;
  exact.skip_late_ticks = false;  // a busy machine delays packets but never skips a period
  Rig rig(exact, (65536 - 0.01 / kWheelRadius * kTicksPerRad) / kTicksPerRad);
  const std::int64_t t_open = rig.clock.NowNs();
  auto base = rig.Connect();
  ASSERT_TRUE(base);
  auto gyro = base->MakeGyro();

  const double v = 0.2, w = 0.5;
  base->SetVelocity({v, w});
  // The speeds the firmware runs: the command as quantised on the wire (codec tested separately).
  const auto wheels = kobuki::WheelSpeedsFromBaseControl(
      kobuki::BaseControlFromVelocity(v, w, kWheelBase), kWheelBase);

  std::vector<hal::WheelEncoderSample> enc;
  std::vector<hal::GyroSample> gyr;
  int moving = 0;
  ASSERT_TRUE(WaitFor([&] {
    EXPECT_EQ(base->ReadEncoders(INT64_MAX, &enc), hal::ReadStatus::kOk);
    EXPECT_EQ(gyro->Read(INT64_MAX, &gyr), hal::ReadStatus::kOk);
    moving = 0;
    for (std::size_t i = 1; i < enc.size(); ++i) moving += enc[i].left_ticks != enc[0].left_ticks;
    return moving >= 15;
  })) << "only "
      << moving << " moving samples";
  const std::int64_t t_read = rig.clock.NowNs();
  ASSERT_EQ(enc.size(), gyr.size());

  // Stamps: strictly increasing, within the robot-clock window of the test (a mapped stamp is never
  // later than its arrival, and never earlier than the first arrival, which followed t_open).
  for (std::size_t i = 0; i < enc.size(); ++i) {
    EXPECT_GE(enc[i].stamp_ns, t_open);
    EXPECT_LE(enc[i].stamp_ns, t_read);
    EXPECT_EQ(enc[i].stamp_ns, gyr[i].stamp_ns);
    if (i > 0) {
      EXPECT_GT(enc[i].stamp_ns, enc[i - 1].stamp_ns);
    }
  }

  // Ten full periods after the first moving one: the wheels turned wheel_speed / r * 0.2 s. Ticks
  // are floor(angle * ticks_per_rad), so a difference is within 1 tick of the exact travel.
  std::size_t first = 1;
  while (enc[first].left_ticks == enc[0].left_ticks) ++first;
  const std::size_t a = first + 1, b = first + 11;
  ASSERT_LT(b, enc.size());
  const double span_s = 10 * 0.020;
  const auto delta = [](std::uint16_t from, std::uint16_t to) {
    return static_cast<std::int16_t>(static_cast<std::uint16_t>(to - from));  // across the wrap
  };
  EXPECT_NEAR(delta(enc[a].left_ticks, enc[b].left_ticks),
              wheels.left_m_s / kWheelRadius * span_s * kTicksPerRad, 1.0);
  EXPECT_NEAR(delta(enc[a].right_ticks, enc[b].right_ticks),
              wheels.right_m_s / kWheelRadius * span_s * kTicksPerRad, 1.0);
  EXPECT_GT(enc[b].right_ticks, 0);  // sanity: the right counter did wrap past 65535
  EXPECT_LT(enc[b].right_ticks, enc[0].right_ticks);

  // Gyro: rate and heading travel, each quantised to 0.01 degree(/s) on the wire (+-0.005 each
  // end).
  const double rate = (wheels.right_m_s - wheels.left_m_s) / kWheelBase;
  const double centideg = M_PI / 18000.0;
  EXPECT_NEAR(gyr[b].yaw_rate, rate, 0.5 * centideg + 1e-12);
  EXPECT_NEAR(gyr[b].yaw_angle - gyr[a].yaw_angle, rate * span_s, centideg + 1e-12);
  EXPECT_TRUE(gyr[b].has_angle);

  const KobukiStats stats = base->Stats();
  EXPECT_EQ(stats.bad_checksums, 0u);
  EXPECT_EQ(stats.discarded_bytes, 0u);
  EXPECT_GE(stats.commands_sent, 1u);
  EXPECT_GE(rig.world.commands(), 1);
}

TEST(KobukiBase, SendsNothingUntilToldAndStopsTheBaseOnClose) {
  Rig rig;
  {
    auto base = rig.Connect();
    ASSERT_TRUE(base);
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    EXPECT_EQ(rig.world.commands(), 0);  // another controller may be driving the base
    base->SetVelocity({0.1, 0.0});
    ASSERT_TRUE(WaitFor([&] { return rig.world.commands() >= 1; }));
  }
  // The destructor sends a stop; the emulator reads it on its next tick.
  ASSERT_TRUE(WaitFor([&] { return rig.emulator->stats().commands >= 2; }));
}

TEST(KobukiBase, SurvivesCorruptedAndGarbledStream) {
  KobukiEmulatorOptions options;
  options.corrupt_every_n = 4;  // every 4th packet has a flipped bit
  options.garbage_every_n = 3;  // every 3rd packet follows 5 garbage bytes (no 0xAA among them)
  Rig rig(options);
  auto base = rig.Connect();
  ASSERT_TRUE(base);
  ASSERT_TRUE(WaitFor([&] { return base->Stats().packets + base->Stats().bad_checksums >= 60; }));
  rig.emulator->SetPaused(true);  // synchronous: nothing is being written any more
  KobukiStats got = base->Stats();
  for (;;) {  // let the driver drain the terminal
    std::this_thread::sleep_for(std::chrono::milliseconds(60));
    const KobukiStats now = base->Stats();
    if (now.packets == got.packets && now.bad_checksums == got.bad_checksums) break;
    got = now;
  }
  // What the driver received is a contiguous run of n whole packets (the first ones were flushed
  // when the port opened). In any such run every 4th is corrupted and every 3rd has garbage in
  // front, so the counts are n/4 and n/3 up to one either way.
  const double n = static_cast<double>(got.packets + got.bad_checksums);
  EXPECT_NEAR(static_cast<double>(got.bad_checksums), n / 4, 1.0);
  // Discarded: the garbage bytes, plus each corrupted 30-byte packet skipped byte by byte (its
  // payload holds no 0xAA 0x55: the base is at rest, and the timestamp's low byte is never 0xAA in
  // steps of 20 ms, its high byte not within the first 43 s).
  const std::uint64_t garbage = got.discarded_bytes - 30 * got.bad_checksums;
  EXPECT_EQ(garbage % 5, 0u) << got.discarded_bytes;
  EXPECT_NEAR(static_cast<double>(garbage / 5), n / 3, 1.0);
  EXPECT_EQ(got.malformed, 0u);
  std::vector<hal::WheelEncoderSample> enc;
  EXPECT_EQ(base->ReadEncoders(INT64_MAX, &enc), hal::ReadStatus::kOk);
  EXPECT_EQ(enc.size(), got.packets);  // every accepted packet, and only those, became a sample
  const KobukiEmulatorStats sent = rig.emulator->stats();
  EXPECT_LE(got.packets + got.bad_checksums, sent.packets_sent);
}

TEST(KobukiBase, UnpluggedCableIsAnErrorNotAHang) {
  Rig rig;
  auto base = rig.Connect();
  ASSERT_TRUE(base);
  auto gyro = base->MakeGyro();
  rig.emulator->Unplug();
  std::vector<hal::WheelEncoderSample> enc;
  ASSERT_TRUE(
      WaitFor([&] { return base->ReadEncoders(INT64_MAX, &enc) == hal::ReadStatus::kError; }));
  std::vector<hal::GyroSample> gyr;
  EXPECT_EQ(gyro->Read(INT64_MAX, &gyr), hal::ReadStatus::kError);
  EXPECT_NE(base->LastError().find(rig.emulator->slave_path()), std::string::npos)
      << base->LastError();
  base->SetVelocity({0.1, 0.0});  // harmless after the failure
}

TEST(KobukiBase, SilentBaseTimesOut) {
  Rig rig;
  KobukiOptions options;
  options.data_timeout_ms = 200;
  auto base = rig.Connect(options);
  ASSERT_TRUE(base);
  rig.emulator->SetPaused(true);
  std::vector<hal::WheelEncoderSample> enc;
  ASSERT_TRUE(
      WaitFor([&] { return base->ReadEncoders(INT64_MAX, &enc) == hal::ReadStatus::kError; }));
  EXPECT_NE(base->LastError().find("no encoder data"), std::string::npos) << base->LastError();
}

TEST(KobukiBase, PacketsWithoutSensorDataDoNotKeepTheLinkAlive) {
  // Valid checksums, only an unknown sub-payload: not "alive" (it was, for 9 s and exit 0).
  KobukiEmulatorOptions emulator;
  emulator.sensor_data = false;
  Rig rig(emulator);
  KobukiOptions options;
  options.port = rig.emulator->slave_path();
  options.connect_timeout_ms = 300;
  std::string error;
  auto base = MakeKobukiBase(options, &rig.clock, &error);
  EXPECT_FALSE(base);
  EXPECT_NE(error.find("no valid Kobuki packet with sensor data"), std::string::npos) << error;
  EXPECT_EQ(error.find(" 0 packets without sensor data"), std::string::npos) << error;
}

TEST(KobukiBase, AnEncoderJumpBeyondTheTopSpeedIsDropped) {
  // Packet 30 claims +30000 ticks in 20 ms (2.56 m): dropped and counted, the others kept.
  KobukiEmulatorOptions emulator;
  emulator.encoder_jump_at = 30;
  Rig rig(emulator);
  auto base = rig.Connect();
  ASSERT_TRUE(base);
  ASSERT_TRUE(WaitFor([&] { return base->Stats().packets >= 45; }));
  EXPECT_EQ(base->Stats().rejected_jumps, 1u);
  std::vector<hal::WheelEncoderSample> enc;
  EXPECT_EQ(base->ReadEncoders(INT64_MAX, &enc), hal::ReadStatus::kOk);
  for (std::size_t i = 1; i < enc.size(); ++i)
    EXPECT_EQ(enc[i].left_ticks, enc[0].left_ticks);  // the base stands still
}

TEST(KobukiBase, OpenErrorsSayWhatIsWrong) {
  std::string error;
  KobukiOptions options;
  options.port = "/nonexistent/kobuki";
  EXPECT_FALSE(MakeKobukiBase(options, &error));
  EXPECT_NE(error.find("cannot open serial port /nonexistent/kobuki"), std::string::npos) << error;
  options.port = "/dev/null";
  EXPECT_FALSE(MakeKobukiBase(options, &error));
  EXPECT_NE(error.find("not a serial port"), std::string::npos) << error;
  // A terminal on which nothing speaks the protocol.
  KobukiEmulatorOptions quiet;
  Rig rig(quiet);
  rig.emulator->SetPaused(true);
  options.port = rig.emulator->slave_path();
  options.connect_timeout_ms = 200;
  EXPECT_FALSE(MakeKobukiBase(options, &error));
  EXPECT_NE(error.find("no valid Kobuki packet with sensor data"), std::string::npos) << error;
}

}  // namespace
}  // namespace testbed::drivers
