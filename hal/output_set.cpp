#include "hal/output_set.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "hal/atomic_file.hpp"

namespace testbed::hal {
namespace {

namespace fs = std::filesystem;

constexpr char kStagingPrefix[] = ".partial-";

std::string Errno() { return std::strerror(errno); }

// Writes and fsyncs `path`; false with `*error`.
bool WriteSynced(const std::string& path, const char* data, std::size_t size, std::string* error) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    *error = path + ": cannot create: " + Errno();
    return false;
  }
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      *error = path + ": write failed: " + Errno();
      ::close(fd);
      return false;
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    *error = path + ": cannot flush to disk: " + Errno();
    return false;
  }
  return true;
}

bool SyncDirectory(const std::string& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  ::close(fd);
  return ok;
}

// DIR/.partial-PID-N of a process that is no longer alive.
bool IsStale(const std::string& name) {
  if (name.rfind(kStagingPrefix, 0) != 0) return false;
  const long pid = std::strtol(name.c_str() + sizeof(kStagingPrefix) - 1, nullptr, 10);
  if (pid <= 0) return true;
  if (pid == static_cast<long>(::getpid())) return false;
  return ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

}  // namespace

OutputSet::OutputSet(std::string dir, std::string staging, std::string commit_file)
    : dir_(std::move(dir)), staging_(std::move(staging)), commit_file_(std::move(commit_file)) {}

OutputSet::~OutputSet() {
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

std::unique_ptr<OutputSet> OutputSet::Begin(const std::string& dir, const std::string& commit_file,
                                            std::size_t probe_bytes, std::string* error) {
  if (!MakeDirectories(dir, error)) return nullptr;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (IsStale(name)) fs::remove_all(e.path(), ec);
  }
  if (::unlink((dir + "/" + commit_file).c_str()) != 0 && errno != ENOENT) {
    *error = dir + "/" + commit_file + ": cannot remove the previous run's: " + Errno();
    return nullptr;
  }
  static std::atomic<int> sequence{0};  // several sets in one process (tests)
  const std::string staging = dir + "/" + kStagingPrefix + std::to_string(::getpid()) + "-" +
                              std::to_string(sequence.fetch_add(1));
  if (::mkdir(staging.c_str(), 0755) != 0) {
    *error = staging + ": cannot create the staging folder: " + Errno();
    return nullptr;
  }
  std::unique_ptr<OutputSet> set(new OutputSet(dir, staging, commit_file));
  const std::string probe = staging + "/probe";
  const std::string zeros(std::min<std::size_t>(probe_bytes, 1 << 20), '\0');
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  bool ok = fd >= 0;
  for (std::size_t left = probe_bytes; ok && left > 0;) {
    const std::size_t n = std::min(left, zeros.size());
    const ssize_t w = ::write(fd, zeros.data(), n);
    if (w < 0 && errno == EINTR) continue;
    ok = w > 0;
    if (ok) left -= static_cast<std::size_t>(w);
  }
  ok = ok && ::fsync(fd) == 0;
  if (fd >= 0) ::close(fd);
  if (!ok) {
    *error = dir + ": cannot write " + std::to_string(probe_bytes >> 20) +
             " MB of outputs there (" + Errno() + "): is the disk full?";
    return nullptr;
  }
  ::unlink(probe.c_str());
  return set;
}

bool OutputSet::Add(const std::string& name, const std::string& contents, std::string* error) {
  if (!WriteSynced(staging_ + "/" + name, contents.data(), contents.size(), error)) {
    *error = dir_ + "/" + name + ": " + *error;
    return false;
  }
  if (std::find(staged_.begin(), staged_.end(), name) == staged_.end()) staged_.push_back(name);
  return true;
}

bool OutputSet::Commit(std::string* error) {
  std::vector<std::string> order = staged_;
  const auto last = std::find(order.begin(), order.end(), commit_file_);
  if (last != order.end()) std::rotate(last, last + 1, order.end());
  for (const std::string& name : order) {
    if (name == commit_file_ && !SyncDirectory(dir_)) {  // the others are on disk first
      *error = dir_ + ": cannot flush the folder: " + Errno();
      return false;
    }
    if (std::rename((staging_ + "/" + name).c_str(), (dir_ + "/" + name).c_str()) != 0) {
      *error = dir_ + "/" + name + ": cannot move it into place: " + Errno();
      return false;
    }
  }
  SyncDirectory(dir_);
  committed_ = true;
  return true;
}

}  // namespace testbed::hal
