#include "hal/config_entry.hpp"

#include "hal/file_paths.hpp"
#include "hal/text_number.hpp"

namespace testbed::hal {

std::string ConfigEntry::Where() const {
  if (line == 0) return origin + " " + key;
  return origin + ":" + std::to_string(line) + ": key '" + key + "'";
}

std::string ConfigEntry::Name() const {
  const auto dot = key.find_last_of('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}

std::string ConfigEntry::Path() const { return ResolvePath(base_dir, value); }

bool FailAt(const ConfigEntry& e, const std::string& what, std::string* error) {
  *error = e.Where() + ": " + what;
  return false;
}

bool ReadDouble(const ConfigEntry& e, double* out, std::string* error) {
  if (!ParseFiniteDouble(e.value, out))
    return FailAt(e, "expected a number, got '" + e.value + "'", error);
  return true;
}

bool ReadInt(const ConfigEntry& e, int* out, std::string* error) {
  if (!ParseInt32(e.value, out))
    return FailAt(e, "expected an integer, got '" + e.value + "'", error);
  return true;
}

bool ReadCount(const ConfigEntry& e, int* out, std::string* error) {
  long long v = 0;
  if (!ParseInt(e.value, &v) || v < 0 || v > 100000000)
    return FailAt(e, "expected a non-negative integer, got '" + e.value + "'", error);
  *out = static_cast<int>(v);
  return true;
}

bool ReadBool(const ConfigEntry& e, bool* out, std::string* error) {
  if (!ParseBool(e.value, out))
    return FailAt(e, "expected true or false, got '" + e.value + "'", error);
  return true;
}

}  // namespace testbed::hal
