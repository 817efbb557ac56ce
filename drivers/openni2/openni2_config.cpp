#include "drivers/openni2/openni2_config.hpp"

#include <cstdio>

namespace testbed::drivers {

bool ReadOpenNI2Section(const hal::DeviceConfig& section, OpenNI2CameraOptions* options,
                        std::string* error) {
  for (const hal::ConfigEntry& e : section.entries) {
    const std::string name = e.Name();
    bool ok = true;
    if (name == "uri") {
      options->uri = e.value;
    } else if (name == "mode") {
      char tail = 0;
      if (std::sscanf(e.value.c_str(), "%dx%d@%d%c", &options->width, &options->height,
                      &options->fps, &tail) != 3 ||
          options->width <= 0 || options->height <= 0 || options->fps <= 0)
        ok = hal::FailAt(
            e, "expected WIDTHxHEIGHT@FPS (640x480@30 or 320x240@60), got '" + e.value + "'",
            error);
    } else if (name == "color") {
      ok = hal::ReadBool(e, &options->color, error);
    } else if (name == "registration") {
      ok = hal::ReadBool(e, &options->registration, error);
    } else if (name == "read_timeout_ms") {
      ok = hal::ReadCount(e, &options->read_timeout_ms, error);
    } else {
      ok = hal::FailAt(
          e,
          "unknown key for the openni2 backend (uri, mode, color, registration, read_timeout_ms)",
          error);
    }
    if (!ok) return false;
  }
  return true;
}

}  // namespace testbed::drivers
