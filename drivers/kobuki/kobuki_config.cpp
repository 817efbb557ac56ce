#include "drivers/kobuki/kobuki_config.hpp"

namespace testbed::drivers {

bool ReadKobukiSection(const hal::DeviceConfig& section, KobukiOptions* o, bool* emulator,
                       std::string* error) {
  bool has_port = false;
  for (const hal::ConfigEntry& e : section.entries) {
    const std::string name = e.Name();
    if (name == "port") {
      if (e.value.empty())
        return hal::FailAt(e, "expected a serial device path or 'emulator'", error);
      *emulator = e.value == "emulator";
      o->port = e.value;
      has_port = true;
    } else if (name == "baud") {
      if (!hal::ReadCount(e, &o->baud, error)) return false;
    } else if (name == "connect_timeout_ms") {
      if (!hal::ReadCount(e, &o->connect_timeout_ms, error)) return false;
    } else if (name == "data_timeout_ms") {
      if (!hal::ReadCount(e, &o->data_timeout_ms, error)) return false;
    } else {
      return hal::FailAt(e,
                         "unknown key for the kobuki backend (port, baud, connect_timeout_ms, "
                         "data_timeout_ms)",
                         error);
    }
  }
  if (!has_port) {
    *error = section.backend_entry.Where() +
             ": the kobuki backend needs 'port' (e.g. /dev/ttyUSB0, or "
             "'emulator' with a simulated camera)";
    return false;
  }
  return true;
}

}  // namespace testbed::drivers
