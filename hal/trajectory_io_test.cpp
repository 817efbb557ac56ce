#include "hal/trajectory_io.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "hal/atomic_file.hpp"

namespace testbed::hal {
namespace {

TEST(TrajectoryIo, RoundTripsExactlyAndReportsBadLines) {
  const std::vector<slam::StampedPose> poses = {{21019900000LL, {1.0 / 3.0, -2.5, 0.1}},
                                                {1134864629895182000LL, {1e-9, 7.0, -3.0}}};
  const std::string path = ::testing::TempDir() + "/trajectory_io_test.txt";
  std::string error;
  ASSERT_TRUE(WriteTrajectory(path, poses, &error)) << error;
  std::vector<slam::StampedPose> back;
  ASSERT_TRUE(ReadTrajectory(path, &back, &error)) << error;
  ASSERT_EQ(back.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(back[i].stamp_ns, poses[i].stamp_ns);
    EXPECT_EQ(back[i].pose.x, poses[i].pose.x);
    EXPECT_EQ(back[i].pose.y, poses[i].pose.y);
    EXPECT_EQ(back[i].pose.theta, poses[i].pose.theta);
  }
  ASSERT_TRUE(WriteFileAtomically(path, "# header\n1 2 3 4\n\n2 2 3\n", &error));
  EXPECT_FALSE(ReadTrajectory(path, &back, &error));
  EXPECT_NE(error.find(path + ":4: expected 't x y theta'"), std::string::npos) << error;
  EXPECT_FALSE(ReadTrajectory("/nonexistent/t.txt", &back, &error));
  EXPECT_NE(error.find("/nonexistent/t.txt"), std::string::npos);
}

}  // namespace
}  // namespace testbed::hal

TEST(TrajectoryIo, TumLinesCarryTheHeadingAsAQuaternionAboutZ) {
  // theta = pi/2: q = (w, z) = (cos(pi/4), sin(pi/4)) = (0.707106781, 0.707106781); theta = -pi:
  // (w, z) = (0, -1). Stamps exact, in seconds (FormatNsAsSeconds).
  const std::string text = testbed::hal::FormatTrajectoryTum(
      {{1'500'000'000, {1.25, -2.0, M_PI / 2}}, {2'000'000'001, {0.0, 0.0, -M_PI}}});
  EXPECT_EQ(text,
            "# timestamp tx ty tz qx qy qz qw\n"
            "1.5 1.250000000 -2.000000000 0 0 0 0.707106781 0.707106781\n"
            "2.000000001 0.000000000 0.000000000 0 0 0 -1.000000000 0.000000000\n");
}
