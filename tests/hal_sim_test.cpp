// The HAL over the simulation: gyro fusion against wheel-only heading on a run whose left encoder
// slips (scenarios/restaurant_busy.yaml), a recorded simulated run replayed frame for frame, and
// band scans of the simulated camera checked against the scene's ground-truth occupancy grid.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>

#include "hal/mapping_loop.hpp"
#include "hal/odometry.hpp"
#include "hal/recording.hpp"
#include "hal/replay_devices.hpp"
#include "sim/render/ground_truth_grid.hpp"
#include "sim/sim_devices.hpp"
#include "sim/simulation.hpp"
#include "slam/trajectory_eval.hpp"

namespace testbed {
namespace {

std::string Source(const std::string& relative) {
  const char* root = std::getenv("TESTBED_SOURCE_DIR");
  return std::string(root && *root ? root : TESTBED_SOURCE_DIR_DEFAULT) + "/" + relative;
}

hal::RobotGeometry Nominal(const sim::SimRobot& robot) {
  const sim::SimRobotGeometry& g = robot.geometry();
  hal::RobotGeometry out;
  out.wheels = {g.profile.wheel_radius_m, g.profile.track_width_m, g.profile.ticks_per_rev};
  out.camera = hal::CameraMountFromOpticalFrame(g.camera_position, g.camera_rotation);
  return out;
}

// restaurant_busy: from 30 s to 33 s the left encoder registers 70 % of its wheel's travel. The
// robot drives its route at 0.45 m/s; we stop at 36 s. The gyro: white noise 0.0017 rad/s/sqrt(Hz),
// bias 0.0009 rad/s, no bias walk, no scale error. Wheel-only heading loses the slip: 3 s x 0.3 x
// 0.45 m/s over the track L = 0.38 m, about 1 rad when the robot goes straight then (less when it
// turns), so it must be off by more than 0.3 rad. The fused heading error is the gyro's own: |bias|
// T + the integrated white noise, whose stddev is noise_density sqrt(T); 5 sigma of it, plus 0.02
// rad for the trapezoidal integration of a rate that changes within a 10 ms step in the turns
// (dt^2/12 x 3 rad/s^2 x 360 steps of turning, doubled).
TEST(HalOverSimulation, GyroFusionBeatsWheelsOnASlippingRun) {
  sim::SimRobotOptions options;
  options.scenario_file = Source("scenarios/restaurant_busy.yaml");
  options.camera.render = false;
  options.camera.rate_hz = 10.0;
  options.gyro.noise_density = 0.0017;
  options.gyro.initial_bias = 0.0009;
  std::string error;
  auto robot = sim::MakeSimRobot(options, &error);
  ASSERT_TRUE(robot) << error;
  const hal::RobotGeometry geometry = Nominal(*robot);
  hal::OdometryOptions fused_options, wheel_options;
  wheel_options.use_gyro = false;
  hal::WheelOdometry fused(geometry.wheels, fused_options), wheels(geometry.wheels, wheel_options);
  const slam::Pose2 start = robot->TruePose();
  hal::DepthFrame frame;
  std::vector<hal::WheelEncoderSample> enc;
  std::vector<hal::GyroSample> gyro;
  const double T = 36.0;
  while (robot->camera().Read(&frame, nullptr) == hal::ReadStatus::kOk &&
         frame.stamp_ns < T * 1e9) {
    enc.clear();
    gyro.clear();
    ASSERT_EQ(robot->gyro().Read(frame.stamp_ns, &gyro), hal::ReadStatus::kOk);
    ASSERT_EQ(robot->base().ReadEncoders(frame.stamp_ns, &enc), hal::ReadStatus::kOk);
    for (const auto& g : gyro) ASSERT_TRUE(fused.AddGyro(g)) << fused.LastError();
    for (const auto& e : enc) {
      ASSERT_TRUE(fused.AddEncoders(e));
      ASSERT_TRUE(wheels.AddEncoders(e));
    }
  }
  const double true_turn = slam::NormalizeAngle(robot->TruePose().theta - start.theta);
  const double fused_err = std::abs(slam::NormalizeAngle(fused.Latest().pose.theta - true_turn));
  const double wheel_err = std::abs(slam::NormalizeAngle(wheels.Latest().pose.theta - true_turn));
  const double bound = 0.0009 * T + 5 * 0.0017 * std::sqrt(T) + 0.02;
  EXPECT_LT(fused_err, bound);
  EXPECT_GT(wheel_err, 0.3);
  EXPECT_LT(5 * fused_err, wheel_err);
  EXPECT_GT(fused.gyro_intervals(), 1000);
  RecordProperty("fused_heading_error_rad", std::to_string(fused_err));
  RecordProperty("wheel_heading_error_rad", std::to_string(wheel_err));
}

// Every stream of 2 s of the simulated restaurant (320x240 depth and color, noise on) recorded as
// `testbed record` does, then replayed: depth bit for bit in the camera's millimetres, colors,
// samples and true poses exactly, in the same reading order.
TEST(HalOverSimulation, RecordedRunReplaysFrameForFrame) {
  sim::SimRobotOptions options;
  options.scenario_file = Source("scenarios/restaurant_loop.yaml");
  options.camera.width = 320;
  options.camera.height = 240;
  std::string error;
  auto robot = sim::MakeSimRobot(options, &error);
  ASSERT_TRUE(robot) << error;
  hal::RecordingHeader header;
  header.robot_name = "sim";
  header.geometry = Nominal(*robot);
  header.intrinsics = robot->camera().Intrinsics();
  header.has_ground_truth = true;
  const std::string path = testing::TempDir() + "/hal_sim_" + std::to_string(getpid()) + ".tbrec";
  auto writer = hal::RecordingWriter::Create(path, header, &error);
  ASSERT_TRUE(writer) << error;
  std::vector<hal::DepthFrame> frames;
  std::vector<hal::ColorFrame> colors;
  std::vector<hal::WheelEncoderSample> all_enc;
  std::vector<hal::GyroSample> all_gyro;
  std::vector<slam::StampedPose> truth;
  hal::DepthFrame depth;
  hal::ColorFrame color;
  while (robot->camera().Read(&depth, &color) == hal::ReadStatus::kOk &&
         depth.stamp_ns < 2000000000) {
    std::vector<hal::WheelEncoderSample> enc;
    std::vector<hal::GyroSample> gyro;
    robot->gyro().Read(depth.stamp_ns, &gyro);
    robot->base().ReadEncoders(depth.stamp_ns, &enc);
    for (const auto& e : enc) ASSERT_TRUE(writer->WriteEncoders(e));
    for (const auto& g : gyro) ASSERT_TRUE(writer->WriteGyro(g));
    slam::Pose2 p;
    ASSERT_TRUE(hal::InterpolatePose(robot->GroundTruth(), depth.stamp_ns, 0, &p));
    ASSERT_TRUE(writer->WriteGroundTruth({depth.stamp_ns, p}));
    ASSERT_TRUE(writer->WriteDepth(depth)) << writer->error();
    ASSERT_TRUE(writer->WriteColor(color)) << writer->error();
    frames.push_back(depth);
    colors.push_back(color);
    all_enc.insert(all_enc.end(), enc.begin(), enc.end());
    all_gyro.insert(all_gyro.end(), gyro.begin(), gyro.end());
    truth.push_back({depth.stamp_ns, p});
  }
  ASSERT_TRUE(writer->Finish()) << writer->error();
  ASSERT_GT(frames.size(), 50u);

  auto replay = hal::RecordingReplay::Open(path, &error);
  ASSERT_TRUE(replay) << error;
  std::vector<hal::WheelEncoderSample> enc;
  std::vector<hal::GyroSample> gyro;
  std::size_t valid_pixels = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    ASSERT_EQ(replay->camera().Read(&depth, &color), hal::ReadStatus::kOk);
    ASSERT_EQ(depth.stamp_ns, frames[i].stamp_ns);
    ASSERT_EQ(depth.depth_m.size(), frames[i].depth_m.size());
    for (std::size_t j = 0; j < depth.depth_m.size(); ++j) {
      const float mm = static_cast<float>(hal::DepthToMillimetres(frames[i].depth_m[j]));
      ASSERT_EQ(depth.depth_m[j], mm / 1000.0f) << "frame " << i << " pixel " << j;
      valid_pixels += mm > 0;
    }
    EXPECT_EQ(color.rgb, colors[i].rgb);
    replay->gyro().Read(depth.stamp_ns, &gyro);
    replay->base().ReadEncoders(depth.stamp_ns, &enc);
    slam::Pose2 p;
    ASSERT_TRUE(replay->GroundTruthAt(depth.stamp_ns, &p));
    EXPECT_EQ(p.x, truth[i].pose.x);
    EXPECT_EQ(p.theta, truth[i].pose.theta);
  }
  EXPECT_EQ(replay->camera().Read(&depth, nullptr), hal::ReadStatus::kEndOfStream);
  EXPECT_GT(valid_pixels, frames.size() * 320 * 240 / 4);  // the frames held real depth
  ASSERT_EQ(enc.size(), all_enc.size());
  for (std::size_t i = 0; i < enc.size(); ++i) {
    EXPECT_EQ(enc[i].stamp_ns, all_enc[i].stamp_ns);
    EXPECT_EQ(enc[i].left_ticks, all_enc[i].left_ticks);
    EXPECT_EQ(enc[i].right_ticks, all_enc[i].right_ticks);
  }
  ASSERT_EQ(gyro.size(), all_gyro.size());
  for (std::size_t i = 0; i < gyro.size(); ++i) EXPECT_EQ(gyro[i].yaw_rate, all_gyro[i].yaw_rate);
  std::remove(path.c_str());
}

// The whole chain from the simulated camera to the scan (intrinsics, the camera's optical frame ->
// CameraMountFromOpticalFrame, band projection, bearings): band-mode returns of noise-free frames,
// placed with the true pose, land on the scene's ground-truth occupancy grid (the same height
// band). A return lies on a surface; the nearest point of its bin is within half a beam (0.24
// deg, 1.5 cm at 3.5 m) of the beam's bearing and the grid's cells are 5 cm, so it must fall within
// one cell of an occupied cell; we allow 2 % of returns elsewhere for geoms the rasteriser skips
// (meshes). A camera mirrored left-right, upside down, or pitched wrongly lands most returns off
// the objects.
TEST(HalOverSimulation, BandScansLandOnTheGroundTruthGrid) {
  sim::SimRobotOptions options;
  options.scenario_file = Source("scenarios/restaurant_loop.yaml");
  options.camera.width = 320;
  options.camera.height = 240;
  options.camera.rate_hz = 1.0;
  options.camera.depth_noise = false;
  std::string error;
  auto robot = sim::MakeSimRobot(options, &error);
  ASSERT_TRUE(robot) << error;
  sim::GroundTruthGrid truth_grid;
  ASSERT_TRUE(sim::RasterizeGroundTruthGrid(robot->simulation().model(), robot->simulation().data(),
                                            sim::GroundTruthGridOptions{}, &truth_grid, &error))
      << error;
  const slam::ProbabilityGrid& g = truth_grid.grid;
  const auto occupied_near = [&](double x, double y) {
    const int cx = static_cast<int>(std::floor((x - g.origin_x) / g.resolution));
    const int cy = static_cast<int>(std::floor((y - g.origin_y) / g.resolution));
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int i = cx + dx, j = cy + dy;
        if (i >= 0 && j >= 0 && i < g.width && j < g.height &&
            g.probability[j * g.width + i] > 0.5f)
          return true;
      }
    return false;
  };
  hal::DepthToScanOptions scan_options;  // band 0.05 .. 1.2 m, as the grid's
  scan_options.beams = 120;
  scan_options.range_max = 4.0;
  const hal::DepthToScan convert(scan_options, Nominal(*robot).camera,
                                 robot->camera().Intrinsics());
  hal::DepthFrame frame;
  long on = 0, off = 0;
  while (robot->camera().Read(&frame, nullptr) == hal::ReadStatus::kOk && frame.stamp_ns < 40e9) {
    slam::LaserScan scan;
    ASSERT_TRUE(convert.Convert(frame, &scan, &error)) << error;
    slam::Pose2 pose;
    ASSERT_TRUE(hal::InterpolatePose(robot->GroundTruth(), frame.stamp_ns, 0, &pose));
    const slam::Pose2 sensor = slam::Compose(pose, scan.sensor_pose);
    for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
      const double r = scan.ranges[i];
      if (!std::isfinite(r)) continue;
      const double a =
          sensor.theta + scan.angle_min + static_cast<double>(i) * scan.angle_increment;
      (occupied_near(sensor.x + r * std::cos(a), sensor.y + r * std::sin(a)) ? on : off) += 1;
    }
  }
  ASSERT_GT(on + off, 1000);  // 40 frames around the first corner saw plenty
  EXPECT_LT(static_cast<double>(off), 0.02 * static_cast<double>(on + off))
      << on << " on, " << off << " off";
  RecordProperty("returns_on_grid", std::to_string(on));
  RecordProperty("returns_off_grid", std::to_string(off));
}

}  // namespace
}  // namespace testbed
