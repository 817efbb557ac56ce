// Encoder odometry against ground truth on the flat floor: with exact wheels and no tick noise the
// only odometry error left is the physics' own wheel slip, which at these gentle accelerations
// stays within the tick quantisation; mis-sized wheels and an encoder-slip fault show up as drift.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "sim/sim_devices.hpp"
#include "sim/simulation.hpp"
#include "sim/test_paths.hpp"
#include "sim/wheel_odometry.hpp"

namespace testbed::sim {
namespace {

// The unwrapped heading change and final pose of wheel-only dead reckoning from the origin.
struct Odometry {
  double x = 0.0, y = 0.0, theta = 0.0;
};

Odometry Integrate(const std::vector<hal::WheelEncoderSample>& samples, const RobotProfile& p) {
  const std::vector<slam::StampedPose> poses = IntegrateWheelOdometry(samples, p);
  Odometry o;
  o.x = poses.back().pose.x;
  o.y = poses.back().pose.y;
  for (std::size_t i = 1; i < poses.size(); ++i) {
    o.theta += slam::NormalizeAngle(poses[i].pose.theta - poses[i - 1].pose.theta);
  }
  return o;
}

struct DriveRun {
  std::vector<hal::WheelEncoderSample> samples;
  slam::Pose2 start, end;
  RobotProfile profile;
};

// Drives `linear`/`angular` for `seconds`, then commands zero and lets the base stop for 1 s.
DriveRun Drive(const SimRobotOptions& options, double linear, double angular, double seconds) {
  std::string error;
  auto robot = MakeSimRobot(options, &error);
  EXPECT_TRUE(robot) << error;
  DriveRun run;
  if (!robot) return run;
  run.profile = robot->geometry().profile;
  robot->AdvanceTo(100'000'000);  // settle on the casters
  robot->base().ReadEncoders(robot->clock().NowNs(), &run.samples);
  run.samples.erase(run.samples.begin(), run.samples.end() - 1);
  run.start = robot->TruePose();
  robot->base().SetVelocity({linear, angular});
  const std::int64_t t0 = robot->clock().NowNs();
  robot->AdvanceTo(t0 + static_cast<std::int64_t>(seconds * 1e9));
  robot->base().SetVelocity({0.0, 0.0});
  robot->AdvanceTo(robot->clock().NowNs() + 1'000'000'000);
  robot->base().ReadEncoders(robot->clock().NowNs(), &run.samples);
  run.end = robot->TruePose();
  EXPECT_EQ(robot->simulation().WarningCount(), 0);
  return run;
}

SimRobotOptions FlatFloor(const std::string& profile = "") {
  SimRobotOptions o;
  o.scene_file = SourcePath("scenes/empty.xml");
  if (!profile.empty()) o.profile_file = SourcePath(profile);
  o.camera.render = false;
  return o;
}

// Every shipped profile: the default robot and the Kobuki-like one.
class EncoderOdometry : public ::testing::TestWithParam<const char*> {};
INSTANTIATE_TEST_SUITE_P(Profiles, EncoderOdometry,
                         ::testing::Values("models/profiles/default.yaml",
                                           "models/profiles/kobuki.yaml"));

TEST_P(EncoderOdometry, StraightRunWithinTickQuantisation) {
  const DriveRun run = Drive(FlatFloor(GetParam()), 0.3, 0.0, 3.0);
  const Odometry odo = Integrate(run.samples, run.profile);
  const slam::Pose2 truth = slam::Between(run.start, run.end);
  const double m_per_tick = 2.0 * M_PI * run.profile.wheel_radius_m / run.profile.ticks_per_rev;
  // The counters floor a continuous count: each wheel's total is off by less than one tick, so the
  // travelled distance by less than one tick's travel and the heading by less than 2 ticks / L.
  // Lateral error: heading error (bounded by 2 ticks / L all along) times the distance.
  const double distance = std::hypot(truth.x, truth.y);
  ASSERT_GT(distance, 0.8);
  const double heading_bound = 2.0 * m_per_tick / run.profile.track_width_m;
  EXPECT_NEAR(odo.x, truth.x, m_per_tick);
  EXPECT_NEAR(odo.y, truth.y, m_per_tick + distance * heading_bound);
  EXPECT_NEAR(odo.theta, truth.theta, heading_bound);
  std::printf("straight: truth (%.6f, %.6f, %.3e) odometry (%.6f, %.6f, %.3e) tick %.3e m\n",
              truth.x, truth.y, truth.theta, odo.x, odo.y, odo.theta, m_per_tick);
}

TEST_P(EncoderOdometry, TurnInPlaceWithinTickQuantisation) {
  const DriveRun run = Drive(FlatFloor(GetParam()), 0.0, 0.8, 2.5);
  const Odometry odo = Integrate(run.samples, run.profile);
  // Unwrapped true rotation: the ramp-limited command integrates to about 2 rad (< pi: no wrap).
  const double truth_theta = slam::NormalizeAngle(run.end.theta - run.start.theta);
  const double m_per_tick = 2.0 * M_PI * run.profile.wheel_radius_m / run.profile.ticks_per_rev;
  ASSERT_GT(std::fabs(truth_theta), 1.5);
  EXPECT_NEAR(odo.theta, truth_theta, 2.0 * m_per_tick / run.profile.track_width_m);
  EXPECT_NEAR(std::hypot(run.end.x - run.start.x, run.end.y - run.start.y), 0.0, 1e-3);
  std::printf("turn: truth %.6f odometry %.6f (bound %.3e)\n", truth_theta, odo.theta,
              2.0 * m_per_tick / run.profile.track_width_m);
}

// A left wheel 1 % larger than the profile says: the controller and the odometry believe the base
// drives straight, the physics curves it right by d_theta = -(0.01 r phi_l) / L for the wheel
// rotation phi_l (known from the ticks), which the encoders don't see.
TEST(EncoderOdometrySystematic, MisSizedWheelCurvesTheTruePath) {
  SimRobotOptions o = FlatFloor();
  o.encoders.left_radius_scale = 1.01;
  const DriveRun run = Drive(o, 0.4, 0.0, 3.0);
  const Odometry odo = Integrate(run.samples, run.profile);
  const slam::Pose2 truth = slam::Between(run.start, run.end);
  const double tick_rad = 2.0 * M_PI / run.profile.ticks_per_rev;
  double left_ticks = 0.0, right_ticks = 0.0;
  for (std::size_t i = 1; i < run.samples.size(); ++i) {
    left_ticks += hal::TickDelta(run.samples[i - 1].left_ticks, run.samples[i].left_ticks);
    right_ticks += hal::TickDelta(run.samples[i - 1].right_ticks, run.samples[i].right_ticks);
  }
  const double r = run.profile.wheel_radius_m, L = run.profile.track_width_m;
  // Physical heading change from the physical wheel travel (radii 1.01 r and r).
  const double expected = (right_ticks * r - left_ticks * 1.01 * r) * tick_rad / L;
  EXPECT_LT(expected, -0.02);
  // Tolerance: one tick on each wheel (2 ticks / L) plus the residual rolling-radius loss of the
  // soft contact (measured 1e-4 of the travel in the straight runs above) on the travel difference.
  const double tolerance = 2.0 * tick_rad * r / L + 1e-4 * std::fabs(expected);
  EXPECT_NEAR(truth.theta, expected, tolerance);
  EXPECT_NEAR(odo.theta, 0.0, 2.0 * tick_rad * r / L);  // the odometry is fooled
}

// Slippery tyres (friction 0.05): accelerating at the profile's 0.8 m/s^2 needs a friction
// coefficient of about 0.08 x (weight / weight on the wheels) > 0.05, so the wheels spin and the
// encoders over-count the travel: by far more than the no-slip error bound of the runs above (one
// tick plus the soft contact's 1e-4 of the distance); measured: 16 mm over 0.78 m.
TEST(EncoderOdometrySystematic, ContactSlipShowsUpAsOdometryError) {
  SimRobotOptions o = FlatFloor();
  o.wheel_friction = 0.05;
  const DriveRun run = Drive(o, 0.4, 0.0, 2.0);
  const Odometry odo = Integrate(run.samples, run.profile);
  const slam::Pose2 truth = slam::Between(run.start, run.end);
  std::printf("slip: truth x %.4f, odometry x %.4f\n", truth.x, odo.x);
  const double no_slip_bound =
      2.0 * M_PI * run.profile.wheel_radius_m / run.profile.ticks_per_rev + 1e-4 * truth.x;
  EXPECT_GT(odo.x - truth.x, 10.0 * no_slip_bound);
}

}  // namespace
}  // namespace testbed::sim
