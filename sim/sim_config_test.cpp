// The robot file's simulation section: strict keys, and the sensor-error presets.
#include "sim/sim_config.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>

namespace testbed::sim {
namespace {

TEST(SimConfig, ReadsTheSimulationSectionStrictly) {
  const YAML::Node node = YAML::Load(R"(
scenario: ../scenarios/restaurant_loop.yaml
seed: 42
camera: {width: 320, height: 240, noise: {max_range_m: 5.0, random_dropout: false}}
encoders: {tick_noise_fraction: 0.01, left_radius_scale: 1.002}
gyro: {noise_density: 0.001, integrate_angle: false}
)");
  SimRobotOptions o;
  std::string error;
  ASSERT_TRUE(ParseSimRobotOptions(node, "robots/sim.yaml", "robots", &o, &error)) << error;
  EXPECT_EQ(o.scenario_file, "robots/../scenarios/restaurant_loop.yaml");
  EXPECT_EQ(o.seed, 42u);
  EXPECT_EQ(o.camera.height, 240);
  EXPECT_DOUBLE_EQ(o.camera.noise.max_range_m, 5.0);
  EXPECT_FALSE(o.camera.noise.random_dropout);
  EXPECT_DOUBLE_EQ(o.encoders.left_radius_scale, 1.002);
  EXPECT_FALSE(o.gyro.integrate_angle);

  auto fails = [](const std::string& text, const std::string& expected) {
    SimRobotOptions o;
    std::string error;
    EXPECT_FALSE(ParseSimRobotOptions(YAML::Load(text), "robots/sim.yaml", "robots", &o, &error));
    EXPECT_NE(error.find(expected), std::string::npos) << error;
  };
  fails("scene: a.xml\nsede: 3\n",
        "robots/sim.yaml:2: key 'sim.sede': unknown key (keys of 'sim': scene,");
  fails("scene: a.xml\nseed: 3\nseed: 4\n", "robots/sim.yaml:3: key 'sim.seed': given twice");
  fails("scene: a.xml\ncamera:\n  widht: 3\n",
        "robots/sim.yaml:3: key 'sim.camera.widht': unknown key");
  fails("scene: a.xml\ngyro: {noise_density: -1}\n",
        "key 'sim.gyro.noise_density': must not be negative");
  fails("scene: a.xml\ncamera: {width: 100, height: 100}\n", "640x480 or 320x240");
  fails("scene: a.xml\ncamera: {noise: {min_range_m: 4, max_range_m: 3}}\n", "min_range_m");
  fails("seed: 1\n", "needs a 'scene' or a 'scenario'");
  fails("scene: a.xml\nrealtime: maybe\n",
        "key 'sim.realtime': expected true or false, got 'maybe'");
  // One bool grammar with the robot file's own keys and --set (hal::ParseBool): 1 and 0 too.
  SimRobotOptions one;
  ASSERT_TRUE(
      ParseSimRobotOptions(YAML::Load("scene: a.xml\nrealtime: 1\n"), "r.yaml", ".", &one, &error))
      << error;
  EXPECT_TRUE(one.realtime);
}

TEST(SimConfig, ErrorPresetsAreRealisticByDefaultAndSectionsOverrideThem) {
  const auto parse = [](const std::string& text) {
    SimRobotOptions o;
    std::string error;
    EXPECT_TRUE(ParseSimRobotOptions(YAML::Load(text), "r.yaml", ".", &o, &error)) << error;
    return o;
  };
  // realistic (no key): radii 1 % large and 0.1 % apart, track 1 % off, gyro bias 0.05 deg/s.
  const SimRobotOptions r = parse("scene: a.xml\n");
  EXPECT_NEAR(r.encoders.left_radius_scale, 1.0095, 1e-12);
  EXPECT_NEAR(r.encoders.right_radius_scale, 1.0105, 1e-12);
  EXPECT_DOUBLE_EQ(r.encoders.track_scale, 1.01);
  EXPECT_NEAR(r.gyro.initial_bias, 0.05 * M_PI / 180.0, 1e-12);
  EXPECT_TRUE(r.camera.depth_noise);
  const SimRobotOptions i = parse("scene: a.xml\nerrors: ideal\n");
  EXPECT_DOUBLE_EQ(i.encoders.left_radius_scale, 1.0);
  EXPECT_DOUBLE_EQ(i.gyro.initial_bias, 0.0);
  EXPECT_FALSE(i.camera.depth_noise);
  const SimRobotOptions h = parse("scene: a.xml\nerrors: harsh\nencoders: {track_scale: 1.1}\n");
  EXPECT_DOUBLE_EQ(h.encoders.track_scale, 1.1);  // the section overrides the preset's 1.03
  EXPECT_NEAR(h.encoders.left_radius_scale, 1.0275, 1e-12);
  EXPECT_DOUBLE_EQ(h.camera.noise.dropout_probability, 0.03);
  SimRobotOptions o;
  std::string error;
  EXPECT_FALSE(
      ParseSimRobotOptions(YAML::Load("scene: a.xml\nerrors: rough\n"), "r.yaml", ".", &o, &error));
  EXPECT_NE(error.find("r.yaml:2: key 'sim.errors': must be ideal, realistic or harsh"),
            std::string::npos)
      << error;
}

}  // namespace
}  // namespace testbed::sim
