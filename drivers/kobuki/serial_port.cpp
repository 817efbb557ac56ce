#include "drivers/kobuki/serial_port.hpp"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace testbed::drivers {
namespace {

bool BaudConstant(int baud, speed_t* out) {
  switch (baud) {
    case 9600:
      *out = B9600;
      return true;
    case 19200:
      *out = B19200;
      return true;
    case 38400:
      *out = B38400;
      return true;
    case 57600:
      *out = B57600;
      return true;
    case 115200:
      *out = B115200;
      return true;
    case 230400:
      *out = B230400;
      return true;
    default:
      return false;
  }
}

}  // namespace

bool ConfigureRawTerminal(int fd, int baud, const std::string& name, std::string* error) {
  speed_t speed;
  if (!BaudConstant(baud, &speed)) {
    *error = name + ": unsupported baud rate " + std::to_string(baud) +
             " (expected 9600, 19200, 38400, 57600, 115200 or 230400)";
    return false;
  }
  termios tio;
  if (tcgetattr(fd, &tio) != 0) {
    *error = name + ": not a serial port (" + std::strerror(errno) + ")";
    return false;
  }
  cfmakeraw(&tio);  // no echo, no line editing, no signals, no CR/LF translation, 8 bits
  tio.c_cflag &= ~static_cast<tcflag_t>(PARENB | CSTOPB | CSIZE | CRTSCTS);
  tio.c_cflag |= CS8 | CLOCAL | CREAD;
  tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  // VMIN 1: with O_NONBLOCK an empty port reads as EAGAIN, and 0 bytes only means hang-up / EOF
  // (VMIN 0 would make an empty read return 0, indistinguishable from a disconnect).
  tio.c_cc[VMIN] = 1;
  tio.c_cc[VTIME] = 0;
  if (cfsetispeed(&tio, speed) != 0 || cfsetospeed(&tio, speed) != 0 ||
      tcsetattr(fd, TCSANOW, &tio) != 0) {
    *error = name + ": cannot configure the port (" + std::strerror(errno) + ")";
    return false;
  }
  return true;
}

int OpenRawSerialPort(const std::string& path, int baud, std::string* error) {
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    *error = "cannot open serial port " + path + ": " + std::strerror(errno);
    return -1;
  }
  if (!ConfigureRawTerminal(fd, baud, "serial port " + path, error)) {
    ::close(fd);
    return -1;
  }
  tcflush(fd, TCIOFLUSH);  // drop whatever queued up before we were listening
  return fd;
}

}  // namespace testbed::drivers
