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
///     never returns, an update that never ends), `on_hang(stalled_s, 0)` runs on the watcher's
///     thread (e.g. to write the outputs as far as the run got) and the process exits with
///     status 1;
///   - when a stop was asked and Alive() has not been called within `stop_grace_s` of the signal
///     (the run is blocked where it cannot see the request), `on_hang(stalled_s, signal)` runs
///     and the process exits with status 1.
/// Disarm() ends both once the run is writing its outputs. Construct it before any other thread
/// starts.
class StopWatcher {
 public:
  using OnHang = std::function<void(double stalled_s, int signal)>;
  StopWatcher(double watchdog_s, OnHang on_hang, double stop_grace_s = 5.0);
  ~StopWatcher();
  StopWatcher(const StopWatcher&) = delete;
  StopWatcher& operator=(const StopWatcher&) = delete;

  bool stop_requested() const { return signal_.load() != 0; }
  int signal() const { return signal_.load(); }
  /// The run made progress (a scan was read or processed): restarts the watchdog's clock.
  void Alive();
  /// The run is past its last device read and filter update: no watchdog and no stop grace from
  /// now on (a second signal still quits at once).
  void Disarm() { disarmed_ = true; }

 private:
  void Watch();

  double watchdog_s_, stop_grace_s_;
  OnHang on_hang_;
  std::atomic<int> signal_{0};
  std::atomic<bool> quit_{false}, disarmed_{false};
  std::atomic<std::int64_t> alive_ns_;
  std::int64_t signal_ns_ = 0;  // when the first signal came (the watcher's thread only)
  std::thread thread_;
};

}  // namespace testbed::cli
