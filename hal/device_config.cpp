#include "hal/device_config.hpp"

namespace testbed::hal {

const char* BackendName(Backend backend) {
  switch (backend) {
    case Backend::kNone:
      return "none";
    case Backend::kSim:
      return "sim";
    case Backend::kOpenNi2:
      return "openni2";
    case Backend::kKobuki:
      return "kobuki";
    case Backend::kReplay:
      return "replay";
  }
  return "?";
}

}  // namespace testbed::hal
