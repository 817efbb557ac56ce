// One `key: value` of a robot file (or a `--set section.key=value` override), and how a section's
// reader turns it into a typed field: hal/robot_config.cpp for the robot file's own sections, the
// backends (drivers/, sim/) for theirs, so that every key has one grammar and one error form.
#pragma once

#include <string>

namespace testbed::hal {

struct ConfigEntry {
  std::string key;       ///< full dotted key, e.g. "camera.uri"
  std::string value;     ///< the scalar as written
  std::string origin;    ///< the file's path, or "--set"
  int line = 0;          ///< 1-based line in the file; 0 for --set
  std::string base_dir;  ///< folder relative paths in this value are relative to
  /// "FILE:LINE: key 'KEY'" (or "--set KEY") for error messages.
  std::string Where() const;
  /// The last component of the key ("uri" for "camera.uri").
  std::string Name() const;
  /// `value` as a path: unchanged when absolute or empty, else joined to base_dir.
  std::string Path() const;
};

/// `*error` = "e.Where(): what"; returns false.
bool FailAt(const ConfigEntry& e, const std::string& what, std::string* error);
/// A finite number.
bool ReadDouble(const ConfigEntry& e, double* out, std::string* error);
/// An integer that fits an int.
bool ReadInt(const ConfigEntry& e, int* out, std::string* error);
/// An integer in [0, 1e8] (counts, baud rates, milliseconds).
bool ReadCount(const ConfigEntry& e, int* out, std::string* error);
/// true or false (1 or 0 too, as for the SLAM options' text form, hal/options_text.hpp).
bool ReadBool(const ConfigEntry& e, bool* out, std::string* error);

}  // namespace testbed::hal
