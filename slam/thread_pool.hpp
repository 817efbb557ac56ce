// A small fixed-size thread pool for the per-particle work of one filter update. The caller takes
// part, so `threads` = 1 runs everything inline. Which thread runs which index is not fixed;
// results must depend only on the index (the filter derives each particle's random stream from it).
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace testbed::slam {

class ThreadPool {
 public:
  static constexpr int kMaxThreads = 256;  ///< more is a typo, not a machine

  /// `threads` in [1, kMaxThreads]: the calling thread plus threads - 1 workers (else
  /// std::invalid_argument). When creating a worker fails, the ones started are joined and the
  /// error (std::system_error) propagates: no thread is left waiting on a destroyed pool.
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }

  /// Runs body(i) for every i in [0, n) and returns when all are done. An exception thrown by a
  /// body is rethrown here (the first one; the remaining indices still run).
  void ParallelFor(int n, const std::function<void(int)>& body);

 private:
  void WorkerLoop();
  void RunIndices();
  void StopWorkers();

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  const std::function<void(int)>* body_ = nullptr;
  int n_ = 0;
  std::atomic<int> next_{0};
  int busy_workers_ = 0;
  std::uint64_t generation_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
};

}  // namespace testbed::slam
