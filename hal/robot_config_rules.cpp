// The rules across a robot file's sections (hal/robot_config_rules.hpp).
#include "hal/robot_config_rules.hpp"

#include <string>

#include "hal/options_text.hpp"

namespace testbed::hal::rules {
namespace {

// The gyro goes with the device that carries it: the simulated one with the simulated world (its
// camera), the Kobuki's with a Kobuki base. Neither it nor 'none' takes options (the simulated
// gyro's are under sim.gyro, the replayed one is in the recording), so a key under gyro: would be
// ignored: an error instead.
bool CheckGyroCombination(const RobotConfig& c, std::string* error) {
  const Backend gyro = c.gyro.backend;
  if (gyro == Backend::kSim && c.camera.backend != Backend::kSim)
    return FailAt(
        c.gyro.backend_entry,
        "the simulated gyro turns with the simulated world: it needs camera backend 'sim'", error);
  if (gyro == Backend::kKobuki && c.base.backend != Backend::kKobuki)
    return FailAt(c.gyro.backend_entry, "the Kobuki gyro comes with a kobuki base", error);
  if (!c.gyro.entries.empty() && gyro != Backend::kReplay) {
    const char* why = gyro == Backend::kSim      ? "the simulated gyro is set under sim.gyro"
                      : gyro == Backend::kKobuki ? "the Kobuki gyro has no options"
                                                 : "no gyro has no options";
    return FailAt(c.gyro.entries.front(), std::string("unknown key: ") + why, error);
  }
  return true;
}

// The entry of `key` if the file or an override gave it (for the line of a validation error).
const ConfigEntry* Find(const std::vector<ConfigEntry>& entries, const std::string& key) {
  for (const ConfigEntry& e : entries)
    if (e.key == key) return &e;
  return nullptr;
}

// A validator's message starts with the offending field's name: point at its line when it was
// given.
bool ValidationError(const std::vector<ConfigEntry>& entries, const std::string& path,
                     const std::string& section, const std::string& message, std::string* error) {
  const std::string field = message.substr(0, message.find(' '));
  if (const ConfigEntry* e = Find(entries, section + "." + field))
    return FailAt(*e, message, error);
  *error = path + ": " + section + ": " + message;
  return false;
}

}  // namespace

bool CheckDevices(const RobotConfig& c, const std::vector<ConfigEntry>& entries,
                  const std::set<std::string>& sections_used, std::string* error) {
  const std::string& path = c.path;
  // Devices: all three named; replay is all-or-nothing (one recording feeds every device).
  for (const auto* d : {&c.camera, &c.base, &c.gyro}) {
    if (d->backend == Backend::kNone && d->backend_entry.key.empty()) {
      const char* device = d == &c.camera ? "camera" : d == &c.base ? "base" : "gyro";
      *error = path + ": missing key '" + device + ".backend' (say which backend serves the " +
               device + (d == &c.gyro ? "; 'none' when the robot has no gyro)" : ")");
      return false;
    }
  }
  const bool replay = c.camera.backend == Backend::kReplay || c.base.backend == Backend::kReplay ||
                      c.gyro.backend == Backend::kReplay;
  if (replay) {
    for (const auto* d : {&c.camera, &c.base, &c.gyro}) {
      if (d->backend != Backend::kReplay && d->backend != Backend::kNone)
        return FailAt(
            d->backend_entry,
            "a replayed robot replays every device (use 'replay', or 'none' for the gyro)", error);
    }
    if (c.replay.file.key.empty()) {
      *error = path + ": missing key 'replay.file' (the recording or CARMEN log to replay)";
      return false;
    }
  } else if (sections_used.count("replay")) {
    for (const ConfigEntry& e : entries)
      if (e.key.rfind("replay.", 0) == 0)
        return FailAt(e, "no device uses the replay backend", error);
  }
  if (!CheckGyroCombination(c, error)) return false;
  const bool sim = c.camera.backend == Backend::kSim || c.base.backend == Backend::kSim ||
                   c.gyro.backend == Backend::kSim;
  if (!sim && c.has_sim) {
    *error = path + ": a 'sim' section is given but no device uses the sim backend";
    return false;
  }

  return true;
}

bool CheckGeometryAndOptions(const RobotConfig& c, const std::vector<ConfigEntry>& entries,
                             const std::set<std::string>& geometry_keys, std::string* error) {
  const std::string& path = c.path;
  // Geometry: all or nothing (the backend factory checks that a backend knows it when it is
  // absent).
  if (c.has_geometry) {
    for (const char* key : {"geometry.wheel_radius", "geometry.track_width",
                            "geometry.ticks_per_revolution", "geometry.camera.z"}) {
      if (!geometry_keys.count(key)) {
        *error = path + ": missing key '" + key +
                 "' (a geometry section states at least wheel_radius, "
                 "track_width, ticks_per_revolution and camera.z)";
        return false;
      }
    }
  }
  std::string why = ValidateOdometry(c.geometry.wheels, c.odometry);
  if (!why.empty()) {
    const bool geometric = why.rfind("wheel_radius", 0) == 0 || why.rfind("track_width", 0) == 0 ||
                           why.rfind("ticks_per_revolution", 0) == 0;
    return ValidationError(entries, path, geometric ? "geometry" : "odometry", why, error);
  }
  why = ValidateDepthToScanOptions(c.scan);
  if (!why.empty()) return ValidationError(entries, path, "scan", why, error);
  if (!ValidateRbpfOptions(c.slam, &why)) {
    // The message starts with the option's name: the entry that set it, under any of its names
    // (not a substring: match_sigma is not match_sigma_coarse).
    for (const ConfigEntry& e : entries) {
      if (e.key.rfind("slam.", 0) == 0 &&
          why.rfind("SLAM option " + CanonicalRbpfOptionName(e.Name()) + " ", 0) == 0)
        return FailAt(e, why, error);
    }
    *error = path + ": slam: " + why;
    return false;
  }
  return true;
}

}  // namespace testbed::hal::rules
