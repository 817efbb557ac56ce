// Stop signals (SIGINT, SIGTERM, SIGHUP, SIGQUIT) end a long run cleanly, outputs still written:
// they are blocked in every thread and either polled between frames (StopRequested, `testbed
// record`) or watched by a StopWatcher's thread (`testbed map`, `run`, `replay`), which also ends
// the process at once on a second signal and bounds how long a run may make no progress. No
// handler and no global flag.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <thread>

namespace testbed::cli {

/// Blocks the stop signals in the calling thread; call before any device thread starts, so that
/// every thread inherits the mask.
void BlockStopSignals();
/// True once a stop signal is pending (for a loop that polls; do not mix with a StopWatcher, which
/// takes the signals).
bool StopRequested();

/// Blocks the stop signals (BlockStopSignals) and watches them on its own thread:
///   - the first asks the run to stop: stop_requested() turns true, `signal()` says which;
///   - a second one ends the process at once: a line on stderr, exit status 128 + the signal;
///   - with `watchdog_s` > 0, when Alive() has not been called for that long (a device that
///     never returns, an update that never ends), `on_watchdog(stalled_s)` runs on the watcher's
///     thread (e.g. to write a last metrics.json) and the process exits with status 1.
/// Construct it before any other thread starts.
class StopWatcher {
 public:
  StopWatcher(double watchdog_s, std::function<void(double stalled_s)> on_watchdog);
  ~StopWatcher();
  StopWatcher(const StopWatcher&) = delete;
  StopWatcher& operator=(const StopWatcher&) = delete;

  bool stop_requested() const { return signal_.load() != 0; }
  int signal() const { return signal_.load(); }
  /// The run made progress (a scan was read or processed): restarts the watchdog's clock.
  void Alive();

 private:
  void Watch();

  double watchdog_s_;
  std::function<void(double)> on_watchdog_;
  std::atomic<int> signal_{0};
  std::atomic<bool> quit_{false};
  std::atomic<std::int64_t> alive_ns_;
  std::thread thread_;
};

}  // namespace testbed::cli
