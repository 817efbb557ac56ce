#include "hal/trajectory_io.hpp"

#include <gtest/gtest.h>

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
