#include "hal/atomic_file.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <system_error>
#include <vector>

namespace testbed::hal {

bool WriteFileAtomically(const std::string& path, const std::string& contents, std::string* error) {
  // mkstemp needs a mutable template; the temporary sits beside the destination so rename() is
  // atomic.
  std::string tmpl = path + ".tmp.XXXXXX";
  std::vector<char> name(tmpl.begin(), tmpl.end());
  name.push_back('\0');
  const int fd = mkstemp(name.data());
  if (fd < 0) {
    *error = path + ": cannot create a temporary file beside it: " + std::strerror(errno);
    return false;
  }
  const char* data = contents.data();
  std::size_t left = contents.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      *error = path + ": write failed: " + std::strerror(errno);
      ::close(fd);
      ::unlink(name.data());
      return false;
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  // mkstemp creates the file 0600; outputs are ordinary user files.
  ::fchmod(fd, 0644);
  if (::close(fd) != 0) {
    *error = path + ": close failed: " + std::strerror(errno);
    ::unlink(name.data());
    return false;
  }
  if (std::rename(name.data(), path.c_str()) != 0) {
    *error = path + ": cannot rename the temporary file into place: " + std::strerror(errno);
    ::unlink(name.data());
    return false;
  }
  return true;
}

bool MakeDirectories(const std::string& path, std::string* error) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec) {
    *error = path + ": cannot create the folder: " + ec.message();
    return false;
  }
  if (!std::filesystem::is_directory(path, ec)) {
    *error = path + ": exists and is not a folder";
    return false;
  }
  return true;
}

}  // namespace testbed::hal
