// Pose2 is header-only; this file keeps the library target non-empty until the filter lands.
#include "slam/pose2.hpp"
