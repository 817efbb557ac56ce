// Robot files: a complete file, overrides, and every kind of error naming the file, the line and
// the key; the shipped robots/*.yaml parse, and the Xtion + Kobuki ones share one SLAM profile.
#include "hal/robot_config.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <string>

#include "hal/sim_section.hpp"
#include "slam/rbpf_options_fields.hpp"
#include "slam/rbpf_profiles.hpp"

namespace testbed::hal {
namespace {

const char* kSimRobot = R"(name: test robot
geometry:
  wheel_radius: 0.035
  track_width: 0.23
  ticks_per_revolution: 2578.33
  camera: {x: 0.1, z: 0.45, pitch: 0.05}
camera: {backend: sim}
base: {backend: sim}
gyro: {backend: sim}
sim:
  scene: ../scenes/restaurant.xml
scan:
  mode: row
  beams: 160
  range_max: 4.0
odometry:
  use_gyro: false
slam:
  particles: 12
  srr: 0.05
)";

bool Parse(const std::string& text, RobotConfig* c, std::string* error,
           const std::vector<std::string>& overrides = {}) {
  return ParseRobotConfig(text, "robots/t.yaml", overrides, c, error);
}

// Replaces the first occurrence of `from` in the sample file.
std::string With(const std::string& from, const std::string& to) {
  std::string t = kSimRobot;
  t.replace(t.find(from), from.size(), to);
  return t;
}

TEST(RobotConfig, ParsesACompleteFile) {
  RobotConfig c;
  std::string error;
  ASSERT_TRUE(Parse(kSimRobot, &c, &error)) << error;
  EXPECT_EQ(c.name, "test robot");
  EXPECT_TRUE(c.has_geometry);
  EXPECT_EQ(c.geometry.wheels.wheel_radius, 0.035);
  EXPECT_EQ(c.geometry.wheels.ticks_per_revolution, 2578.33);
  EXPECT_EQ(c.geometry.camera.x, 0.1);
  EXPECT_EQ(c.geometry.camera.y, 0.0);
  EXPECT_EQ(c.geometry.camera.z, 0.45);
  EXPECT_EQ(c.geometry.camera.pitch, 0.05);
  EXPECT_EQ(c.camera.backend, Backend::kSim);
  EXPECT_EQ(c.gyro.backend, Backend::kSim);
  ASSERT_TRUE(c.sim->node.IsMap());
  EXPECT_EQ(c.sim->node["scene"].as<std::string>(), "../scenes/restaurant.xml");
  EXPECT_EQ(c.sim->node["scene"].Mark().line + 1, 11);
  EXPECT_EQ(c.sim_base_dir, "robots");
  EXPECT_EQ(c.scan.mode, ScanMode::kRow);
  EXPECT_EQ(c.scan.beams, 160);
  EXPECT_EQ(c.scan.range_max, 4.0);
  EXPECT_FALSE(c.odometry.use_gyro);
  EXPECT_EQ(c.slam.particles, 12);
  EXPECT_EQ(c.slam.motion.trans_from_trans, 0.05);
}

TEST(RobotConfig, OverridesApplyOnTopOfTheFile) {
  RobotConfig c;
  std::string error;
  ASSERT_TRUE(Parse(kSimRobot, &c, &error,
                    {"scan.beams=90", "particles=7", "slam.srr=0.2", "sim.camera.pitch_deg=5"}))
      << error;
  EXPECT_EQ(c.scan.beams, 90);
  EXPECT_EQ(c.sim->node["camera"]["pitch_deg"].as<std::string>(), "5");
  EXPECT_EQ(c.sim->node["scene"].as<std::string>(), "../scenes/restaurant.xml");
  EXPECT_EQ(c.slam.particles, 7);
  EXPECT_EQ(c.slam.motion.trans_from_trans, 0.2);
  EXPECT_FALSE(Parse(kSimRobot, &c, &error, {"scan.beamz=90"}));
  EXPECT_EQ(error.rfind("--set scan.beamz: unknown key", 0), 0u) << error;
  // A known section's unknown key lists that section's keys, not the sections.
  EXPECT_NE(error.find("(keys of 'scan': band_max_z, band_min_z, band_row_step, beams, mode, "
                       "range_max, range_min, scan_height, surface_window)"),
            std::string::npos)
      << error;
  EXPECT_FALSE(Parse(kSimRobot, &c, &error, {"particles=5", "slam.particles=6"}));
  EXPECT_NE(error.find("--set slam.particles=6: key 'slam.particles' given twice"),
            std::string::npos)
      << error;
  EXPECT_FALSE(Parse(kSimRobot, &c, &error, {"noequals"}));
  EXPECT_NE(error.find("KEY=VALUE"), std::string::npos) << error;
  // An override of an option replaces the file's value under any of its names.
  ASSERT_TRUE(Parse(kSimRobot, &c, &error, {"alpha_trans_from_trans=0.3"})) << error;
  EXPECT_EQ(c.slam.motion.trans_from_trans, 0.3);
}

// issue 14, finding 4: an option given under two names in one file (the order used to decide),
// and a range error tied to its key by the whole name (match_sigma's line used to be blamed for
// match_sigma_coarse's value).
TEST(RobotConfig, AnOptionUnderTwoNamesIsAnErrorAndRangeErrorsNameTheirOwnLine) {
  RobotConfig c;
  std::string error;
  std::string twice = kSimRobot;
  twice += "  alpha_trans_from_trans: 0.2\n";
  EXPECT_FALSE(Parse(twice, &c, &error));
  EXPECT_NE(error.find(":21: key 'slam.alpha_trans_from_trans': keys 'srr' and "
                       "'alpha_trans_from_trans' set the same option"),
            std::string::npos)
      << error;
  std::string coarse = kSimRobot;
  coarse += "  match_sigma: 0.05\n  match_sigma_coarse: -1\n";
  EXPECT_FALSE(Parse(coarse, &c, &error));
  EXPECT_NE(error.find(":22: key 'slam.match_sigma_coarse': SLAM option match_sigma_coarse must "
                       "be >= 0"),
            std::string::npos)
      << error;
}

struct BadCase {
  std::string from, to;
  std::string expected;  // the error starts with this
};

TEST(RobotConfig, ErrorsNameFileLineAndKey) {
  const BadCase cases[] = {
      {"  range_max: 4.0", "  range_max: 4.0\n  beamz: 3",
       "robots/t.yaml:16: key 'scan.beamz': unknown key"},
      {"  wheel_radius: 0.035", "  wheel_radius: -0.035",
       "robots/t.yaml:3: key 'geometry.wheel_radius': wheel_radius must be a positive"},
      {"  track_width: 0.23", "  track_width: wide",
       "robots/t.yaml:4: key 'geometry.track_width': expected a number"},
      {"  beams: 160", "  beams: 1", "robots/t.yaml:14: key 'scan.beams': beams must be 0"},
      {"  mode: row", "  mode: column",
       "robots/t.yaml:13: key 'scan.mode': expected 'band' or 'row'"},
      {"  range_max: 4.0", "  range_max: 0.2",
       "robots/t.yaml:15: key 'scan.range_max': range_max must"},
      {"  use_gyro: false", "  use_gyro: maybe",
       "robots/t.yaml:17: key 'odometry.use_gyro': expected true"},
      {"  particles: 12", "  particlez: 12",
       "robots/t.yaml:19: key 'slam.particlez': unknown SLAM option"},
      {"  particles: 12", "  particles: 0", "robots/t.yaml:19: key 'slam.particles': SLAM option"},
      {"camera: {backend: sim}", "camera: {backend: kinect}",
       "robots/t.yaml:7: key 'camera.backend': unknown backend 'kinect'"},
      {"gyro: {backend: sim}\n", "", "robots/t.yaml: missing key 'gyro.backend'"},
      {"  ticks_per_revolution: 2578.33\n", "",
       "robots/t.yaml: missing key 'geometry.ticks_per_revolution'"},
      {"  srr: 0.05", "  srr: [1, 2]", "robots/t.yaml:20: key 'slam.srr': expected a single value"},
      {"  srr: 0.05", "  srr:", "robots/t.yaml:20: key 'slam.srr': has no value"},
      {"  srr: 0.05", "  srr: 0.05\n  srr: 0.1", "robots/t.yaml:21: key 'slam.srr': given twice"},
      {"name: test robot", "colour: red", "robots/t.yaml:1: key 'colour': unknown key"},
      {"base: {backend: sim}", "base: {backend: replay}",
       "robots/t.yaml:7: key 'camera.backend': a replayed"},
      {"scan:\n", "scan: [\n", "robots/t.yaml:"},
  };
  for (const BadCase& bad : cases) {
    RobotConfig c;
    std::string error;
    EXPECT_FALSE(Parse(With(bad.from, bad.to), &c, &error)) << bad.to;
    EXPECT_EQ(error.substr(0, bad.expected.size()), bad.expected) << error;
  }
}

TEST(RobotConfig, AGyroWithoutItsDeviceOrWithIgnoredKeysIsAnError) {
  const struct {
    std::string text, expected;
  } cases[] = {
      // The simulated gyro without the simulated world (camera).
      {With("camera: {backend: sim}", "camera: {backend: openni2}") + "",
       "needs camera backend 'sim'"},
      // The Kobuki gyro without a Kobuki base.
      {With("gyro: {backend: sim}", "gyro: {backend: kobuki}"), "comes with a kobuki base"},
      // Keys that no backend would read.
      {With("gyro: {backend: sim}", "gyro: {backend: none, rate_hz: 100}"),
       "no gyro has no options"},
      {With("gyro: {backend: sim}", "gyro: {backend: sim, bias: 0.1}"), "set under sim.gyro"},
      {With("base: {backend: sim}\ngyro: {backend: sim}",
            "base: {backend: kobuki, port: emulator}\ngyro: {backend: kobuki, port: x}"),
       "the Kobuki gyro has no options"},
  };
  for (const auto& c : cases) {
    RobotConfig config;
    std::string error;
    EXPECT_FALSE(Parse(c.text, &config, &error)) << c.text;
    EXPECT_NE(error.find("robots/t.yaml:"), std::string::npos) << error;
    EXPECT_NE(error.find(c.expected), std::string::npos) << error;
  }
  // The valid ones: sim camera + Kobuki (emulator) base + its gyro; no gyro.
  RobotConfig config;
  std::string error;
  EXPECT_TRUE(Parse(With("base: {backend: sim}\ngyro: {backend: sim}",
                         "base: {backend: kobuki, port: emulator}\ngyro: {backend: kobuki}"),
                    &config, &error))
      << error;
  EXPECT_TRUE(Parse(With("gyro: {backend: sim}", "gyro: {backend: none}"), &config, &error))
      << error;
}

TEST(RobotConfig, ReplayNeedsAFileAndMakesGeometryOptional) {
  const std::string replay =
      "camera: {backend: replay}\nbase: {backend: replay}\n"
      "gyro: {backend: none}\nreplay:\n  file: ../out/run.tbrec\n";
  RobotConfig c;
  std::string error;
  ASSERT_TRUE(Parse(replay, &c, &error)) << error;
  EXPECT_FALSE(c.has_geometry);
  EXPECT_EQ(c.replay.file.Path(), "robots/../out/run.tbrec");
  EXPECT_EQ(c.replay.format, ReplayFormat::kAuto);
  ASSERT_TRUE(Parse(replay, &c, &error, {"replay.file=/tmp/x.log", "replay.format=carmen"}))
      << error;
  EXPECT_EQ(c.replay.file.Path(), "/tmp/x.log");
  EXPECT_EQ(c.replay.format, ReplayFormat::kCarmen);
  EXPECT_FALSE(Parse("camera: {backend: replay}\nbase: {backend: replay}\ngyro: {backend: none}\n",
                     &c, &error));
  EXPECT_EQ(error,
            "robots/t.yaml: missing key 'replay.file' (the recording or CARMEN log to replay)");
  EXPECT_FALSE(Parse(kSimRobot + std::string("replay: {file: x}\n"), &c, &error));
  EXPECT_NE(error.find("no device uses the replay backend"), std::string::npos) << error;
}

TEST(RobotConfig, ShippedRobotFilesParse) {
  const char* root = std::getenv("TESTBED_SOURCE_DIR");
  const std::string dir = std::string(root ? root : ".") + "/robots/";
  for (const char* name : {"sim-restaurant.yaml", "xtion-kobuki.yaml", "sim-kobuki.yaml",
                           "replay.yaml", "replay-lidar.yaml"}) {
    RobotConfig c;
    std::string error;
    EXPECT_TRUE(LoadRobotConfig(dir + name, {}, &c, &error)) << error;
  }
  RobotConfig c;
  std::string error;
  const std::string big = ::testing::TempDir() + "big_robot.yaml";
  std::ofstream(big) << "# " << std::string(2 << 20, 'x') << "\n";
  EXPECT_FALSE(LoadRobotConfig(big, {}, &c, &error));
  EXPECT_NE(error.find("bytes: larger than a robot file can be (1 MiB)"), std::string::npos)
      << error;
  EXPECT_FALSE(LoadRobotConfig(dir + "no-such-robot.yaml", {}, &c, &error));
  EXPECT_NE(error.find("no-such-robot.yaml: cannot open"), std::string::npos) << error;
}

// The real robot, its simulation and the replay of its recordings see the same sensor and base, so
// a filter tuned on one must run unchanged on the others: their slam sections must agree, key by
// key (a profile edited in one file only would silently switch the real robot to other options).
// The four Xtion + Kobuki robot files name the depth-camera profile (slam/rbpf_profiles.hpp)
// instead of copying its options; a profile is applied first wherever it stands, the other keys
// go on top, and an unknown name lists the profiles.
TEST(RobotConfig, XtionKobukiRobotFilesNameTheDepthCameraProfile) {
  const char* root = std::getenv("TESTBED_SOURCE_DIR");
  const std::string dir = std::string(root ? root : ".") + "/robots/";
  auto values = [](const slam::RbpfOptions& o) {
    std::map<std::string, double> out;
    slam::VisitRbpfOptions(o, [&](const char* key, auto& field) { out[key] = field; });
    return out;
  };
  slam::RbpfOptions profile;
  ASSERT_TRUE(slam::RbpfProfile("depth-camera", &profile));
  for (const char* name :
       {"sim-restaurant.yaml", "xtion-kobuki.yaml", "sim-kobuki.yaml", "replay.yaml"}) {
    RobotConfig c;
    std::string error;
    ASSERT_TRUE(LoadRobotConfig(dir + name, {}, &c, &error)) << error;
    EXPECT_EQ(values(c.slam), values(profile)) << name;
  }
  RobotConfig c;
  std::string error;
  std::string text = kSimRobot;  // slam: particles 12, srr 0.05, then the profile
  text += "  profile: depth-camera\n";
  ASSERT_TRUE(Parse(text, &c, &error)) << error;
  EXPECT_EQ(c.slam.particles, 12);  // the file's keys on top of the profile
  EXPECT_EQ(c.slam.motion.trans_from_trans, 0.05);
  EXPECT_EQ(c.slam.scan.max_range, 4.0);  // the profile's
  ASSERT_TRUE(Parse(kSimRobot, &c, &error, {"slam.profile=lidar"})) << error;
  EXPECT_EQ(c.slam.scan.max_range, slam::RbpfOptions{}.scan.max_range);
  EXPECT_FALSE(Parse(kSimRobot, &c, &error, {"slam.profile=sonar"}));
  EXPECT_NE(error.find("--set slam.profile: unknown SLAM profile 'sonar' (profiles: lidar, "
                       "depth-camera)"),
            std::string::npos)
      << error;
}

}  // namespace
}  // namespace testbed::hal
