// The simulated robot through the HAL interfaces: camera timing and the clock, the route follower,
// scenario faults and end of stream, manual takeover, ground truth, determinism under a seed, and
// the robot file's simulation section.
#include "sim/sim_devices.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "sim/sim_config.hpp"
#include "sim/simulation.hpp"
#include "sim/test_paths.hpp"

namespace testbed::sim {
namespace {

// A scenario on the empty floor (the scene path is absolute so the YAML can live in the temp dir).
std::string WriteScenario(const std::string& name, const std::string& body) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << "scene: " << SourcePath("scenes/empty.xml") << "\n" << body;
  return path;
}

SimRobotOptions NoRender(const std::string& scenario) {
  SimRobotOptions o;
  o.scenario_file = scenario;
  o.camera.render = false;
  return o;
}

TEST(SimRobot, CameraReadAdvancesToTheNextFrameTime) {
  std::string error;
  auto robot = MakeSimRobot(NoRender(WriteScenario("idle.yaml", "duration_s: 1\n")), &error);
  ASSERT_TRUE(robot) << error;
  hal::DepthFrame depth;
  std::vector<std::int64_t> stamps;
  while (robot->camera().Read(&depth, nullptr) == hal::ReadStatus::kOk) {
    stamps.push_back(depth.stamp_ns);
    EXPECT_EQ(depth.stamp_ns, robot->clock().NowNs());
  }
  // Frames are due at k / 30 s and delivered at the first 2 ms physics step at or after that.
  ASSERT_EQ(stamps.size(), 30u);
  for (std::size_t k = 0; k < stamps.size(); ++k) {
    const std::int64_t due = std::llround(k * 1e9 / 30.0);
    EXPECT_GE(stamps[k], due);
    EXPECT_LT(stamps[k], due + 2'000'000);
  }
  EXPECT_EQ(robot->camera().Read(&depth, nullptr), hal::ReadStatus::kEndOfStream);
  const hal::CameraIntrinsics k = robot->camera().Intrinsics();
  EXPECT_EQ(k.width, 640);
  EXPECT_NEAR(k.fy, 240.0 / std::tan(22.5 * M_PI / 180.0), 1e-9);
  // Encoders at 50 Hz and gyro at 100 Hz over the second, drained up to the last frame.
  std::vector<hal::WheelEncoderSample> enc;
  std::vector<hal::GyroSample> gyro;
  robot->base().ReadEncoders(stamps.back(), &enc);
  robot->gyro().Read(stamps.back(), &gyro);
  EXPECT_EQ(enc.size(), 49u);   // 0, 20, ..., 960 ms (the last frame is at 968 ms)
  EXPECT_EQ(gyro.size(), 97u);  // 0, 10, ..., 960 ms
  for (const auto& s : enc) EXPECT_LE(s.stamp_ns, stamps.back());
}

TEST(SimRobot, RouteFollowerDrivesASquare) {
  std::string error;
  auto robot = MakeSimRobot(
      NoRender(WriteScenario("square.yaml",
                             "route: {speed: 0.5, waypoints: [[2, 0], [2, 2], [0, 2]]}\n")),
      &error);
  ASSERT_TRUE(robot) << error;
  hal::DepthFrame depth;
  while (robot->camera().Read(&depth, nullptr) == hal::ReadStatus::kOk) {
  }
  const SimRobot::Stats st = robot->stats();
  EXPECT_TRUE(st.route_done);
  EXPECT_EQ(st.waypoints_reached, 3);
  const slam::Pose2 p = robot->TruePose();
  EXPECT_LT(std::hypot(p.x - 0.0, p.y - 2.0), 0.15 + 0.05);  // tolerance + stopping distance
  // The scenario ends 1 s after the route: the ground truth covers it at every sensor stamp.
  const auto& truth = robot->GroundTruth();
  ASSERT_GT(truth.size(), 100u);
  for (std::size_t i = 1; i < truth.size(); ++i)
    EXPECT_LT(truth[i - 1].stamp_ns, truth[i].stamp_ns);
  EXPECT_EQ(robot->simulation().WarningCount(), 0);
}

TEST(SimRobot, FaultsDropFramesFreezeEncodersAndSilenceTheGyro) {
  std::string error;
  auto robot = MakeSimRobot(NoRender(WriteScenario("faults.yaml", R"(
duration_s: 2
faults:
  - {type: camera_drop, from_s: 0.5, to_s: 1.0}
  - {type: gyro_dropout, from_s: 1.0, to_s: 1.5}
  - {type: encoder_slip, wheel: left, scale: 0, from_s: 0.0, to_s: 2.0}
)")),
                            &error);
  ASSERT_TRUE(robot) << error;
  robot->base().SetVelocity({0.3, 0.0});
  hal::DepthFrame depth;
  std::vector<std::int64_t> stamps;
  while (robot->camera().Read(&depth, nullptr) == hal::ReadStatus::kOk)
    stamps.push_back(depth.stamp_ns);
  for (std::int64_t s : stamps) EXPECT_FALSE(s >= 500'000'000 && s < 1'000'000'000) << s;
  EXPECT_EQ(robot->stats().frames_dropped, 15);  // due at 16/30 ... 29/30 s and 0.5 s itself
  EXPECT_EQ(stamps.size(), 60u - 15u);
  std::vector<hal::GyroSample> gyro;
  robot->gyro().Read(robot->clock().NowNs(), &gyro);
  for (const auto& g : gyro)
    EXPECT_FALSE(g.stamp_ns >= 1'000'000'000 && g.stamp_ns < 1'500'000'000);
  std::vector<hal::WheelEncoderSample> enc;
  robot->base().ReadEncoders(robot->clock().NowNs(), &enc);
  ASSERT_FALSE(enc.empty());
  EXPECT_EQ(enc.back().left_ticks, 0);      // frozen counter
  EXPECT_GT(enc.back().right_ticks, 1000);  // the right wheel turned
}

std::vector<double> Signature(SimRobot* robot, int frames) {
  std::vector<double> sig;
  hal::DepthFrame depth;
  for (int i = 0; i < frames; ++i) {
    EXPECT_EQ(robot->camera().Read(&depth, nullptr), hal::ReadStatus::kOk);
  }
  std::vector<hal::WheelEncoderSample> enc;
  std::vector<hal::GyroSample> gyro;
  robot->base().ReadEncoders(robot->clock().NowNs(), &enc);
  robot->gyro().Read(robot->clock().NowNs(), &gyro);
  for (const auto& e : enc)
    sig.insert(sig.end(), {double(e.stamp_ns), double(e.left_ticks), double(e.right_ticks)});
  for (const auto& g : gyro) sig.insert(sig.end(), {double(g.stamp_ns), g.yaw_rate, g.yaw_angle});
  for (const auto& t : robot->GroundTruth())
    sig.insert(sig.end(), {t.pose.x, t.pose.y, t.pose.theta});
  return sig;
}

TEST(SimRobot, SameSeedBitIdenticalDifferentSeedDifferent) {
  const std::string scenario =
      WriteScenario("determinism.yaml", "route: {speed: 0.5, waypoints: [[1, 1], [0, 2]]}\n");
  auto make = [&](std::uint64_t seed) {
    SimRobotOptions o = NoRender(scenario);
    o.seed = seed;
    o.encoders.tick_noise_fraction = 0.01;
    o.gyro.noise_density = 0.002;
    o.gyro.bias_walk = 0.0005;
    std::string error;
    auto robot = MakeSimRobot(o, &error);
    EXPECT_TRUE(robot) << error;
    return robot;
  };
  auto a = make(7), b = make(7), c = make(8);
  ASSERT_TRUE(a && b && c);
  const std::vector<double> sa = Signature(a.get(), 90), sb = Signature(b.get(), 90),
                            sc = Signature(c.get(), 90);
  ASSERT_EQ(sa.size(), sb.size());
  for (std::size_t i = 0; i < sa.size(); ++i) ASSERT_EQ(sa[i], sb[i]) << i;  // bit for bit
  EXPECT_NE(sa, sc);
}

// The restaurant seen by a 320x240 camera, every sensor error of the default preset, seed `seed`.
std::unique_ptr<SimRobot> SmallRestaurantRobot(std::uint64_t seed) {
  SimRobotOptions o;
  o.scene_file = SourcePath("scenes/restaurant.xml");
  o.camera.width = 320;
  o.camera.height = 240;
  o.seed = seed;
  std::string error;
  auto robot = MakeSimRobot(o, &error);
  EXPECT_TRUE(robot) << error;
  return robot;
}

TEST(SimRobot, RenderedDepthIsDeterministicUnderASeed) {
  auto make = [] { return SmallRestaurantRobot(3); };
  auto a = make(), b = make();
  ASSERT_TRUE(a && b);
  hal::DepthFrame da, db;
  hal::ColorFrame ca;
  for (int i = 0; i < 2; ++i) {
    ASSERT_EQ(a->camera().Read(&da, &ca), hal::ReadStatus::kOk) << a->camera().LastError();
    ASSERT_EQ(b->camera().Read(&db, nullptr), hal::ReadStatus::kOk) << b->camera().LastError();
  }
  ASSERT_EQ(da.depth_m.size(), 320u * 240u);
  EXPECT_EQ(ca.rgb.size(), 3u * 320u * 240u);
  EXPECT_EQ(da.depth_m, db.depth_m);
  // The robot starts facing the restaurant's east: tables and walls in range, some no-returns.
  std::size_t valid = 0;
  for (float z : da.depth_m) valid += z > 0.0f;
  EXPECT_GT(valid, da.depth_m.size() / 4);
  EXPECT_LT(valid, da.depth_m.size());
}

TEST(SimRobot, PeopleWalkAndTheChairIsMoved) {
  const std::string path = ::testing::TempDir() + "restaurant_moves.yaml";
  std::ofstream(path) << "scene: " << SourcePath("scenes/restaurant.xml") << R"(
duration_s: 2
people: [{body: person_1, path: [[-6, 2.55], [-1, 2.55]], speed: 1.0, pingpong: true}]
moves: [{body: chair_free, at_s: 0.5, to: [3.0, 3.0, 90]}]
)";
  std::string error;
  auto robot = MakeSimRobot(NoRender(path), &error);
  ASSERT_TRUE(robot) << error;
  robot->AdvanceTo(1'500'000'000);
  const mjModel* m = robot->simulation().model();
  const mjData* d = robot->simulation().data();
  const int person = m->body_mocapid[mj_name2id(m, mjOBJ_BODY, "person_1")];
  EXPECT_NEAR(d->mocap_pos[3 * person + 0], -6.0 + 1.5, 1e-9);  // 1.5 m walked at 1 m/s
  EXPECT_NEAR(d->mocap_pos[3 * person + 1], 2.55, 1e-9);
  const int chair = mj_name2id(m, mjOBJ_BODY, "chair_free");
  const mjtNum* q = d->qpos + m->jnt_qposadr[m->body_jntadr[chair]];
  // Moved at 0.5 s and at rest on the floor since: where it was put, heading 90 degrees.
  EXPECT_NEAR(q[0], 3.0, 1e-3);
  EXPECT_NEAR(q[1], 3.0, 1e-3);
  EXPECT_NEAR(2.0 * std::atan2(q[6], q[3]), M_PI / 2, 1e-3);
  EXPECT_EQ(robot->simulation().WarningCount(), 0);
}

TEST(SimRobot, DepthBandIsTheFullFramesCentreRows) {
  auto make = [](int band_rows) {
    SimRobotOptions o;
    o.scene_file = SourcePath("scenes/restaurant.xml");
    o.camera.width = 320;
    o.camera.height = 240;
    o.camera.depth_noise = false;  // clean geometry: band and full frame must agree
    o.camera.band_rows = band_rows;
    std::string error;
    auto robot = MakeSimRobot(o, &error);
    EXPECT_TRUE(robot) << error;
    return robot;
  };
  auto full = make(0), band = make(20);
  ASSERT_TRUE(full && band);
  hal::DepthFrame f, b, bc;
  hal::ColorFrame color;
  ASSERT_EQ(full->camera().Read(&f, nullptr), hal::ReadStatus::kOk);
  ASSERT_EQ(band->camera().Read(&b, nullptr), hal::ReadStatus::kOk);
  EXPECT_EQ(band->camera().Intrinsics().height, 20);
  EXPECT_DOUBLE_EQ(b.intrinsics.cy, f.intrinsics.cy - 110.0);
  ASSERT_EQ(b.depth_m.size(), 320u * 20u);
  // Same view (both at t = 0): the band's pixels equal the full frame's rows 110..129 within the
  // depth buffer's resolution (a separate render pass: 1 mm at these ranges is generous).
  int compared = 0;
  for (int v = 0; v < 20; ++v) {
    for (int u = 0; u < 320; ++u) {
      const float zb = b.depth_m[v * 320 + u], zf = f.depth_m[(v + 110) * 320 + u];
      if (zb > 0 && zf > 0) {
        EXPECT_NEAR(zb, zf, 1e-3) << u << "," << v;
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 320 * 10);
  // With color: the full frame is rendered and its depth cropped to the band.
  ASSERT_EQ(band->camera().Read(&bc, &color), hal::ReadStatus::kOk);
  EXPECT_EQ(bc.depth_m.size(), 320u * 20u);
  EXPECT_EQ(color.rgb.size(), 3u * 320u * 240u);
}

// Two phases (hal/devices.hpp): a frame read without images and then retrieved is the frame a read
// with images gives, depth noise included (one noise stream per frame), whichever frames before
// it were rendered.
TEST(SimRobot, RetrievedImagesAreTheFramesOwn) {
  auto make = [] {
    auto robot = SmallRestaurantRobot(SimRobotOptions{}.seed);
    if (robot) robot->base().SetVelocity({0.4, 0.3});
    return robot;
  };
  auto direct = make(), two_phase = make();
  ASSERT_TRUE(direct && two_phase);
  ASSERT_TRUE(two_phase->camera().CanRetrieve());
  hal::DepthFrame a, b;
  hal::ColorFrame ca, cb;
  for (int i = 0; i < 6; ++i) {
    ASSERT_EQ(direct->camera().Read(&a, &ca), hal::ReadStatus::kOk);
    ASSERT_EQ(two_phase->camera().Read(nullptr, nullptr), hal::ReadStatus::kOk)
        << two_phase->camera().LastError();
    EXPECT_EQ(two_phase->camera().LastStampNs(), a.stamp_ns);
    if (i % 3 != 2) continue;
    ASSERT_EQ(two_phase->camera().Retrieve(&b, &cb), hal::ReadStatus::kOk)
        << two_phase->camera().LastError();
    EXPECT_EQ(b.stamp_ns, a.stamp_ns);
    EXPECT_EQ(b.depth_m, a.depth_m) << "frame " << i;
    EXPECT_EQ(cb.rgb, ca.rgb) << "frame " << i;
    EXPECT_EQ(two_phase->camera().Retrieve(&b, nullptr), hal::ReadStatus::kError);
  }
}

TEST(SimRobot, ManualDrivingTakesOverFromTheRoute) {
  std::string error;
  auto robot = MakeSimRobot(
      NoRender(WriteScenario("takeover.yaml", "duration_s: 2\nroute: {waypoints: [[5, 0]]}\n")),
      &error);
  ASSERT_TRUE(robot) << error;
  robot->base().SetVelocity({0.0, 0.5});  // turn in place instead of driving to (5, 0)
  robot->AdvanceTo(2'000'000'000);
  EXPECT_LT(std::hypot(robot->TruePose().x, robot->TruePose().y), 0.01);
  EXPECT_GT(robot->TruePose().theta, 0.5);
  EXPECT_FALSE(robot->AdvanceTo(3'000'000'000));  // past the scenario's end
}

TEST(SimRobot, BadInputsAreErrors) {
  std::string error;
  SimRobotOptions o;
  o.scene_file = "scenes/missing.xml";
  EXPECT_EQ(MakeSimRobot(o, &error), nullptr);
  EXPECT_NE(error.find("scenes/missing.xml"), std::string::npos) << error;
  o = SimRobotOptions();
  o.scene_file = SourcePath("scenes/empty.xml");
  o.camera.width = 800;
  EXPECT_EQ(MakeSimRobot(o, &error), nullptr);
  EXPECT_NE(error.find("640x480 or 320x240"), std::string::npos) << error;
  o.camera.width = 640;
  o.camera.camera_name = "kinect";
  EXPECT_EQ(MakeSimRobot(o, &error), nullptr);
  EXPECT_NE(error.find("'kinect'"), std::string::npos) << error;
  o = NoRender(WriteScenario("ghost.yaml", "people: [{body: ghost, path: [[0, 0], [1, 0]]}]\n"));
  EXPECT_EQ(MakeSimRobot(o, &error), nullptr);
  EXPECT_NE(error.find("'ghost'"), std::string::npos) << error;
}

TEST(SimRobot, AStuckRobotEndsTheRunWithAnError) {
  // The empty scene has no walls; a box dropped 1 m ahead stops the robot short of its waypoint
  // (3 m ahead): no progress for stuck_after_s = 2 s ends the stream with kError naming it.
  // scenes/empty.xml with a wall across the route (colliding with the robot like the floor does),
  // in a copy of the tree's layout (MuJoCo resolves the include against the scene's folder).
  const auto read = [](const std::string& path) {
    std::ifstream in(path);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  const std::string root = ::testing::TempDir() + "stuck_tree/";
  std::filesystem::create_directories(root + "models");
  std::filesystem::create_directories(root + "scenes");
  std::ofstream(root + "models/service_robot.xml") << read(SourcePath("models/service_robot.xml"));
  std::string xml = read(SourcePath("scenes/empty.xml"));
  xml.replace(xml.find("</worldbody>"), 12,
              "<geom type=\"box\" pos=\"1.0 0 0.5\" size=\"0.1 2 0.5\" contype=\"3\" "
              "conaffinity=\"3\"/></worldbody>");
  const std::string scene = root + "scenes/wall.xml";
  std::ofstream(scene) << xml;
  const std::string path = ::testing::TempDir() + "stuck.yaml";
  std::ofstream(path) << "scene: " << scene << "\nstart: {x: 0, y: 0}\n"
                      << "route: {speed: 0.4, stuck_after_s: 2, waypoints: [[3, 0]]}\n";
  std::string error;
  auto robot = MakeSimRobot(NoRender(path), &error);
  ASSERT_TRUE(robot) << error;
  hal::DepthFrame depth;
  hal::ReadStatus status;
  while ((status = robot->camera().Read(&depth, nullptr)) == hal::ReadStatus::kOk) {
  }
  EXPECT_EQ(status, hal::ReadStatus::kError);
  EXPECT_NE(robot->camera().LastError().find("stuck"), std::string::npos)
      << robot->camera().LastError();
  EXPECT_NE(robot->Failure().find("waypoint 1 of 1 (3.00, 0.00)"), std::string::npos)
      << robot->Failure();
  // It stopped within a few seconds of the box (reached after about 2 s), not at a time limit.
  EXPECT_LT(robot->clock().NowNs(), 10'000'000'000LL);
  EXPECT_FALSE(robot->AdvanceTo(robot->clock().NowNs() + 1'000'000'000));
}

TEST(SimRobot, ARouteNotDoneInItsTimeLimitEndsTheRunWithAnError) {
  std::string error;
  auto robot = MakeSimRobot(NoRender(WriteScenario("slow.yaml",
                                                   "route: {speed: 0.2, time_limit_s: 3, "
                                                   "waypoints: [[5, 0]]}\n")),
                            &error);
  ASSERT_TRUE(robot) << error;
  hal::DepthFrame depth;
  while (robot->camera().Read(&depth, nullptr) == hal::ReadStatus::kOk) {
  }
  EXPECT_NE(robot->Failure().find("time limit of 3 s"), std::string::npos) << robot->Failure();
  EXPECT_NEAR(static_cast<double>(robot->clock().NowNs()) * 1e-9, 3.0, 0.1);
}

}  // namespace
}  // namespace testbed::sim
