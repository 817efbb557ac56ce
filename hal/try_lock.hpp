// Locking with a deadline for the threads that read a run from outside (the watchdog).
// std::timed_mutex::try_lock_for goes through pthread_mutex_clocklock, which GCC 12's
// ThreadSanitizer does not intercept: it then reports every later unlock as the unlock of an
// unlocked mutex. Polling try_lock on a plain std::mutex is what both understand.
#pragma once

#include <chrono>
#include <mutex>
#include <thread>

namespace testbed::hal {

/// Locks `lock`'s mutex within `wait` (polled every millisecond); false when it stayed taken.
inline bool TryLockFor(std::unique_lock<std::mutex>* lock, std::chrono::milliseconds wait) {
  const auto deadline = std::chrono::steady_clock::now() + wait;
  while (!lock->try_lock()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

}  // namespace testbed::hal
