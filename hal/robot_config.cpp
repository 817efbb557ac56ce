#include "hal/robot_config.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <functional>
#include <map>
#include <set>

#include "config/yaml_fields.hpp"
#include "hal/file_paths.hpp"
#include "hal/options_text.hpp"
#include "hal/robot_config_rules.hpp"
#include "hal/sim_section.hpp"
#include "hal/text_number.hpp"
#include "slam/rbpf_profiles.hpp"

namespace testbed::hal {
namespace {

bool ParseBackend(const ConfigEntry& e, const std::string& device, Backend* out,
                  std::string* error) {
  const std::map<std::string, std::set<std::string>> allowed = {
      {"camera", {"sim", "openni2", "replay"}},
      {"base", {"sim", "kobuki", "replay"}},
      {"gyro", {"sim", "kobuki", "replay", "none"}}};
  const auto& names = allowed.at(device);
  if (!names.count(e.value)) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    return FailAt(e, "unknown backend '" + e.value + "' (expected one of: " + list + ")", error);
  }
  *out = e.value == "sim"       ? Backend::kSim
         : e.value == "openni2" ? Backend::kOpenNi2
         : e.value == "kobuki"  ? Backend::kKobuki
         : e.value == "replay"  ? Backend::kReplay
                                : Backend::kNone;
  return true;
}

// Setters of the typed sections, by key relative to the section.
using Setter = std::function<bool(const ConfigEntry&, std::string*)>;

std::map<std::string, Setter> TypedSetters(RobotConfig* c, std::set<std::string>* geometry_keys) {
  std::map<std::string, Setter> s;
  const auto number = [&s, geometry_keys](const std::string& key, double* field, bool geometry) {
    s[key] = [field, geometry_keys, key, geometry](const ConfigEntry& e, std::string* error) {
      if (geometry) geometry_keys->insert(key);
      return ReadDouble(e, field, error);
    };
  };
  const auto integer = [&s](const std::string& key, int* field) {
    s[key] = [field](const ConfigEntry& e, std::string* error) { return ReadInt(e, field, error); };
  };
  number("geometry.wheel_radius", &c->geometry.wheels.wheel_radius, true);
  number("geometry.track_width", &c->geometry.wheels.track_width, true);
  number("geometry.ticks_per_revolution", &c->geometry.wheels.ticks_per_revolution, true);
  number("geometry.camera.x", &c->geometry.camera.x, true);
  number("geometry.camera.y", &c->geometry.camera.y, true);
  number("geometry.camera.z", &c->geometry.camera.z, true);
  number("geometry.camera.roll", &c->geometry.camera.roll, true);
  number("geometry.camera.pitch", &c->geometry.camera.pitch, true);
  number("geometry.camera.yaw", &c->geometry.camera.yaw, true);
  s["scan.mode"] = [c](const ConfigEntry& e, std::string* error) {
    return ParseScanMode(e.value, &c->scan.mode) ||
           FailAt(e, "expected 'band' or 'row', got '" + e.value + "'", error);
  };
  integer("scan.beams", &c->scan.beams);
  number("scan.range_min", &c->scan.range_min, false);
  number("scan.range_max", &c->scan.range_max, false);
  integer("scan.scan_height", &c->scan.scan_height);
  number("scan.band_min_z", &c->scan.band_min_z, false);
  number("scan.band_max_z", &c->scan.band_max_z, false);
  integer("scan.band_row_step", &c->scan.band_row_step);
  number("scan.surface_window", &c->scan.surface_window, false);
  s["odometry.use_gyro"] = [c](const ConfigEntry& e, std::string* error) {
    return ReadBool(e, &c->odometry.use_gyro, error);
  };
  s["odometry.gyro_source"] = [c](const ConfigEntry& e, std::string* error) {
    return ParseGyroSource(e.value, &c->odometry.gyro_source) ||
           FailAt(e, "expected auto, rate or angle, got '" + e.value + "'", error);
  };
  number("odometry.gyro_scale", &c->odometry.gyro_scale, false);
  number("odometry.gyro_bias", &c->odometry.gyro_bias, false);
  number("odometry.gyro_max_gap", &c->odometry.gyro_max_gap, false);
  number("odometry.max_wheel_speed", &c->odometry.max_wheel_speed, false);
  s["replay.format"] = [c](const ConfigEntry& e, std::string* error) {
    if (e.value == "auto") {
      c->replay.format = ReplayFormat::kAuto;
    } else if (e.value == "recording") {
      c->replay.format = ReplayFormat::kRecording;
    } else if (e.value == "carmen") {
      c->replay.format = ReplayFormat::kCarmen;
    } else {
      return FailAt(e, "expected auto, recording or carmen, got '" + e.value + "'", error);
    }
    return true;
  };
  s["replay.file"] = [c](const ConfigEntry& e, std::string* error) {
    if (e.value.empty()) return FailAt(e, "expected a file name", error);
    c->replay.file = e;
    return true;
  };
  s["replay.flaser_max_range"] = [c](const ConfigEntry& e, std::string* error) {
    double v = 0.0;
    if (!ReadDouble(e, &v, error)) return false;
    if (!(v > 0.0)) return FailAt(e, "expected metres > 0, got '" + e.value + "'", error);
    c->replay.flaser_max_range = v;
    return true;
  };
  s["replay.ground_truth"] = [c](const ConfigEntry& e, std::string* error) {
    if (e.value.empty()) return FailAt(e, "expected a trajectory file name", error);
    c->replay.ground_truth = e;
    return true;
  };
  s["name"] = [c](const ConfigEntry& e, std::string*) {
    c->name = e.value;
    return true;
  };
  return s;
}

// Whether two keys are one SLAM option under two names ("slam.srr", "slam.alpha_trans_from_trans").
bool SameSlamOption(const std::string& a, const std::string& b) {
  if (a.rfind("slam.", 0) != 0 || b.rfind("slam.", 0) != 0) return false;
  const std::string option = CanonicalRbpfOptionName(a.substr(5));
  return !option.empty() && option == CanonicalRbpfOptionName(b.substr(5));
}

// `--set section.key=value` overrides on top of the file's entries (a key without a section is a
// slam key); sim.* keys go into the simulation's node, creating sections on the way.
bool ApplyOverrides(const std::vector<std::string>& overrides, RobotConfig* config,
                    std::vector<ConfigEntry>* entries, std::string* error) {
  RobotConfig& c = *config;
  const std::string& path = c.path;
  std::set<std::string> override_keys;
  for (const std::string& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0) {
      *error = "--set " + o + ": expected KEY=VALUE";
      return false;
    }
    std::string key = o.substr(0, eq);
    if (key.find('.') == std::string::npos) key = "slam." + key;
    if (!override_keys.insert(key).second) {
      *error = "--set " + o + ": key '" + key + "' given twice";
      return false;
    }
    ConfigEntry e{key, o.substr(eq + 1), "--set", 0, ""};
    if (key.rfind("sim.", 0) == 0) {
      // Into the simulation's node, creating sections on the way.
      if (!c.has_sim) {
        c.has_sim = true;
        c.sim = std::make_shared<SimSection>();
        c.sim->node = YAML::Node(YAML::NodeType::Map);
        c.sim_base_dir = ParentDirectory(path);
      }
      std::vector<std::string> parts;
      for (size_t start = 4, dot; start <= key.size(); start = dot + 1) {
        dot = key.find('.', start);
        if (dot == std::string::npos) dot = key.size();
        parts.push_back(key.substr(start, dot - start));
      }
      YAML::Node node = c.sim->node;
      for (size_t i = 0; i + 1 < parts.size(); ++i) {
        if (!node[parts[i]] || !node[parts[i]].IsMap())
          node[parts[i]] = YAML::Node(YAML::NodeType::Map);
        node.reset(node[parts[i]]);
      }
      // Paths given on the command line are the user's: relative to the working directory.
      const std::string& name = parts.back();
      const bool path_key =
          parts.size() == 1 && (name == "scene" || name == "scenario" || name == "profile");
      node[name] = path_key && !e.value.empty()
                       ? std::filesystem::absolute(e.value).lexically_normal().string()
                       : e.value;
      e.value = "<section>";
      e.key = "sim";
    }
    bool replaced = false;
    for (ConfigEntry& old : *entries) {
      if (old.key == e.key || SameSlamOption(old.key, e.key)) {
        old = e;  // an override of an option replaces it under any of its names (srr, alpha_...)
        replaced = true;
      }
    }
    if (!replaced) entries->push_back(e);
  }

