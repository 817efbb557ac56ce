// Loading scenes: clear errors for missing, malformed or robot-less MJCF; the robot profile and the
// camera mount applied to the one robot model; the simulated clock.
#include "sim/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "sim/test_paths.hpp"

namespace testbed::sim {
namespace {

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(SimulationLoad, MissingFileNamesTheFile) {
  SimulationOptions o;
  o.scene_file = "scenes/does_not_exist.xml";
  std::string error;
  EXPECT_EQ(Simulation::Load(o, &error), nullptr);
  EXPECT_NE(error.find("scenes/does_not_exist.xml"), std::string::npos) << error;
  EXPECT_NE(error.find("No such file"), std::string::npos) << error;
}

TEST(SimulationLoad, MalformedXmlGivesMujocosMessage) {
  SimulationOptions o;
  o.scene_file = WriteTemp("malformed.xml", "<mujoco><worldbody><geom type=\"box\" size=\"1\"/>\n");
  std::string error;
  EXPECT_EQ(Simulation::Load(o, &error), nullptr);
  EXPECT_NE(error.find(o.scene_file), std::string::npos) << error;
  EXPECT_NE(error.find("XML"), std::string::npos) << error;  // MuJoCo's parser message
}

TEST(SimulationLoad, SchemaErrorGivesMujocosMessage) {
  SimulationOptions o;
  o.scene_file =
      WriteTemp("bad_attr.xml", "<mujoco><worldbody><geom type=\"boxx\"/></worldbody></mujoco>");
  std::string error;
  EXPECT_EQ(Simulation::Load(o, &error), nullptr);
  EXPECT_NE(error.find(o.scene_file), std::string::npos) << error;
  EXPECT_NE(error.find("boxx"), std::string::npos) << error;
}

TEST(SimulationLoad, SceneWithoutRobotIsRejected) {
  SimulationOptions o;
  o.scene_file =
      WriteTemp("no_robot.xml",
                "<mujoco><worldbody><geom type=\"plane\" size=\"1 1 1\"/></worldbody></mujoco>");
  std::string error;
  EXPECT_EQ(Simulation::Load(o, &error), nullptr);
  EXPECT_NE(error.find("'base'"), std::string::npos) << error;
  EXPECT_NE(error.find("service_robot.xml"), std::string::npos) << error;
}

TEST(SimulationLoad, FloorMustBeOnTheWheelsLayer) {
  // MuJoCo resolves includes against the top file's folder: copy the robot next to the scene.
  const std::string dir = ::testing::TempDir() + "floor_layer";
  ASSERT_EQ(std::system(("mkdir -p " + dir + "/scenes " + dir + "/models").c_str()), 0);
  std::ifstream robot(SourcePath("models/service_robot.xml"));
  std::ofstream(dir + "/models/service_robot.xml") << robot.rdbuf();
  SimulationOptions o;
  o.scene_file = dir + "/scenes/default_floor.xml";
  std::ofstream(o.scene_file)
      << "<mujoco><include file=\"../models/service_robot.xml\"/><worldbody>"
         "<geom type=\"plane\" size=\"5 5 1\"/></worldbody></mujoco>";
  std::string error;
  EXPECT_EQ(Simulation::Load(o, &error), nullptr);
  EXPECT_NE(error.find("contype=\"3\" conaffinity=\"3\""), std::string::npos) << error;
}

TEST(SimulationLoad, ProfileResizesWheelsAndTrack) {
  SimulationOptions o;
  o.scene_file = SourcePath("scenes/empty.xml");
  std::string error;
  ASSERT_TRUE(LoadRobotProfile(SourcePath("models/profiles/kobuki.yaml"), &o.profile, &error))
      << error;
  o.left_radius_scale = 1.01;
  auto sim = Simulation::Load(o, &error);
  ASSERT_TRUE(sim) << error;
  const mjModel* m = sim->model();
  const int lg = mj_name2id(m, mjOBJ_GEOM, "wheel_left_geom");
  const int rg = mj_name2id(m, mjOBJ_GEOM, "wheel_right_geom");
  const int lb = mj_name2id(m, mjOBJ_BODY, "wheel_left");
  EXPECT_DOUBLE_EQ(m->geom_size[3 * lg], 0.035 * 1.01);
  EXPECT_DOUBLE_EQ(m->geom_size[3 * rg], 0.035);
  EXPECT_DOUBLE_EQ(m->body_pos[3 * lb + 1], 0.115);
  EXPECT_DOUBLE_EQ(sim->TrackWidth(), 0.230);
  EXPECT_DOUBLE_EQ(sim->LeftWheelRadius(), 0.035 * 1.01);
}

TEST(SimulationLoad, CameraMountHeightAndPitch) {
  SimulationOptions o;
  o.scene_file = SourcePath("scenes/empty.xml");
  o.camera_height_m = 0.6;
  o.camera_pitch_deg = 10.0;
  std::string error;
  auto sim = Simulation::Load(o, &error);
  ASSERT_TRUE(sim) << error;
  double p[3], r[9];
  sim->CameraInBase(p, r);
  EXPECT_DOUBLE_EQ(p[2], 0.6);
  const double a = 10.0 * M_PI / 180.0;
  // Optical z (forward) = column 2: pitched down by 10 degrees.
  EXPECT_NEAR(r[2], std::cos(a), 1e-12);
  EXPECT_NEAR(r[5], 0.0, 1e-12);
  EXPECT_NEAR(r[8], -std::sin(a), 1e-12);
  // Optical x (right) = -y of the base; optical y (down) = (-sin a, 0, -cos a).
  EXPECT_NEAR(r[3], -1.0, 1e-12);
  EXPECT_NEAR(r[1], -std::sin(a), 1e-12);
  EXPECT_NEAR(r[7], -std::cos(a), 1e-12);
}

TEST(SimulationLoad, DefaultCameraIsLevelAt045) {
  SimulationOptions o;
  o.scene_file = SourcePath("scenes/empty.xml");
  std::string error;
  auto sim = Simulation::Load(o, &error);
  ASSERT_TRUE(sim) << error;
  double p[3], r[9];
  sim->CameraInBase(p, r);
  EXPECT_DOUBLE_EQ(p[2], 0.45);
  const double expected[9] = {0, 0, 1, -1, 0, 0, 0, -1, 0};
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(r[i], expected[i], 1e-12) << i;
  EXPECT_NEAR(sim->model()->cam_fovy[sim->camera_id()], 45.0, 1e-12);
}

// Every shipped scene: loads, the robot starts clear of the furniture (its only contacts are with
// the floor after settling), nothing moves by itself, and at most 7 lights (OpenGL's fixed pipeline
// has 8 and MuJoCo's headlight takes one; more makes the renderer fail).
TEST(SimulationScenes, ShippedScenesLoadAndStartClear) {
  for (const char* scene : {"empty", "restaurant", "corridor_loop", "office"}) {
    SimulationOptions o;
    o.scene_file = SourcePath(std::string("scenes/") + scene + ".xml");
    std::string error;
    auto sim = Simulation::Load(o, &error);
    ASSERT_TRUE(sim) << error;
    const mjModel* m = sim->model();
    EXPECT_LE(m->nlight, 7) << scene;
    const slam::Pose2 start = sim->TruePose();
    for (int i = 0; i < 250; ++i) sim->Step();  // 0.5 s at rest
    const mjData* d = sim->data();
    for (int c = 0; c < d->ncon; ++c) {
      const int floor = mj_name2id(m, mjOBJ_GEOM, "floor");
      EXPECT_TRUE(d->contact[c].geom1 == floor || d->contact[c].geom2 == floor)
          << scene << ": contact between geoms " << d->contact[c].geom1 << " and "
          << d->contact[c].geom2;
    }
    const slam::Pose2 rest = sim->TruePose();
    EXPECT_NEAR(rest.x, start.x, 1e-4) << scene;
    EXPECT_NEAR(rest.y, start.y, 1e-4) << scene;
    EXPECT_EQ(sim->WarningCount(), 0) << scene;
  }
}

TEST(SimulationClock, StepsAdvanceIntegerNanoseconds) {
  SimulationOptions o;
  o.scene_file = SourcePath("scenes/empty.xml");
  std::string error;
  auto sim = Simulation::Load(o, &error);
  ASSERT_TRUE(sim) << error;
  EXPECT_EQ(sim->TimestepNs(), 2'000'000);
  for (int i = 0; i < 500; ++i) sim->Step();
  EXPECT_EQ(sim->NowNs(), 1'000'000'000);
}

TEST(SimulationMove, UnknownAndStaticBodiesAreErrors) {
  SimulationOptions o;
  o.scene_file = SourcePath("scenes/empty.xml");
  std::string error;
  auto sim = Simulation::Load(o, &error);
  ASSERT_TRUE(sim) << error;
  EXPECT_FALSE(sim->MoveBody("nobody", 0, 0, 0, &error));
  EXPECT_NE(error.find("'nobody'"), std::string::npos) << error;
  EXPECT_FALSE(sim->MoveBody("wheel_left", 0, 0, 0, &error));
  EXPECT_NE(error.find("neither a mocap body nor a free body"), std::string::npos) << error;
}

}  // namespace
}  // namespace testbed::sim
