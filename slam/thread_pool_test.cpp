#include "slam/thread_pool.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <system_error>
#include <vector>

namespace testbed::slam {
namespace {

TEST(ThreadPool, RunsEveryIndexExactlyOnce) {
  for (int threads : {1, 2, 4}) {
    ThreadPool pool(threads);
    for (int round = 0; round < 50; ++round) {
      std::vector<std::atomic<int>> hits(97);
      pool.ParallelFor(97, [&](int i) { hits[static_cast<std::size_t>(i)].fetch_add(1); });
      for (const auto& h : hits) ASSERT_EQ(h.load(), 1);
    }
  }
}

TEST(ThreadPool, RethrowsAnExceptionFromABody) {
  ThreadPool pool(3);
  std::atomic<int> ran{0};
  EXPECT_THROW(pool.ParallelFor(20,
                                [&](int i) {
                                  ran.fetch_add(1);
                                  if (i == 7) throw std::runtime_error("boom");
                                }),
               std::runtime_error);
  EXPECT_EQ(ran.load(), 20);
  pool.ParallelFor(5, [&](int) { ran.fetch_add(1); });  // still usable
  EXPECT_EQ(ran.load(), 25);
}

TEST(ThreadPool, RefusesZeroThreadsAndAbsurdCounts) {
  EXPECT_THROW(ThreadPool(0), std::invalid_argument);
  EXPECT_THROW(ThreadPool(ThreadPool::kMaxThreads + 1), std::invalid_argument);
}

#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
// Under an address-space limit that leaves room for a few thread stacks only, creating the pool
// fails part-way: the constructor joins the workers it started and throws (before the fix the
// started workers outlived the pool: std::terminate or a deadlock). Runs in a child process, so
// the limit stays there. (Sanitizers reserve terabytes of shadow memory: not under them.)
TEST(ThreadPoolDeathTest, ThreadCreationFailingPartWayThrowsAndLeavesNoThread) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        alarm(20);  // a deadlock (the bug) ends the child by SIGALRM: a failure, not a hang
        rlimit limit{};
        getrlimit(RLIMIT_AS, &limit);
        // Current mappings plus about 64 MiB: 8 MiB default stacks run out after a few threads.
        std::FILE* f = std::fopen("/proc/self/statm", "r");
        unsigned long pages = 0;
        if (!f || std::fscanf(f, "%lu", &pages) != 1) std::_Exit(2);
        std::fclose(f);
        limit.rlim_cur = pages * static_cast<unsigned long>(sysconf(_SC_PAGESIZE)) + (64ul << 20);
        if (setrlimit(RLIMIT_AS, &limit) != 0) std::_Exit(3);
        try {
          ThreadPool pool(ThreadPool::kMaxThreads);
          std::_Exit(4);  // the limit did not bite: the test proves nothing
        } catch (const std::system_error&) {
          std::_Exit(0);
        }
      },
      ::testing::ExitedWithCode(0), "");
}
#endif

}  // namespace
}  // namespace testbed::slam
