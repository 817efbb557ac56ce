#include "slam/pose2.hpp"

#include <gtest/gtest.h>

namespace testbed::slam {
namespace {

TEST(Pose2, NormalizeAngleWrapsToHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(NormalizeAngle(0.0), 0.0);
  EXPECT_NEAR(NormalizeAngle(3.0 * M_PI), -M_PI, 1e-12);
  EXPECT_NEAR(NormalizeAngle(-M_PI / 2 - 4 * M_PI), -M_PI / 2, 1e-12);
}

TEST(Pose2, ComposeAndBetweenAreInverse) {
  const Pose2 a{1.0, 2.0, 0.5}, b{-0.3, 0.7, -1.2};
  const Pose2 ab = Compose(a, b);
  const Pose2 back = Between(a, ab);
  EXPECT_NEAR(back.x, b.x, 1e-12);
  EXPECT_NEAR(back.y, b.y, 1e-12);
  EXPECT_NEAR(back.theta, b.theta, 1e-12);
}

TEST(Pose2, ComposeByHand) {
  // Frame a at (1, 0) turned 90 degrees: a point 1 m ahead of a is at (1, 1).
  const Pose2 p = Compose({1.0, 0.0, M_PI / 2}, {1.0, 0.0, 0.0});
  EXPECT_NEAR(p.x, 1.0, 1e-12);
  EXPECT_NEAR(p.y, 1.0, 1e-12);
  EXPECT_NEAR(p.theta, M_PI / 2, 1e-12);
}

}  // namespace
}  // namespace testbed::slam
