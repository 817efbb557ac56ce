// libFuzzer target: the robot-file reader (hal::ParseRobotConfig, hal/robot_config.hpp).
//
// Input: the robot file's YAML text up to the first NUL byte; each further NUL-separated piece is a
// `--set section.key=value` override. The reader must return true or false with an error message:
// never throw (an escaping yaml-cpp exception aborts the fuzzer), crash or leak. On success the
// devices' entries are visited as the backend factory would (Where, Name, Path).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "fuzz/check.hpp"
#include "hal/robot_config.hpp"

namespace {

using testbed::fuzz::Check;

// Touches every string an entry's users build from it.
std::size_t Visit(const testbed::hal::ConfigEntry& e) {
  return e.Where().size() + e.Name().size() + e.Path().size();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  std::size_t end = input.find('\0');
  const std::string text = input.substr(0, end);
  std::vector<std::string> overrides;
  while (end != std::string::npos && overrides.size() < 8) {
    const std::size_t next = input.find('\0', end + 1);
    overrides.push_back(input.substr(end + 1, next == std::string::npos ? next : next - end - 1));
    end = next;
  }

  testbed::hal::RobotConfig config;
  std::string error;
  if (!testbed::hal::ParseRobotConfig(text, "robots/fuzz.yaml", overrides, &config, &error)) {
    Check(!error.empty(), "a rejected file has an error message");
    return 0;
  }
  std::size_t touched = Visit(config.replay.file) + Visit(config.replay.ground_truth);
  for (const auto* device : {&config.camera, &config.base, &config.gyro}) {
    touched += Visit(device->backend_entry);
    for (const auto& e : device->entries) touched += Visit(e);
  }
  Check(touched > 0 || config.path.empty(), "entries can be described");
  return 0;
}
