#include "sim/robot_profile.hpp"

#include "config/yaml_fields.hpp"

namespace testbed::sim {

bool LoadRobotProfile(const std::string& path, RobotProfile* out, std::string* error) {
  YAML::Node root;
  if (!config::LoadYamlFile(path, "robot profile", &root, error)) return false;
  RobotProfile p;
  config::YamlFields f(root, path, "");
  f.String("name", &p.name);
  f.PositiveDouble("wheel_radius_m", &p.wheel_radius_m);
  f.PositiveDouble("track_width_m", &p.track_width_m);
  f.PositiveDouble("ticks_per_rev", &p.ticks_per_rev);
  f.PositiveDouble("max_wheel_speed", &p.max_wheel_speed);
  f.PositiveDouble("max_linear_accel", &p.max_linear_accel);
  f.PositiveDouble("max_angular_accel", &p.max_angular_accel);
  if (!f.Finish()) {
    *error = f.error();
    return false;
  }
  *out = p;
  return true;
}

}  // namespace testbed::sim
