#include "tools/testbed/stop_signals.hpp"

#include <pthread.h>
#include <unistd.h>

#include <algorithm>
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

// The signal the destructor sends the watcher's thread so that it ends at once rather than at
// its next tick (up to 200 ms, at the end of every run). Blocked in the constructing thread, so
// in every thread started after it: only the watcher, which waits for it, takes it.
int WakeSignal() { return SIGRTMIN; }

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

StopWatcher::StopWatcher(double watchdog_s, OnHang on_hang, double stop_grace_s)
    : watchdog_s_(watchdog_s),
      stop_grace_s_(stop_grace_s),
      on_hang_(std::move(on_hang)),
      alive_ns_(NowNs()) {
  BlockStopSignals();
  sigset_t wake;
  sigemptyset(&wake);
  sigaddset(&wake, WakeSignal());
  pthread_sigmask(SIG_BLOCK, &wake, nullptr);
  thread_ = std::thread([this] { Watch(); });
}

StopWatcher::~StopWatcher() {
  quit_ = true;
  pthread_kill(thread_.native_handle(), WakeSignal());
  thread_.join();
}

void StopWatcher::Alive() { alive_ns_ = NowNs(); }

void StopWatcher::Watch() {
  sigset_t set = StopSignalSet();
  sigaddset(&set, WakeSignal());
  const timespec tick{0, 200'000'000};  // how often the watchdog looks, and quit_ is checked
  while (!quit_) {
    const int s = sigtimedwait(&set, nullptr, &tick);
    if (s == WakeSignal()) continue;  // the destructor's: quit_ is set
    if (s > 0) {
      if (signal_.load() == 0) {
        signal_ns_ = NowNs();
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
    if (disarmed_) continue;
    const std::int64_t now = NowNs(), alive = alive_ns_.load();
    const double stalled_s = static_cast<double>(now - alive) * 1e-9;
    const int stop = signal_.load();
    if (stop != 0 &&
        static_cast<double>(now - std::max(alive, signal_ns_)) * 1e-9 > stop_grace_s_) {
      std::fprintf(stderr,
                   "\ntestbed: the run did not stop within %.0f s of %s (a device or the filter "
                   "blocks): writing what it mapped and ending\n",
                   stop_grace_s_, strsignal(stop));
      if (on_hang_) on_hang_(stalled_s, stop);
      _exit(1);
    }
    if (watchdog_s_ > 0 && stalled_s > watchdog_s_) {
      std::fprintf(stderr,
                   "\ntestbed: no progress for %.0f s (watchdog): a device or the filter "
                   "hangs; ending the run\n",
                   stalled_s);
      if (on_hang_) on_hang_(stalled_s, 0);
      _exit(1);
    }
  }
}

}  // namespace testbed::cli
