#include "hal/carmen_log.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "hal/text_number.hpp"

namespace testbed::hal {
namespace {

CarmenLog Parse(const std::string& text) {
  std::istringstream in(text);
  return ParseCarmenLog(in, "t.log");
}

// FLASER with n beams: ranges, laser pose, odom pose, timestamp hostname logger_timestamp.
std::string Flaser(const std::vector<std::string>& ranges, const std::string& tail) {
  std::string line = "FLASER " + std::to_string(ranges.size());
  for (const auto& r : ranges) line += " " + r;
  return line + " " + tail + "\n";
}

TEST(CarmenLog, ParsesFlaserGeometryRangesPosesAndStamp) {
  const CarmenLog log = Parse("# comment\n\nPARAM robot_use_laser on nohost 0\n" +
                              Flaser({"1.5", "0", "80", "81.83", "79.99", "2.25"},
                                     "1 2 0.5 3 4 -0.25 1134864629.895182 host 0.086295"));
  ASSERT_EQ(log.scans.size(), 1u);
  EXPECT_TRUE(log.warnings.empty());
  EXPECT_EQ(log.skipped_messages, 1u);
  EXPECT_EQ(log.lines, 4u);
  const slam::LaserScan& s = log.scans[0];
  EXPECT_EQ(s.stamp_ns, 1134864629895182000LL);
  EXPECT_DOUBLE_EQ(s.angle_min, -M_PI / 2);
  EXPECT_DOUBLE_EQ(s.angle_increment, M_PI / 6);  // even n: pi / n
  EXPECT_DOUBLE_EQ(s.range_max, 80.0);
  ASSERT_EQ(s.ranges.size(), 6u);
  EXPECT_FLOAT_EQ(s.ranges[0], 1.5f);
  EXPECT_TRUE(std::isinf(s.ranges[1]) && s.ranges[1] > 0);  // 0 -> no return
  EXPECT_TRUE(std::isinf(s.ranges[2]) && s.ranges[2] > 0);  // at max -> no return
  EXPECT_TRUE(std::isinf(s.ranges[3]) && s.ranges[3] > 0);  // above max
  EXPECT_FLOAT_EQ(s.ranges[4], 79.99f);
  EXPECT_EQ(log.scan_poses[0].x, 1.0);
  EXPECT_EQ(log.scan_poses[0].theta, 0.5);
  EXPECT_EQ(log.scan_odometry[0].pose.x, 3.0);
  EXPECT_EQ(log.scan_odometry[0].pose.theta, -0.25);
  EXPECT_EQ(log.scan_odometry[0].stamp_ns, s.stamp_ns);
}

// ODOM x y theta tv rv accel timestamp hostname logger_timestamp.
std::string Odom(const std::string& pose, const std::string& stamp) {
  return "ODOM " + pose + " 0 0 0 " + stamp + " host 0\n";
}

// The scan at t = 10.25 lies between ODOM messages at 10.0 and 10.5: its odometry is theirs
// interpolated (x 1 -> 2, theta 0 -> 0.5), not the laser message's stale triple; a scan that no two
// ODOM messages bracket keeps its triple, and so does every scan with interpolation off.
TEST(CarmenLog, InterpolatesOdomMessagesToTheScanStamp) {
  const std::string text =
      Odom("1 0 0", "10.0") + Flaser({"1.5", "2"}, "0 0 0 7 7 7 10.25 host 0") +
      Odom("2 0 0.5", "10.5") + Flaser({"1.5", "2"}, "0 0 0 8 8 8 11.0 host 0");
  const CarmenLog log = Parse(text);
  ASSERT_EQ(log.scan_odometry.size(), 2u);
  EXPECT_NEAR(log.scan_odometry[0].pose.x, 1.5, 1e-9);
  EXPECT_NEAR(log.scan_odometry[0].pose.y, 0.0, 1e-9);
  EXPECT_NEAR(log.scan_odometry[0].pose.theta, 0.25, 1e-9);
  EXPECT_EQ(log.scan_odometry[1].pose.x, 8.0);  // after the last ODOM: the triple
  std::istringstream in(text);
  CarmenReadOptions off;
  off.odom_interpolation_max_gap_s = 0.0;
  EXPECT_EQ(ParseCarmenLog(in, "t.log", off).scan_odometry[0].pose.x, 7.0);
}

TEST(CarmenLog, OddBeamCountIncludesBothEnds) {
  EXPECT_DOUBLE_EQ(FlaserAngleIncrement(361), M_PI / 360);
  EXPECT_DOUBLE_EQ(FlaserAngleIncrement(181), M_PI / 180);
  EXPECT_DOUBLE_EQ(FlaserAngleIncrement(180), M_PI / 180);
}

TEST(CarmenLog, ParsesRobotLaserAndOdom) {
  // 3 beams from -0.5 rad every 0.5 rad, max range 4 m; 2 remissions; laser 0.1 m ahead of the
  // robot.
  const CarmenLog log = Parse(
      "ROBOTLASER1 0 -0.5 1.0 0.5 4.0 0.01 0 3 1.0 4.0 0 2 7 7 1.1 2 0 1 2 0 0.1 0.2 0 0 0 5.5 h "
      "5.5\n"
      "ODOM 1 2 0.3 0.1 0.2 0 7.25 h 7.25\n");
  ASSERT_TRUE(log.warnings.empty()) << log.warnings[0];
  ASSERT_EQ(log.scans.size(), 1u);
  const slam::LaserScan& s = log.scans[0];
  EXPECT_DOUBLE_EQ(s.angle_min, -0.5);
  EXPECT_DOUBLE_EQ(s.angle_increment, 0.5);
  EXPECT_DOUBLE_EQ(s.range_max, 4.0);
  EXPECT_FLOAT_EQ(s.ranges[0], 1.0f);
  EXPECT_TRUE(std::isinf(s.ranges[1]));  // at its own max range
  EXPECT_TRUE(std::isinf(s.ranges[2]));  // 0
  EXPECT_NEAR(s.sensor_pose.x, 0.1, 1e-12);
  EXPECT_NEAR(s.sensor_pose.y, 0.0, 1e-12);
  EXPECT_EQ(log.scan_odometry[0].pose.x, 1.0);
  EXPECT_EQ(s.stamp_ns, 5500000000LL);
  ASSERT_EQ(log.odometry.size(), 1u);
  EXPECT_EQ(log.odometry[0].stamp_ns, 7250000000LL);
  EXPECT_EQ(log.odometry[0].pose.theta, 0.3);
}

TEST(CarmenLog, MalformedLinesAreWarningsWithLineNumbersNotFatal) {
  const std::string good = Flaser({"1", "2"}, "0 0 0 0 0 0 1.0 h 1.0");
  const CarmenLog log = Parse(good +                                           // line 1
                              "FLASER 4 1 2 3\n" +                             // 2: too short
                              Flaser({"1", "x"}, "0 0 0 0 0 0 2.0 h 2.0") +    // 3: bad range
                              Flaser({"1", "-1"}, "0 0 0 0 0 0 2.0 h 2.0") +   // 4: negative
                              "FLASER abc\n" +                                 // 5: bad count
                              "ODOM 1 2\n" +                                   // 6: short ODOM
                              Flaser({"1", "2"}, "0 0 0 0 0 0 nan h 3.0") +    // 7: bad stamp
                              Flaser({"1", "2"}, "0 0 0 0 0 0 3 h 3 extra") +  // 8: too long
                              "SYNC whatever\n" + good);                       // 9, 10
  EXPECT_EQ(log.scans.size(), 2u);
  ASSERT_EQ(log.warnings.size(), 7u);
  const int expected_lines[] = {2, 3, 4, 5, 6, 7, 8};
  for (std::size_t i = 0; i < log.warnings.size(); ++i) {
    EXPECT_EQ(log.warnings[i].rfind("t.log:" + std::to_string(expected_lines[i]) + ": ", 0), 0u)
        << log.warnings[i];
  }
  EXPECT_NE(log.warnings[1].find("'x'"), std::string::npos) << log.warnings[1];
  EXPECT_EQ(log.skipped_messages, 1u);
}

TEST(CarmenLog, ALineLongerThanTheLimitIsSkippedNotHeld) {
  // 64 bytes allowed: the 100-beam line (about 230 bytes) is skipped with a warning, the short
  // messages around it (and one exactly at the limit, and a last line without newline) are read.
  CarmenReadOptions small;
  small.max_line_bytes = 64;
  std::vector<std::string> beams(100, "1");
  const std::string at_limit = "ODOM 1 2 3 0 0 0 1.5 h 1.5";  // padded to 64 bytes below
  std::istringstream in(Flaser({"1", "2"}, "0 0 0 0 0 0 1.0 h 1.0") +
                        Flaser(beams, "0 0 0 0 0 0 2.0 h 2.0") + at_limit +
                        std::string(64 - at_limit.size(), ' ') + "\n" +
                        "FLASER 2 1 2 0 0 0 0 0 0 3.0 h 3.0");
  const CarmenLog log = ParseCarmenLog(in, "t.log", small);
  EXPECT_EQ(log.lines, 4);
  EXPECT_EQ(log.scans.size(), 2u);
  ASSERT_EQ(log.warnings.size(), 1u);
  EXPECT_EQ(log.warnings[0], "t.log:2: line longer than 64 bytes: skipped");
  ASSERT_EQ(log.odometry.size(), 1u);  // the line exactly at the limit
}

TEST(CarmenLog, MissingFileIsAnError) {
  CarmenLog log;
  std::string error;
  EXPECT_FALSE(ReadCarmenLog("/nonexistent/x.log", &log, &error));
  EXPECT_NE(error.find("/nonexistent/x.log"), std::string::npos);
}

TEST(CarmenLog, WriterRoundTripsFlaserAndRobotLaser) {
  CarmenLog log =
      Parse(Flaser({"1.09", "0", "2.5", "81.83"}, "1.5 -2 0.25 1.25 -2.5 0.125 21.0199 h 21.0199"));
  ASSERT_EQ(log.scans.size(), 1u);
  slam::LaserScan cropped = log.scans[0];  // a cropped scan: not a FLASER any more
  cropped.angle_min = -0.5;
  cropped.angle_increment = 0.01;
  cropped.range_max = 4.0;
  cropped.ranges = {1.0f, std::numeric_limits<float>::infinity(), 3.999f};
  cropped.stamp_ns = 22000000001LL;
  log.scans.push_back(cropped);
  log.scan_odometry.push_back({cropped.stamp_ns, {0.5, 0.25, -1.0}});
  log.scan_poses.push_back({0.5, 0.25, -1.0});

  const std::string path = ::testing::TempDir() + "/carmen_roundtrip.log";
  std::string error;
  ASSERT_TRUE(WriteCarmenLog(path, log, &error)) << error;
  CarmenLog back;
  ASSERT_TRUE(ReadCarmenLog(path, &back, &error)) << error;
  ASSERT_TRUE(back.warnings.empty()) << back.warnings[0];
  ASSERT_EQ(back.scans.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const slam::LaserScan &a = log.scans[i], &b = back.scans[i];
    EXPECT_EQ(a.stamp_ns, b.stamp_ns);
    EXPECT_DOUBLE_EQ(a.angle_min, b.angle_min);
    EXPECT_DOUBLE_EQ(a.angle_increment, b.angle_increment);
    EXPECT_DOUBLE_EQ(a.range_max, b.range_max);
    ASSERT_EQ(a.ranges.size(), b.ranges.size());
    for (std::size_t k = 0; k < a.ranges.size(); ++k) EXPECT_EQ(a.ranges[k], b.ranges[k]) << k;
    EXPECT_EQ(log.scan_odometry[i].pose.x, back.scan_odometry[i].pose.x);
    EXPECT_EQ(log.scan_odometry[i].pose.theta, back.scan_odometry[i].pose.theta);
    EXPECT_EQ(log.scan_poses[i].y, back.scan_poses[i].y);
  }
  std::filesystem::remove(path);
}

TEST(CarmenLog, WriterRefusesNaN) {
  CarmenLog log = Parse(Flaser({"1", "2"}, "0 0 0 0 0 0 1 h 1"));
  log.scans[0].ranges[0] = std::numeric_limits<float>::quiet_NaN();
  std::string text, error;
  EXPECT_FALSE(FormatCarmenLog(log, &text, &error));
  EXPECT_NE(error.find("NaN"), std::string::npos);
}

TEST(TextNumber, SecondsToNanosecondsExactly) {
  std::int64_t ns = 0;
  ASSERT_TRUE(ParseSecondsToNs("21.0199", &ns));
  EXPECT_EQ(ns, 21019900000LL);
  ASSERT_TRUE(ParseSecondsToNs("1.13486e+09", &ns));
  EXPECT_EQ(ns, 1134860000000000000LL);
  ASSERT_TRUE(ParseSecondsToNs("0.0000000015", &ns));  // rounds the tenth decimal
  EXPECT_EQ(ns, 2);
  ASSERT_TRUE(ParseSecondsToNs("-1.5", &ns));
  EXPECT_EQ(ns, -1500000000LL);
  EXPECT_FALSE(ParseSecondsToNs("1.5x", &ns));
  EXPECT_FALSE(ParseSecondsToNs("", &ns));
  EXPECT_FALSE(ParseSecondsToNs("1e30", &ns));
  EXPECT_EQ(FormatNsAsSeconds(21019900000LL), "21.0199");
  EXPECT_EQ(FormatNsAsSeconds(3000000000LL), "3.0");
  EXPECT_EQ(FormatNsAsSeconds(-1500000000LL), "-1.5");
}

// Found with the CARMEN fuzz target (UBSan; fuzz/regressions/carmen/): ODOM stamps near -9.2e9 s
// and +9.2e9 s are further apart than int64 nanoseconds hold; the gap between them overflowed and
// came out negative, so the scan between them was "interpolated" far outside the two poses.
TEST(CarmenLog, OdomStampsFurtherApartThanInt64DoNotInterpolate) {
  const CarmenLog log = Parse(Odom("0 0 0", "-9000000000") + Odom("1 0 0", "9000000000") +
                              Flaser({"1", "1"}, "0 0 0 3 4 -0.25 1 host 0"));
  ASSERT_TRUE(log.warnings.empty()) << log.warnings[0];
  ASSERT_EQ(log.scan_odometry.size(), 1u);
  EXPECT_EQ(log.scan_odometry[0].pose.x, 3.0);  // the gap is beyond 0.5 s: the laser's triple
  EXPECT_EQ(log.scan_odometry[0].pose.theta, -0.25);
}

// Found with the CARMEN fuzz target (UBSan): "+-9199999999" passed as -9199999999 and then
// overflowed the exact seconds-to-nanoseconds conversion. A number has one sign.
TEST(TextNumber, OneSignOnly) {
  double d = 0.0;
  long long i = 0;
  std::int64_t ns = 0;
  EXPECT_FALSE(ParseFiniteDouble("+-1", &d));
  EXPECT_FALSE(ParseInt("+-1", &i));
  EXPECT_FALSE(ParseSecondsToNs("+-9199999999", &ns));
  EXPECT_FALSE(ParseFiniteDouble("+", &d));
  ASSERT_TRUE(ParseFiniteDouble("+1.5", &d));
  EXPECT_EQ(d, 1.5);
  ASSERT_TRUE(ParseInt("+7", &i));
  EXPECT_EQ(i, 7);
  const CarmenLog log = Parse(Flaser({"1", "1"}, "0 0 0 0 0 0 +-9199999999 host 0"));
  EXPECT_TRUE(log.scans.empty());
  EXPECT_EQ(log.warnings.size(), 1u);
}

}  // namespace
}  // namespace testbed::hal