  return true;
}

// Every entry into its field (typed setters, device sections, slam options); the keys of the
// geometry given and the sections used, for the rules after.
bool ApplyEntries(const std::vector<ConfigEntry>& entries, RobotConfig* config,
                  std::set<std::string>* geometry_keys, std::set<std::string>* sections_used,
                  std::string* error) {
  RobotConfig& c = *config;
  // A named profile first (slam/rbpf_profiles.hpp), whatever its place: the other slam keys go
  // on top of it.
  for (const ConfigEntry& e : entries) {
    if (e.key != "slam.profile") continue;
    if (!slam::RbpfProfile(e.value, &c.slam)) {
      std::string names;
      for (const std::string& n : slam::RbpfProfileNames())
        names += (names.empty() ? "" : ", ") + n;
      return FailAt(e, "unknown SLAM profile '" + e.value + "' (profiles: " + names + ")", error);
    }
  }
  // An option under two names (srr and alpha_trans_from_trans): which one would win is file order.
  std::vector<const ConfigEntry*> slam_entries;
  std::vector<std::string> slam_keys;
  for (const ConfigEntry& e : entries) {
    if (e.key.rfind("slam.", 0) != 0) continue;
    slam_entries.push_back(&e);
    slam_keys.push_back(e.Name());
  }
  std::string why;
  std::size_t second = 0;
  if (!CheckNoAliasConflict(slam_keys, &why, &second))
    return FailAt(*slam_entries[second], why, error);
  const auto setters = TypedSetters(&c, geometry_keys);
  for (const ConfigEntry& e : entries) {
    const std::string section = e.key.substr(0, e.key.find('.'));
    const std::string rest = e.key.size() > section.size() ? e.key.substr(section.size() + 1) : "";
    sections_used->insert(section);
    if (const auto it = setters.find(e.key); it != setters.end()) {
      if (!it->second(e, error)) return false;
    } else if (section == "camera" || section == "base" || section == "gyro") {
      DeviceConfig& d = section == "camera" ? c.camera : section == "base" ? c.base : c.gyro;
      if (rest == "backend") {
        if (!ParseBackend(e, section, &d.backend, error)) return false;
        d.backend_entry = e;
      } else if (!rest.empty()) {
        d.entries.push_back(e);
      } else {
        return FailAt(e, "expected a section with a 'backend' key", error);
      }
    } else if (e.key == "sim") {
      // kept as c.sim
    } else if (e.key == "slam.profile") {
      // applied above
    } else if (section == "slam" && !rest.empty()) {
      std::string why;
      if (!SetRbpfOption(rest, e.value, &c.slam, &why)) return FailAt(e, why, error);
    } else {
      // A known section: name its keys (the setters' keys under "section."); else the sections.
      std::string keys;
      for (const auto& [key, setter] : setters) {
        if (key.rfind(section + ".", 0) == 0)
          keys += (keys.empty() ? "" : ", ") + key.substr(section.size() + 1);
      }
      return FailAt(e,
                    keys.empty()
                        ? "unknown key (sections: name, geometry, camera, base, gyro, sim, "
                          "replay, scan, odometry, slam)"
                        : "unknown key (keys of '" + section + "': " + keys + ")",
                    error);
    }
  }

  return true;
}

