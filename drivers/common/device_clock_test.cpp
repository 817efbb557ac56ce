#include "drivers/common/device_clock.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>

namespace testbed::drivers {
namespace {

TEST(CounterUnwrapper, SixteenBitMillisecondsAcrossTheWrap) {
  CounterUnwrapper u(16);
  EXPECT_EQ(u.Unwrap(65530), 65530);
  EXPECT_EQ(u.Unwrap(65535), 65535);
  EXPECT_EQ(u.Unwrap(4), 65540);
  EXPECT_EQ(u.Unwrap(10), 65546);
  // Several wraps, 20 ms apart as the Kobuki streams: always exactly 20 more.
  std::int64_t last = u.Unwrap(30);
  for (int i = 1; i <= 10000; ++i) {
    const std::int64_t next = u.Unwrap(static_cast<std::uint64_t>((30 + 20 * i) % 65536));
    ASSERT_EQ(next - last, 20);
    last = next;
  }
}

// Simulated transport: robot time t, device time d(t) = t * (1 + rate_error), arrival = t + offset
// + latency. Every 10th sample has the minimum latency; the others a seeded random one above it.
void CheckMapping(double rate_error) {
  constexpr std::int64_t kOffset = 123456789;
  constexpr std::int64_t kMinLatency = 300000;  // 0.3 ms
  constexpr std::int64_t kPeriod = 20000000;    // 20 ms
  constexpr double kMaxDrift = 2e-4;
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<std::int64_t> extra(0, 5000000);  // up to 5 ms more
  DeviceClockMapper mapper(kMaxDrift);
  std::int64_t last_stamp = INT64_MIN;
  std::int64_t last_min_device = 0;
  for (int k = 0; k < 20000; ++k) {  // 400 s
    const std::int64_t t = k * kPeriod;
    const std::int64_t d = static_cast<std::int64_t>(static_cast<double>(t) * (1.0 + rate_error));
    const bool min_sample = k % 10 == 0;
    const std::int64_t arrival = t + kOffset + kMinLatency + (min_sample ? 0 : extra(rng));
    const std::int64_t stamp = mapper.Map(d, arrival);
    if (min_sample) last_min_device = d;
    ASSERT_GT(stamp, last_stamp);
    last_stamp = stamp;
    // The ideal stamp is the sample's robot time plus the (unobservable) minimum latency. The
    // mapped offset is never below the true one (every candidate includes a latency >= the minimum,
    // and a relaxation by max_drift outpaces a clock error below it), and exceeds it by at most
    // what the relaxation added since the last minimum-latency sample, on top of the rate error
    // over that span.
    const std::int64_t ideal = t + kOffset + kMinLatency;
    const double since = static_cast<double>(d - last_min_device);
    const double slack = (kMaxDrift + std::abs(rate_error)) * since + 2.0;  // + integer rounding
    EXPECT_GE(stamp - ideal, -2) << "k " << k;
    EXPECT_LE(stamp - ideal, slack) << "k " << k;
  }
  EXPECT_EQ(mapper.restarts(), 0);
}

TEST(DeviceClockMapper, MatchingClocksFollowTheLeastDelayedSample) { CheckMapping(0.0); }
TEST(DeviceClockMapper, FollowsASlowDeviceClock) { CheckMapping(-1e-4); }
TEST(DeviceClockMapper, FollowsAFastDeviceClock) { CheckMapping(1e-4); }

TEST(DeviceClockMapper, RestartsWhenTheDeviceClockGoesBack) {
  DeviceClockMapper mapper;
  const std::int64_t a = mapper.Map(5000000000, 9000000000);
  const std::int64_t b = mapper.Map(5020000000, 9020000000);
  EXPECT_EQ(b - a, 20000000);
  const std::int64_t c = mapper.Map(1000000, 9040000000);  // device rebooted
  EXPECT_EQ(mapper.restarts(), 1);
  EXPECT_EQ(c, 9040000000);
  EXPECT_GT(c, b);
}

}  // namespace
}  // namespace testbed::drivers
