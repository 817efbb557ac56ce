#include "drivers/openni2/openni2_modes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace testbed::drivers {

std::string Describe(const VideoModeSpec& mode) {
  std::string format;
  switch (mode.pixel_format) {
    case 100:
      format = "depth 1 mm";
      break;
    case 101:
      format = "depth 100 um";
      break;
    case 200:
      format = "RGB888";
      break;
    default:
      format = "pixel format " + std::to_string(mode.pixel_format);
  }
  return std::to_string(mode.width) + "x" + std::to_string(mode.height) + "@" +
         std::to_string(mode.fps) + " (" + format + ")";
}

int ChooseVideoMode(const std::vector<VideoModeSpec>& modes, const VideoModeSpec& wanted,
                    const std::vector<int>& formats) {
  int best = -1;
  double best_cost[3] = {0, 0, 0};
  for (std::size_t i = 0; i < modes.size(); ++i) {
    const VideoModeSpec& m = modes[i];
    int format_rank = -1;
    for (std::size_t f = 0; f < formats.size(); ++f) {
      if (formats[f] == m.pixel_format) format_rank = static_cast<int>(f);
    }
    if (format_rank < 0 || m.width <= 0 || m.height <= 0 || m.fps <= 0) continue;
    const double cost[3] = {std::abs(std::log(static_cast<double>(m.width) / wanted.width)) +
                                std::abs(std::log(static_cast<double>(m.height) / wanted.height)),
                            std::abs(std::log(static_cast<double>(m.fps) / wanted.fps)),
                            static_cast<double>(format_rank)};
    bool better = best < 0;
    for (int k = 0; k < 3 && !better; ++k) {
      if (cost[k] < best_cost[k] - 1e-12) better = true;
      if (cost[k] > best_cost[k] + 1e-12) break;
    }
    if (better) {
      best = static_cast<int>(i);
      for (int k = 0; k < 3; ++k) best_cost[k] = cost[k];
    }
  }
  return best;
}

hal::CameraIntrinsics IntrinsicsFromFov(int width, int height, double hfov_rad, double vfov_rad) {
  hal::CameraIntrinsics k;
  k.width = width;
  k.height = height;
  k.fx = 0.5 * width / std::tan(0.5 * hfov_rad);
  k.fy = 0.5 * height / std::tan(0.5 * vfov_rad);
  k.cx = 0.5 * (width - 1);
  k.cy = 0.5 * (height - 1);
  return k;
}

int DroppedFramesBetween(std::uint64_t previous_us, std::uint64_t current_us, int fps) {
  if (current_us <= previous_us || fps <= 0) return 0;
  const double periods = static_cast<double>(current_us - previous_us) * fps / 1e6;
  const long gaps = std::lround(periods);
  return gaps > 1 ? static_cast<int>(std::min<long>(gaps - 1, std::numeric_limits<int>::max())) : 0;
}

}  // namespace testbed::drivers