bool ParseRobotConfigNode(const YAML::Node& root, const std::string& path,
                          const std::vector<std::string>& overrides, RobotConfig* out,
                          std::string* error) {
  if (!root.IsMap()) {
    *error = path + ": expected a robot description (a YAML map of sections), see robots/README.md";
    return false;
  }
  std::vector<ConfigEntry> entries;
  if (!config::FlattenYaml(root, "", path, ParentDirectory(path), {"sim"}, &entries, error))
    return false;
  RobotConfig c;
  c.path = path;
  if (const YAML::Node& const_root = root; const_root["sim"]) {
    c.sim = std::make_shared<SimSection>();
    c.sim->node = const_root["sim"];  // keeps the marks (lines) for the simulation's error messages
    c.has_sim = true;
    c.sim_base_dir = ParentDirectory(path);
  }
  std::set<std::string> geometry_keys, sections_used;
  if (!ApplyOverrides(overrides, &c, &entries, error) ||
      !ApplyEntries(entries, &c, &geometry_keys, &sections_used, error))
    return false;
  c.has_geometry = !geometry_keys.empty();  // all or nothing: CheckGeometryAndOptions
  if (!rules::CheckDevices(c, entries, sections_used, error) ||
      !rules::CheckGeometryAndOptions(c, entries, geometry_keys, error))
    return false;
  *out = std::move(c);
  return true;
}

}  // namespace

bool ParseRobotConfig(const std::string& text, const std::string& path,
                      const std::vector<std::string>& overrides, RobotConfig* out,
                      std::string* error) {
  YAML::Node root;
  return config::ParseYaml(text, path, &root, error) &&
         ParseRobotConfigNode(root, path, overrides, out, error);
}

bool LoadRobotConfig(const std::string& path, const std::vector<std::string>& overrides,
                     RobotConfig* out, std::string* error) {
  YAML::Node root;
  return config::LoadYamlFile(path, "robot file", &root, error) &&
         ParseRobotConfigNode(root, path, overrides, out, error);
}

}  // namespace testbed::hal
