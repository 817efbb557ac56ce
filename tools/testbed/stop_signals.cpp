#include "tools/testbed/stop_signals.hpp"

#include <pthread.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstring>

namespace testbed::cli {
namespace {

constexpr int kStopSignals[] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT};

sigset_t StopSignalSet() {
  sigset_t set;
  sigemptyset(&set);
  for (int s : kStopSignals) sigaddset(&set, s);
  return set;
}

std::int64_t NowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

void BlockStopSignals() {
  const sigset_t set = StopSignalSet();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

bool StopRequested() {
  sigset_t pending;
  sigpending(&pending);
  for (int s : kStopSignals)
    if (sigismember(&pending, s) == 1) return true;
  return false;
}

StopWatcher::StopWatcher(double watchdog_s, std::function<void(double)> on_watchdog)
    : watchdog_s_(watchdog_s), on_watchdog_(std::move(on_watchdog)), alive_ns_(NowNs()) {
  BlockStopSignals();
  thread_ = std::thread([this] { Watch(); });
}

StopWatcher::~StopWatcher() {
  quit_ = true;
  thread_.join();
}

void StopWatcher::Alive() { alive_ns_ = NowNs(); }

void StopWatcher::Watch() {
  const sigset_t set = StopSignalSet();
  const timespec tick{0, 200'000'000};  // how often the watchdog looks, and quit_ is checked
  while (!quit_) {
    const int s = sigtimedwait(&set, nullptr, &tick);
    if (s > 0) {
      if (signal_.load() == 0) {
        signal_ = s;
        std::fprintf(stderr,
                     "\ntestbed: %s: stopping after this scan and writing the outputs "
                     "(again to quit at once)\n",
                     strsignal(s));
      } else {
        std::fprintf(stderr, "\ntestbed: %s again: quitting at once, outputs not written\n",
                     strsignal(s));
        _exit(128 + s);
      }
    }
    const double stalled_s = static_cast<double>(NowNs() - alive_ns_.load()) * 1e-9;
    if (watchdog_s_ > 0 && stalled_s > watchdog_s_) {
      std::fprintf(stderr,
                   "\ntestbed: no progress for %.0f s (watchdog): a device or the filter "
                   "hangs; ending the run\n",
                   stalled_s);
      if (on_watchdog_) on_watchdog_(stalled_s);
      _exit(1);
    }
  }
}

}  // namespace testbed::cli
