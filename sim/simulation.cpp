#include "sim/simulation.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <thread>

namespace testbed::sim {
namespace {

std::int64_t WallNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

double YawOfQuat(const mjtNum* q) {  // MuJoCo quaternion order: w, x, y, z
  return std::atan2(2.0 * (q[0] * q[3] + q[1] * q[2]), 1.0 - 2.0 * (q[2] * q[2] + q[3] * q[3]));
}

void QuatOfYaw(double yaw, mjtNum* q) {
  q[0] = std::cos(0.5 * yaw);
  q[1] = 0.0;
  q[2] = 0.0;
  q[3] = std::sin(0.5 * yaw);
}

}  // namespace

std::unique_ptr<Simulation> Simulation::Load(const SimulationOptions& options, std::string* error) {
  std::unique_ptr<Simulation> sim(new Simulation());
  if (!sim->Init(options, error)) return nullptr;
  return sim;
}

Simulation::~Simulation() {
  if (data_) mj_deleteData(data_);
  if (model_) mj_deleteModel(model_);
}

// The robot's bodies, joints, actuators and camera in the loaded model (models/service_robot.xml).
bool Simulation::FindRobot(std::string* error) {
  const std::string& file = options_.scene_file;
  auto id = [&](int type, const char* name) { return mj_name2id(model_, type, name); };
  auto missing = [&](const char* what) {
    *error = "MJCF scene '" + file + "' lacks the robot's " + what +
             " (scenes include ../models/service_robot.xml)";
    return false;
  };
  base_body_ = id(mjOBJ_BODY, "base");
  if (base_body_ < 0) return missing("body 'base'");
  const int base_joint = id(mjOBJ_JOINT, "base_free");
  if (base_joint < 0 || model_->jnt_type[base_joint] != mjJNT_FREE ||
      model_->jnt_bodyid[base_joint] != base_body_) {
    return missing("free joint 'base_free' on body 'base'");
  }
  base_qpos_ = model_->jnt_qposadr[base_joint];
  base_qvel_ = model_->jnt_dofadr[base_joint];
  const int lj = id(mjOBJ_JOINT, "wheel_left_joint"), rj = id(mjOBJ_JOINT, "wheel_right_joint");
  if (lj < 0 || rj < 0 || model_->jnt_type[lj] != mjJNT_HINGE ||
      model_->jnt_type[rj] != mjJNT_HINGE) {
    return missing("hinge joints 'wheel_left_joint' and 'wheel_right_joint'");
  }
  left_qpos_ = model_->jnt_qposadr[lj];
  right_qpos_ = model_->jnt_qposadr[rj];
  left_act_ = id(mjOBJ_ACTUATOR, "wheel_left_motor");
  right_act_ = id(mjOBJ_ACTUATOR, "wheel_right_motor");
  if (left_act_ < 0 || right_act_ < 0) return missing("actuators 'wheel_*_motor'");
  camera_id_ = id(mjOBJ_CAMERA, options_.camera_name.c_str());
  if (camera_id_ < 0 || model_->cam_bodyid[camera_id_] != base_body_) {
    return missing(("camera '" + options_.camera_name + "' on body 'base'").c_str());
  }

  return true;
}

bool Simulation::Init(const SimulationOptions& options, std::string* error) {
  options_ = options;
  const std::string& file = options.scene_file;
  if (file.empty()) {
    *error = "no MJCF scene given";
    return false;
  }
  if (FILE* f = std::fopen(file.c_str(), "rb")) {
    std::fclose(f);
  } else {
    *error = "cannot open MJCF scene '" + file + "': " + std::strerror(errno);
    return false;
  }
  char message[1024] = "";
  model_ = mj_loadXML(file.c_str(), nullptr, message, sizeof(message));
  if (!model_) {
    std::string text = message;
    while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
    *error = "MJCF scene '" + file + "' failed to load: " + (text.empty() ? "unknown error" : text);
    return false;
  }
  if (!FindRobot(error)) return false;

  // The wheels and casters collide on layer 2 only (models/service_robot.xml): without a floor on
  // that layer the robot would fall through it.
  bool has_floor = false;
  for (int g = 0; g < model_->ngeom; ++g) {
    has_floor |= model_->geom_bodyid[g] == 0 && model_->geom_type[g] == mjGEOM_PLANE &&
                 (model_->geom_contype[g] & 2) && (model_->geom_conaffinity[g] & 2);
  }
  if (!has_floor) {
    *error = "MJCF scene '" + file +
             "' has no floor plane on the wheels' collision layer: give the floor geom "
             "contype=\"3\" conaffinity=\"3\" (see models/service_robot.xml)";
    return false;
  }

  timestep_ns_ = std::llround(model_->opt.timestep * 1e9);
  if (timestep_ns_ <= 0) {
    *error = "MJCF scene '" + file + "': timestep must be positive";
    return false;
  }
  model_->opt.timestep = static_cast<double>(timestep_ns_) * 1e-9;  // exact on the ns clock

  if (!ApplyProfile(error) || !ApplyCameraMount(error)) return false;
  data_ = mj_makeData(model_);
  if (!data_) {
    *error = "MJCF scene '" + file + "': MuJoCo could not allocate its data";
    return false;
  }
  mj_setConst(model_, data_);  // body positions changed: refresh the qpos0-dependent constants
  mj_forward(model_, data_);
  double x = 0, y = 0, yaw = 0;
  if (SceneStartPose(&x, &y, &yaw)) SetBasePose(x, y, yaw);
  return true;
}

// The profile sizes the wheels and the track of the one robot model: the wheel bodies sit at
// y = +-L/2 and z = r (the base origin is on the floor), the wheel spheres (collision) and
// cylinders (visual) get radius r. Inertias stay as compiled (the gearbox armature dominates the
// wheels' rotational inertia).
bool Simulation::ApplyProfile(std::string* error) {
  const RobotProfile& p = options_.profile;
  if (!(p.wheel_radius_m > 0) || !(p.track_width_m > 0) || !(options_.left_radius_scale > 0) ||
      !(options_.right_radius_scale > 0) || !(options_.track_scale > 0)) {
    *error =
        "robot profile '" + p.name + "': wheel radius, track and their scales must be positive";
    return false;
  }
  left_radius_ = p.wheel_radius_m * options_.left_radius_scale;
  right_radius_ = p.wheel_radius_m * options_.right_radius_scale;
  track_ = p.track_width_m * options_.track_scale;
  struct Wheel {
    const char* body;
    const char* geom;
    const char* visual;
    double y, r;
  };
  for (const Wheel& w :
       {Wheel{"wheel_left", "wheel_left_geom", "wheel_left_visual", 0.5 * track_, left_radius_},
        Wheel{"wheel_right", "wheel_right_geom", "wheel_right_visual", -0.5 * track_,
              right_radius_}}) {
    const int b = mj_name2id(model_, mjOBJ_BODY, w.body);
    const int g = mj_name2id(model_, mjOBJ_GEOM, w.geom);
    if (b < 0 || g < 0 || model_->geom_type[g] != mjGEOM_SPHERE || model_->geom_bodyid[g] != b) {
      *error = "MJCF scene '" + options_.scene_file + "' lacks body '" + w.body +
               "' with the sphere geom '" + w.geom + "'";
      return false;
    }
    model_->body_pos[3 * b + 0] = 0.0;
    model_->body_pos[3 * b + 1] = w.y;
    model_->body_pos[3 * b + 2] = w.r;
    model_->geom_size[3 * g + 0] = w.r;
    model_->geom_rbound[g] = w.r;
    if (options_.wheel_friction >= 0.0) model_->geom_friction[3 * g] = options_.wheel_friction;
    const int v = mj_name2id(model_, mjOBJ_GEOM, w.visual);  // optional, cosmetic
    if (v >= 0 && model_->geom_type[v] == mjGEOM_CYLINDER) {
      model_->geom_size[3 * v + 0] = w.r;
      model_->geom_rbound[v] = std::hypot(w.r, model_->geom_size[3 * v + 1]);
    }
  }
  return true;
}

bool Simulation::ApplyCameraMount(std::string* error) {
  if (options_.camera_height_m < 0.0 && options_.camera_pitch_deg == 0.0) return true;
  const double pitch = options_.camera_pitch_deg * M_PI / 180.0;
  if (std::fabs(pitch) >= 0.5 * M_PI) {
    *error = "camera pitch must be within (-90, 90) degrees";
    return false;
  }
  mjtNum* pos = model_->cam_pos + 3 * camera_id_;
  if (options_.camera_height_m >= 0.0) pos[2] = options_.camera_height_m;
  // MJCF camera axes in the base frame (columns): x right = -y_base, looking direction
  // d = (cos p, 0, -sin p) = -z_cam, y_cam = z_cam x x_cam (up, tilted).
  const double c = std::cos(pitch), s = std::sin(pitch);
  const mjtNum mat[9] = {0.0,  s,   -c,   //
                         -1.0, 0.0, 0.0,  //
                         0.0,  c,   s};
  mju_mat2Quat(model_->cam_quat + 4 * camera_id_, mat);
  return true;
}

void Simulation::SetBaseVelocity(double linear, double angular) {
  const RobotProfile& p = options_.profile;
  const double half = 0.5 * p.track_width_m;
  const double wl = std::fabs((linear - angular * half) / p.wheel_radius_m);
  const double wr = std::fabs((linear + angular * half) / p.wheel_radius_m);
  const double peak = std::max(wl, wr);
  const double k = peak > p.max_wheel_speed ? p.max_wheel_speed / peak : 1.0;
  target_v_ = linear * k;
  target_w_ = angular * k;
}

void Simulation::Step() {
  const RobotProfile& p = options_.profile;
  const double dt = model_->opt.timestep;
  auto ramp = [dt](double current, double target, double max_accel) {
    const double step = max_accel * dt;
    return current + std::clamp(target - current, -step, step);
  };
  ramp_v_ = ramp(ramp_v_, target_v_, p.max_linear_accel);
  ramp_w_ = ramp(ramp_w_, target_w_, p.max_angular_accel);
  // Differential-drive inverse kinematics with the nominal profile (what the firmware believes).
  const double half = 0.5 * p.track_width_m;
  data_->ctrl[left_act_] = (ramp_v_ - ramp_w_ * half) / p.wheel_radius_m;
  data_->ctrl[right_act_] = (ramp_v_ + ramp_w_ * half) / p.wheel_radius_m;
  mj_step(model_, data_);
  ++step_count_;
  if (options_.realtime) PaceToWallClock();
}

void Simulation::PaceToWallClock() {
  const std::int64_t now = WallNs();
  if (wall_start_ns_ < 0) wall_start_ns_ = now - NowNs();
  const std::int64_t ahead = NowNs() - (now - wall_start_ns_);
  if (ahead > 1000000) std::this_thread::sleep_for(std::chrono::nanoseconds(ahead));
}

void Simulation::UpdateKinematics() {
  mj_kinematics(model_, data_);
  mj_comPos(model_, data_);
  mj_camlight(model_, data_);
}

slam::Pose2 Simulation::TruePose() const {
  const mjtNum* q = data_->qpos + base_qpos_;
  return {q[0], q[1], slam::NormalizeAngle(YawOfQuat(q + 3))};
}

double Simulation::TrueYawRate() const { return data_->qvel[base_qvel_ + 5]; }  // body-frame z

double Simulation::LeftWheelAngle() const { return data_->qpos[left_qpos_]; }
double Simulation::RightWheelAngle() const { return data_->qpos[right_qpos_]; }

void Simulation::SetBasePose(double x, double y, double yaw) {
  mjtNum* q = data_->qpos + base_qpos_;
  q[0] = x;
  q[1] = y;
  q[2] = model_->qpos0[base_qpos_ + 2];
  QuatOfYaw(yaw, q + 3);
  for (int i = 0; i < 6; ++i) data_->qvel[base_qvel_ + i] = 0.0;
  mj_forward(model_, data_);
}

bool Simulation::SceneStartPose(double* x, double* y, double* yaw) const {
  const int n = mj_name2id(model_, mjOBJ_NUMERIC, "robot_start");
  if (n < 0 || model_->numeric_size[n] < 3) return false;
  const mjtNum* v = model_->numeric_data + model_->numeric_adr[n];
  *x = v[0];
  *y = v[1];
  *yaw = v[2];
  return true;
}

bool Simulation::IsMocapBody(const std::string& body) const {
  const int b = mj_name2id(model_, mjOBJ_BODY, body.c_str());
  return b >= 0 && model_->body_mocapid[b] >= 0;
}

bool Simulation::MoveBody(const std::string& body, double x, double y, double yaw,
                          std::string* error) {
  const int b = mj_name2id(model_, mjOBJ_BODY, body.c_str());
  if (b < 0) {
    *error = "no body '" + body + "' in scene '" + options_.scene_file + "'";
    return false;
  }
  if (const int mocap = model_->body_mocapid[b]; mocap >= 0) {
    data_->mocap_pos[3 * mocap + 0] = x;
    data_->mocap_pos[3 * mocap + 1] = y;
    QuatOfYaw(yaw, data_->mocap_quat + 4 * mocap);
    return true;
  }
  const int j = model_->body_jntadr[b];
  if (model_->body_jntnum[b] != 1 || model_->jnt_type[j] != mjJNT_FREE) {
    *error = "body '" + body + "' in scene '" + options_.scene_file +
             "' is neither a mocap body nor a free body";
    return false;
  }
  mjtNum* q = data_->qpos + model_->jnt_qposadr[j];
  q[0] = x;
  q[1] = y;
  QuatOfYaw(yaw, q + 3);
  for (int i = 0; i < 6; ++i) data_->qvel[model_->jnt_dofadr[j] + i] = 0.0;
  return true;
}

void Simulation::CameraInBase(double position[3], double rotation[9]) const {
  const mjtNum* p = model_->cam_pos + 3 * camera_id_;
  mjtNum m[9];
  mju_quat2Mat(m, model_->cam_quat + 4 * camera_id_);
  for (int i = 0; i < 3; ++i) {
    position[i] = p[i];
    // Optical frame: x = MJCF x (right), y = -MJCF y (down), z = -MJCF z (forward).
    rotation[3 * i + 0] = m[3 * i + 0];
    rotation[3 * i + 1] = -m[3 * i + 1];
    rotation[3 * i + 2] = -m[3 * i + 2];
  }
}

int Simulation::WarningCount() const {
  int n = 0;
  for (int i = 0; i < mjNWARNING; ++i) n += data_->warning[i].number;
  return n;
}

}  // namespace testbed::sim
