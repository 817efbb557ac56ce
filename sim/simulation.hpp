// The physics world: a MuJoCo scene with the service robot, a simulated clock in integer
// nanoseconds, base velocity commands turned into wheel servo set-points, and the robot's true
// state.
//
// Immutable model vs mutable data, as MuJoCo: the mjModel is built once (scene + robot profile) and
// is const afterwards; the mjData (state) changes with every step.
#pragma once

#include <mujoco/mujoco.h>

#include <cstdint>
#include <memory>
#include <string>

#include "sim/robot_profile.hpp"
#include "slam/pose2.hpp"

namespace testbed::sim {

struct SimulationOptions {
  std::string scene_file;  ///< MJCF scene including models/service_robot.xml
  RobotProfile profile;    ///< nominal geometry; the controller uses it, the wheels are built
                           ///< from it times the physical scales below
  double left_radius_scale = 1.0;     ///< physical / nominal left wheel radius
  double right_radius_scale = 1.0;    ///< physical / nominal right wheel radius
  double track_scale = 1.0;           ///< physical / nominal track width
  double wheel_friction = -1.0;       ///< tyre sliding friction coefficient; < 0: the MJCF's (1.2)
  std::string camera_name = "xtion";  ///< MJCF camera of the robot
  double camera_height_m = -1.0;      ///< m above the floor; < 0: keep the MJCF's
  double camera_pitch_deg = 0.0;  ///< deg, positive looks down (applied when camera_height_m >= 0
                                  ///< or pitch != 0)
  bool realtime = false;          ///< pace Step() to the wall clock
};

/// Owns one mjModel and one mjData. Not copyable; not thread-safe.
class Simulation {
 public:
  /// Loads the scene. A missing or malformed MJCF, a scene without the robot's named parts, or an
  /// impossible profile returns null with `*error` naming the file and MuJoCo's message.
  static std::unique_ptr<Simulation> Load(const SimulationOptions& options, std::string* error);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  const mjModel* model() const { return model_; }
  mjData* data() { return data_; }
  const mjData* data() const { return data_; }
  const SimulationOptions& options() const { return options_; }

  /// Simulated clock: nanoseconds since the start (step count x timestep).
  std::int64_t NowNs() const { return step_count_ * timestep_ns_; }
  std::int64_t TimestepNs() const { return timestep_ns_; }
  std::int64_t StepCount() const { return step_count_; }

  /// One physics step: ramps the commanded base velocity (profile acceleration limits), converts it
  /// to wheel speeds with the nominal profile, writes the servo set-points and integrates.
  void Step();

  /// Target base velocity (m/s forward, rad/s counter-clockwise); clamped so no wheel exceeds the
  /// profile's max_wheel_speed (the ratio v/w is kept).
  void SetBaseVelocity(double linear, double angular);

  /// Brings the position-dependent data (body, geom and camera poses) up to date with the current
  /// qpos without touching the dynamics state (call before rendering: after mj_step they lag a
  /// step).
  void UpdateKinematics();

  /// True base pose in the world frame (x, y, yaw of the base body).
  slam::Pose2 TruePose() const;
  /// True yaw rate (rad/s) about the base's +z axis (body frame: what a yaw gyro senses).
  double TrueYawRate() const;
  /// Wheel joint angles (rad, unwrapped; positive rolls the robot forward).
  double LeftWheelAngle() const;
  double RightWheelAngle() const;
  /// Physical wheel radii and track as built (profile x scales), metres.
  double LeftWheelRadius() const { return left_radius_; }
  double RightWheelRadius() const { return right_radius_; }
  double TrackWidth() const { return track_; }

  /// Places the robot at (x, y, yaw) on the floor at rest.
  void SetBasePose(double x, double y, double yaw);
  /// The scene's `robot_start` custom numeric (x, y, yaw), if present.
  bool SceneStartPose(double* x, double* y, double* yaw) const;

  /// Moves a mocap body or a free body (keeping its height) to (x, y) with heading yaw; a free body
  /// is put at rest. False (with *error) when the body does not exist or can't be moved.
  bool MoveBody(const std::string& body, double x, double y, double yaw, std::string* error);
  /// True when `body` exists and is a mocap body.
  bool IsMocapBody(const std::string& body) const;

  int camera_id() const { return camera_id_; }
  /// Camera optical frame (+z forward, +x right, +y down) in the base frame: position (m) and
  /// row-major rotation (columns = optical axes in base coordinates).
  void CameraInBase(double position[3], double rotation[9]) const;

  /// Number of MuJoCo warnings raised so far (e.g. bad accelerations); 0 in a healthy run.
  int WarningCount() const;

 private:
  Simulation() = default;
  bool Init(const SimulationOptions& options, std::string* error);
  bool FindRobot(std::string* error);  // Init's step: the robot's ids in the model
  bool ApplyProfile(std::string* error);
  bool ApplyCameraMount(std::string* error);
  void PaceToWallClock();

  SimulationOptions options_;
  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  std::int64_t timestep_ns_ = 0;
  std::int64_t step_count_ = 0;
  int base_body_ = -1, base_qpos_ = -1, base_qvel_ = -1;
  int left_qpos_ = -1, right_qpos_ = -1;
  int left_act_ = -1, right_act_ = -1;
  int camera_id_ = -1;
  double left_radius_ = 0.0, right_radius_ = 0.0, track_ = 0.0;
  double target_v_ = 0.0, target_w_ = 0.0;  // commanded
  double ramp_v_ = 0.0, ramp_w_ = 0.0;      // after the acceleration ramp
  std::int64_t wall_start_ns_ = -1;         // realtime pacing origin
};

}  // namespace testbed::sim
