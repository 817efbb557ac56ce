#include "sim/sim_config.hpp"

#include "config/yaml_fields.hpp"
#include "hal/file_paths.hpp"
#include "sim/error_presets.hpp"

namespace testbed::sim {
namespace {

using config::YamlFields;

bool Done(YamlFields& f, std::string* error) {
  if (f.Finish()) return true;
  *error = f.error();
  return false;
}

bool ParseNoise(const YAML::Node& node, const std::string& file, const std::string& path,
                DepthNoiseOptions* n, std::string* error) {
  YamlFields f(node, file, path);
  f.Bool("axial_noise", &n->axial_noise);
  f.NonNegativeDouble("axial_sigma_coeff", &n->axial_sigma_coeff);
  f.Bool("quantisation", &n->quantisation);
  f.PositiveDouble("focal_px", &n->focal_px);
  f.PositiveDouble("baseline_m", &n->baseline_m);
  f.PositiveDouble("subpixel_steps", &n->subpixel_steps);
  f.Bool("range_limits", &n->range_limits);
  f.NonNegativeDouble("min_range_m", &n->min_range_m);
  f.PositiveDouble("max_range_m", &n->max_range_m);
  f.Bool("projector_shadow", &n->projector_shadow);
  f.Bool("edge_dropout", &n->edge_dropout);
  f.PositiveDouble("edge_jump_ratio", &n->edge_jump_ratio);
  f.Int("edge_radius_px", &n->edge_radius_px);
  f.Bool("grazing_dropout", &n->grazing_dropout);
  f.PositiveDouble("max_incidence_deg", &n->max_incidence_deg);
  f.Bool("random_dropout", &n->random_dropout);
  f.NonNegativeDouble("dropout_probability", &n->dropout_probability);
  if (!Done(f, error)) return false;
  if (const std::string bad = ValidateDepthNoiseOptions(*n); !bad.empty()) {
    *error = config::WhereOf(file, path, node) + ": " + bad;
    return false;
  }
  return true;
}

bool ParseCamera(const YAML::Node& node, const std::string& file, const std::string& path,
                 SimCameraOptions* c, std::string* error) {
  YamlFields f(node, file, path);
  f.String("camera_name", &c->camera_name);
  f.Int("width", &c->width);
  f.Int("height", &c->height);
  f.PositiveDouble("rate_hz", &c->rate_hz);
  f.Bool("render", &c->render);
  f.Bool("depth_noise", &c->depth_noise);
  f.Int("band_rows", &c->band_rows);
  f.Double("height_m", &c->height_m);
  f.Double("pitch_deg", &c->pitch_deg);
  const YAML::Node noise = f.Node("noise");
  if (f.ok() && !((c->width == 640 && c->height == 480) || (c->width == 320 && c->height == 240))) {
    f.Fail("width", "and height must be 640x480 or 320x240");
  }
  if (f.ok() && (c->band_rows < 0 || c->band_rows > c->height)) {
    f.Fail("band_rows", "must be within 0 and the image height");
  }
  if (!Done(f, error)) return false;
  return !noise || ParseNoise(noise, file, f.PathOf("noise"), &c->noise, error);
}

bool ParseEncoders(const YAML::Node& node, const std::string& file, const std::string& path,
                   EncoderOptions* e, std::string* error) {
  YamlFields f(node, file, path);
  f.PositiveDouble("rate_hz", &e->rate_hz);
  f.PositiveDouble("left_radius_scale", &e->left_radius_scale);
  f.PositiveDouble("right_radius_scale", &e->right_radius_scale);
  f.PositiveDouble("track_scale", &e->track_scale);
  f.NonNegativeDouble("tick_noise_fraction", &e->tick_noise_fraction);
  return Done(f, error);
}

bool ParseGyro(const YAML::Node& node, const std::string& file, const std::string& path,
               GyroOptions* g, std::string* error) {
  YamlFields f(node, file, path);
  f.PositiveDouble("rate_hz", &g->rate_hz);
  f.NonNegativeDouble("noise_density", &g->noise_density);
  f.Double("initial_bias", &g->initial_bias);
  f.NonNegativeDouble("bias_walk", &g->bias_walk);
  f.Double("scale_error", &g->scale_error);
  f.Bool("integrate_angle", &g->integrate_angle);
  if (f.ok() && !(g->scale_error > -1.0)) f.Fail("scale_error", "must be greater than -1");
  return Done(f, error);
}

}  // namespace

bool ParseSimRobotOptions(const YAML::Node& node, const std::string& file,
                          const std::string& base_dir, SimRobotOptions* out, std::string* error) {
  SimRobotOptions o = *out;
  YamlFields f(node, file, "sim");
  f.String("scene", &o.scene_file);
  f.String("scenario", &o.scenario_file);
  f.String("profile", &o.profile_file);
  unsigned long long seed = o.seed;
  f.Uint64("seed", &seed);
  f.Bool("realtime", &o.realtime);
  f.Double("wheel_friction", &o.wheel_friction);
  std::string errors = "realistic";
  f.String("errors", &errors);
  ErrorPreset preset = ErrorPreset::kRealistic;
  if (f.ok() && !ParseErrorPreset(errors, &preset))
    f.Fail("errors", "must be ideal, realistic or harsh, not '" + errors + "'");
  const YAML::Node camera = f.Node("camera");
  const YAML::Node encoders = f.Node("encoders");
  const YAML::Node gyro = f.Node("gyro");
  if (!Done(f, error)) return false;
  // The preset first: the sections' keys then override single fields.
  ApplyErrorPreset(preset, &o);
  if (camera && !ParseCamera(camera, file, f.PathOf("camera"), &o.camera, error)) return false;
  if (encoders && !ParseEncoders(encoders, file, f.PathOf("encoders"), &o.encoders, error))
    return false;
  if (gyro && !ParseGyro(gyro, file, f.PathOf("gyro"), &o.gyro, error)) return false;
  o.seed = seed;
  if (node["scene"]) o.scene_file = hal::ResolvePath(base_dir, o.scene_file);
  if (node["scenario"]) o.scenario_file = hal::ResolvePath(base_dir, o.scenario_file);
  if (node["profile"]) o.profile_file = hal::ResolvePath(base_dir, o.profile_file);
  if (o.scene_file.empty() && o.scenario_file.empty()) {
    *error = config::WhereOf(file, "sim", node) + ": needs a 'scene' or a 'scenario'";
    return false;
  }
  *out = o;
  return true;
}

}  // namespace testbed::sim
