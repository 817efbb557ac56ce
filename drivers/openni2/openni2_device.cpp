#include "drivers/openni2/openni2_device.hpp"

namespace testbed::drivers {

namespace {

std::vector<VideoModeSpec> ModesOf(const openni::SensorInfo& info) {
  std::vector<VideoModeSpec> modes;
  const openni::Array<openni::VideoMode>& list = info.getSupportedVideoModes();
  for (int i = 0; i < list.getSize(); ++i) {
    modes.push_back({list[i].getResolutionX(), list[i].getResolutionY(), list[i].getFps(),
                     static_cast<int>(list[i].getPixelFormat())});
  }
  return modes;
}

VideoModeSpec SpecOf(const openni::VideoMode& m) {
  return {m.getResolutionX(), m.getResolutionY(), m.getFps(), static_cast<int>(m.getPixelFormat())};
}

}  // namespace

std::string ExtendedError() {
  const char* e = openni::OpenNI::getExtendedError();
  return (e && *e) ? std::string(e) : std::string("no details");
}

// "OpenNI2 found ...": what a user needs when the camera is not there.
std::string DescribeDevices() {
  openni::Array<openni::DeviceInfo> devices;
  openni::OpenNI::enumerateDevices(&devices);
  std::string s = "OpenNI2 found " + std::to_string(devices.getSize()) + " device(s)";
  for (int i = 0; i < devices.getSize(); ++i) {
    s += std::string(i == 0 ? ": " : ", ") + devices[i].getUri() + " (" + devices[i].getVendor() +
         " " + devices[i].getName() + ")";
  }
  s += devices.getSize() == 0
           ? " (is the camera plugged in, and readable by this user? uri 'Dummy' opens OpenNI2's "
             "test device)"
           : "";
  return s;
}

// Choose and set a stream's mode; returns the mode in effect. Devices that cannot change mode (the
// Dummy) are fine when the current mode is the chosen one.
bool ApplyMode(openni::VideoStream* stream, const VideoModeSpec& wanted,
               const std::vector<int>& formats, const char* what, VideoModeSpec* used,
               std::string* error) {
  const std::vector<VideoModeSpec> modes = ModesOf(stream->getSensorInfo());
  const int best = ChooseVideoMode(modes, wanted, formats);
  if (best < 0) {
    *error = std::string("openni2: the ") + what + " stream offers no usable mode (" +
             std::to_string(modes.size()) + " modes listed)";
    return false;
  }
  const openni::Array<openni::VideoMode>& list = stream->getSensorInfo().getSupportedVideoModes();
  const VideoModeSpec current = SpecOf(stream->getVideoMode());
  const VideoModeSpec& chosen = modes[static_cast<std::size_t>(best)];
  const bool same = current.width == chosen.width && current.height == chosen.height &&
                    current.fps == chosen.fps && current.pixel_format == chosen.pixel_format;
  if (!same && stream->setVideoMode(list[best]) != openni::STATUS_OK) {
    *error = std::string("openni2: cannot set the ") + what + " mode " + Describe(chosen) + ": " +
             ExtendedError();
    return false;
  }
  *used = SpecOf(stream->getVideoMode());
  return true;
}

}  // namespace testbed::drivers
