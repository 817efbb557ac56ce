#include "hal/devices.hpp"
