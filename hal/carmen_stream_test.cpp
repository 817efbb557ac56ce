// The CARMEN log read one message at a time: the same scans and odometry as the whole-log reader
// where ODOM messages are in stamp order, each scan handed out once its odometry bracket is known
// (not at the end of the log), and a bounded number of warnings however many lines are bad.
#include "hal/carmen_stream.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "hal/carmen_log.hpp"

namespace testbed::hal {
namespace {

std::string Flaser(double x, const std::string& stamp) {
  return "FLASER 3 1 2 3 " + std::to_string(x) + " 0 0 " + std::to_string(x) + " 0 0 " + stamp +
         " host 0\n";
}
std::string Odom(double x, const std::string& stamp) {
  return "ODOM " + std::to_string(x) + " 0 0 0 0 0 " + stamp + " host 0\n";
}

// A robot driving at 1 m/s: ODOM at 40 Hz (x = t), scans at 10 Hz whose triple lags by 0.1 s, and
// one scan stamped 0.25 s before the one before it (the intel log steps back like this).
std::string DrivingLog() {
  std::string text;
  for (int k = 0; k <= 200; ++k) {
    const double t = 10.0 + 0.025 * k;
    text += Odom(t, std::to_string(t));
    if (k % 4 == 2) {
      const double ts = k == 102 ? t - 0.25 : t + 0.01;
      text += Flaser(ts - 0.1, std::to_string(ts));
    }
  }
  return text;
}

TEST(CarmenStream, GivesTheWholeLogReadersScansAndOdometry) {
  const std::string text = DrivingLog();
  std::istringstream whole(text);
  const CarmenLog log = ParseCarmenLog(whole, "t.log");
  ASSERT_EQ(log.scans.size(), 50u);
  std::istringstream in(text);
  CarmenStream stream(&in, "t.log");
  CarmenScan s;
  for (std::size_t i = 0; i < log.scans.size(); ++i) {
    ASSERT_EQ(stream.Next(&s), ReadStatus::kOk) << i;
    EXPECT_EQ(s.scan.stamp_ns, log.scans[i].stamp_ns);
    EXPECT_EQ(s.scan.ranges, log.scans[i].ranges);
    EXPECT_EQ(s.odometry.pose.x, log.scan_odometry[i].pose.x) << i;  // bit for bit
    EXPECT_EQ(s.pose.x, log.scan_poses[i].x);
    // Interpolated, not the lagging triple: x = the scan's stamp (to the decimals printed).
    EXPECT_NEAR(s.odometry.pose.x, s.scan.stamp_ns * 1e-9, 1e-5) << i;
  }
  EXPECT_EQ(stream.Next(&s), ReadStatus::kEndOfStream);
  EXPECT_EQ(stream.lines(), log.lines);
}

// A scan leaves the stream as soon as its bracket is known (what a pipe or a FIFO needs): after the
// next ODOM message when ODOM messages come, after a laser message more than the gap (0.5 s) later
// when none come; the rest at the end of the log. lines() tells how far the stream had read.
TEST(CarmenStream, HandsAScanOutOnceItsOdometryBracketIsKnown) {
  std::istringstream in(Odom(1.0, "1.0") + Flaser(0.5, "1.2") + Odom(2.0, "1.4") +
                        Flaser(7.0, "2.0") + Flaser(8.0, "2.4") + Flaser(9.0, "2.6") +
                        Flaser(9.5, "3.0"));
  CarmenStream stream(&in, "t.log");
  CarmenScan s;
  ASSERT_EQ(stream.Next(&s), ReadStatus::kOk);
  EXPECT_EQ(stream.lines(), 3u);               // the ODOM at 1.4 s brackets it
  EXPECT_NEAR(s.odometry.pose.x, 1.5, 1e-12);  // between 1.0 at 1.0 s and 2.0 at 1.4 s
  ASSERT_EQ(stream.Next(&s), ReadStatus::kOk);
  EXPECT_EQ(s.scan.stamp_ns, 2000000000LL);
  EXPECT_EQ(stream.lines(), 6u);      // 2.6 s is more than 0.5 s after it
  EXPECT_EQ(s.odometry.pose.x, 7.0);  // no ODOM after 1.4 s: no bracket, the laser's triple
  ASSERT_EQ(stream.Next(&s), ReadStatus::kOk);
  EXPECT_EQ(stream.lines(), 7u);
  ASSERT_EQ(stream.Next(&s), ReadStatus::kOk);
  ASSERT_EQ(stream.Next(&s), ReadStatus::kOk);
  EXPECT_EQ(s.scan.stamp_ns, 3000000000LL);
  EXPECT_EQ(stream.Next(&s), ReadStatus::kEndOfStream);
}

TEST(CarmenStream, KeepsTheFirstWarningsAndCountsThemAll) {
  std::string text;
  for (int i = 0; i < 250; ++i) text += "ODOM x\n";
  text += Flaser(1.0, "1.0");
  std::istringstream in(text);
  CarmenStream stream(&in, "t.log");
  CarmenScan s;
  ASSERT_EQ(stream.Next(&s), ReadStatus::kOk);
  EXPECT_EQ(stream.malformed_lines(), 250u);
  ASSERT_EQ(stream.warnings().size(), CarmenStream::kMaxKeptWarnings);
  EXPECT_EQ(stream.warnings()[99].rfind("t.log:100: ", 0), 0u) << stream.warnings()[99];
  std::istringstream again(text);
  const CarmenLog log = ParseCarmenLog(again, "t.log");
  EXPECT_EQ(log.malformed_lines, 250u);
  EXPECT_EQ(log.warnings.size(), CarmenStream::kMaxKeptWarnings);
}

}  // namespace
}  // namespace testbed::hal
