// The robot file's `sim:` section as YAML, for the simulation backend's own reader
// (sim/sim_config.hpp): hal keeps it as written, with `--set sim.*` applied and its marks (lines)
// for the simulation's error messages, without reading it. The one hal header that includes
// yaml-cpp; hal/robot_config.hpp only names the type.
#pragma once

#include <yaml-cpp/yaml.h>

namespace testbed::hal {

struct SimSection {
  YAML::Node node;  ///< a map
};

}  // namespace testbed::hal
