// The simulated robot as HAL devices: a Clock, a DepthCamera (with color), a Base and a Gyro over
// one shared MuJoCo simulation. The mapping code cannot tell them from real devices.
//
// Time: DepthCamera::Read advances the simulation to the next frame time (30 Hz by default),
// producing the encoder and gyro samples on the way; Base::ReadEncoders and Gyro::Read only drain
// what has been produced (they never advance time). A consumer without a camera (e.g. the Kobuki
// emulator) advances time with SimRobot::AdvanceTo.
//
// Driving: with a scenario route the built-in route follower commands the base; the first
// Base::SetVelocity call takes over (manual driving) and the route follower stops. When the
// scenario's duration is over, DepthCamera::Read returns ReadStatus::kEndOfStream.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hal/devices.hpp"
#include "sim/render/depth_noise.hpp"
#include "sim/robot_profile.hpp"
#include "sim/scenario.hpp"
#include "sim/sensor_models.hpp"
#include "slam/sensor_data.hpp"

namespace testbed::sim {

/// The simulated Xtion PRO LIVE. Intrinsics follow from the MJCF camera (fovy 45 deg, square
/// pixels: 58 x 45 deg at 4:3) and the resolution.
struct SimCameraOptions {
  std::string camera_name = "xtion";  ///< MJCF <camera> name in the robot model
  int width = 640;                    ///< px: 640x480 or 320x240
  int height = 480;                   ///< px
  double rate_hz = 30.0;              ///< Hz, frame rate
  bool render = true;  ///< false: no images (depth_m stays empty), e.g. physics-only runs
  /// Xtion error model on the rendered depth (sim/render/depth_noise.hpp: axial noise, disparity
  /// quantisation, range 0.8-3.5 m, projector shadow, edges, grazing incidence, dropout; each
  /// effect switchable in `noise`). false: the clean rendered geometry.
  bool depth_noise = true;
  DepthNoiseOptions noise;
  /// > 0: deliver only this many depth rows centred on the optical centre (rows [(height - n) / 2,
  /// (height + n) / 2)), e.g. what a row-mode virtual scan needs; the depth frame is then a
  /// width x n pinhole image whose cy is shifted by the first row, and it costs a fraction of a
  /// full frame. A read that asks for color still renders the full frame (color stays full-size;
  /// the depth is cropped). 0: full frames.
  int band_rows = 0;
  double height_m = -1.0;  ///< m, optical centre above the floor; < 0: as in the MJCF (0.45)
  double pitch_deg = 0.0;  ///< deg, camera pitch, positive looks down; 0: level
};

struct SimRobotOptions {
  /// MJCF scene (e.g. scenes/restaurant.xml). Ignored when `scenario_file` is given (the scenario
  /// names its scene).
  std::string scene_file;
  /// Scenario YAML (e.g. scenarios/restaurant_loop.yaml); empty: no route, no people, no faults.
  std::string scenario_file;
  /// Robot profile YAML (e.g. models/profiles/kobuki.yaml); empty: the scenario's profile, else the
  /// built-in default profile (RobotProfile{}).
  std::string profile_file;
  std::uint64_t seed = 1;  ///< seeds every random draw (same seed: bit-identical data)
  bool realtime = false;   ///< pace the simulation to the wall clock (driving it live)
  /// Tyre sliding friction coefficient (the wheels' priority contact wins over the floor's); < 0:
  /// the MJCF's 1.2. Low values (e.g. 0.05) make the wheels slip when the base accelerates or
  /// turns, so the contact physics, not a scripted fault, corrupts the odometry.
  double wheel_friction = -1.0;
  SimCameraOptions camera;
  EncoderOptions encoders;
  GyroOptions gyro;
};

/// Fixed geometry of the simulated robot, in the base frame (x forward, y left, z up; origin on the
/// floor between the wheel contact points). Nominal values, i.e. what a robot file would state.
struct SimRobotGeometry {
  RobotProfile profile;  ///< nominal wheel radius, track width, ticks per revolution
  /// Camera optical frame (+z forward, +x right, +y down) in the base frame: position (m) and
  /// rotation matrix (row-major, columns = optical axes expressed in the base frame).
  double camera_position[3] = {0.0, 0.0, 0.0};
  double camera_rotation[9] = {0, 0, 1, -1, 0, 0, 0, -1, 0};
};

class Simulation;
class SimRobotImpl;

/// The devices of one simulated robot. Not thread-safe: use the devices from one thread.
class SimRobot {
 public:
  ~SimRobot();
  SimRobot(const SimRobot&) = delete;
  SimRobot& operator=(const SimRobot&) = delete;

  hal::Clock& clock();
  hal::DepthCamera& camera();
  hal::Base& base();
  hal::Gyro& gyro();

  const SimRobotGeometry& geometry() const;
  /// Advances the simulation to the first physics step at or after `until_ns` (sensor samples are
  /// produced on the way). Returns false once the scenario's duration is over.
  bool AdvanceTo(std::int64_t until_ns);
  /// True base pose in the world frame now.
  slam::Pose2 TruePose() const;
  /// Ground truth: the true base pose at every sensor timestamp so far (camera, encoders, gyro),
  /// ordered by stamp, one entry per distinct stamp.
  const std::vector<slam::StampedPose>& GroundTruth() const;
  /// Scenario end time in ns (INT64_MAX without a scenario duration).
  std::int64_t EndNs() const;
  /// Why the scenario cannot go on (stuck robot, route time limit: ScenarioRunner::failure());
  /// empty while it runs fine. Once set, AdvanceTo returns false and the camera reports kError.
  std::string Failure() const;
  /// Counters for summaries.
  struct Stats {
    std::int64_t physics_steps = 0;
    std::int64_t frames = 0;          ///< depth frames delivered
    std::int64_t frames_dropped = 0;  ///< frames suppressed by a camera_drop fault
    std::int64_t encoder_samples = 0;
    std::int64_t gyro_samples = 0;
    int waypoints_reached = 0;
    bool route_done = false;
  };
  Stats stats() const;

  /// The underlying simulation (tests, tools). Owned by the SimRobot.
  Simulation& simulation();

 private:
  friend std::unique_ptr<SimRobot> MakeSimRobot(const SimRobotOptions&, std::string*);
  explicit SimRobot(std::unique_ptr<SimRobotImpl> impl);
  std::unique_ptr<SimRobotImpl> impl_;
};

/// Builds the simulated robot. On failure (missing or malformed MJCF, scenario or profile, unknown
/// camera) returns null and sets `*error` to a message naming the file and the problem.
std::unique_ptr<SimRobot> MakeSimRobot(const SimRobotOptions& options, std::string* error);

}  // namespace testbed::sim
