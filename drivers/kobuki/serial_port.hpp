// A POSIX serial port in raw mode (termios): what the Kobuki driver opens. Also accepts a
// pseudo-terminal's slave side (the Kobuki emulator), which takes the same settings.
#pragma once

#include <string>

namespace testbed::drivers {

/// Opens `path` read/write, non-blocking, without becoming its controlling terminal, and configures
/// it raw: 8 data bits, no parity, 1 stop bit (8N1), no flow control, `baud` bits/s (115200 for the
/// Kobuki; only the standard termios rates are accepted), pending input flushed. Returns the file
/// descriptor, or -1 with `*error` naming the path and the reason (missing, permission, not a tty).
int OpenRawSerialPort(const std::string& path, int baud, std::string* error);

/// Applies the raw 8N1 settings to an open terminal `fd` (used by OpenRawSerialPort and by the
/// emulator on its pseudo-terminal). False with `*error` on failure.
bool ConfigureRawTerminal(int fd, int baud, const std::string& name, std::string* error);

}  // namespace testbed::drivers
