// StopWatcher: the first stop signal asks the run to stop, a second ends the process at once, and
// the watchdog ends a run that makes no progress after letting it write a last file.
#include "tools/testbed/stop_signals.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <fstream>
#include <sstream>
#include <thread>

namespace testbed::cli {
namespace {

bool WaitFor(const StopWatcher& w, double seconds) {
  for (int i = 0; i < static_cast<int>(seconds * 100) && !w.stop_requested(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  return w.stop_requested();
}

TEST(StopWatcher, TheFirstSignalAsksTheRunToStop) {
  StopWatcher watcher(0, nullptr);
  EXPECT_FALSE(watcher.stop_requested());
  kill(getpid(), SIGHUP);  // blocked in every thread: only the watcher takes it
  EXPECT_TRUE(WaitFor(watcher, 2.0));
  EXPECT_EQ(watcher.signal(), SIGHUP);
}

TEST(StopWatcherDeathTest, ASecondSignalQuitsAtOnce) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        StopWatcher watcher(0, nullptr);
        kill(getpid(), SIGINT);
        WaitFor(watcher, 2.0);
        kill(getpid(), SIGINT);
        std::this_thread::sleep_for(std::chrono::seconds(5));
      },
      ::testing::ExitedWithCode(128 + SIGINT), "Interrupt again: quitting at once");
}

TEST(StopWatcherDeathTest, TheWatchdogEndsARunWithoutProgressAfterItsLastWords) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  const std::string file = ::testing::TempDir() + "watchdog_last_words";
  std::remove(file.c_str());
  EXPECT_EXIT(
      {
        StopWatcher watcher(0.3,
                            [&file](double, int) { std::ofstream(file) << "ended: watchdog"; });
        for (int i = 0; i < 5; ++i) {  // alive for 0.5 s, then hangs
          watcher.Alive();
          std::this_thread::sleep_for(std::chrono::milliseconds(100));
        }
        std::this_thread::sleep_for(std::chrono::seconds(5));
      },
      ::testing::ExitedWithCode(1), "no progress for 0 s \\(watchdog\\)|no progress for 1 s");
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  EXPECT_EQ(s.str(), "ended: watchdog");
}

// A stop asked while the run is blocked (a device read that never returns): after the grace the
// watcher writes what it can (told which signal) and ends the process; once disarmed (the run is
// writing its outputs) neither the grace nor the watchdog ends it.
TEST(StopWatcherDeathTest, AStopTheRunCannotSeeEndsItAfterTheGrace) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  const std::string file = ::testing::TempDir() + "stop_grace_last_words";
  std::remove(file.c_str());
  EXPECT_EXIT(
      {
        StopWatcher watcher(
            0, [&file](double, int signal) { std::ofstream(file) << "signal " << signal; }, 0.3);
        kill(getpid(), SIGTERM);
        std::this_thread::sleep_for(std::chrono::seconds(5));  // blocked: never sees the stop
      },
      ::testing::ExitedWithCode(1), "did not stop within 0 s of Terminated");
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  EXPECT_EQ(s.str(), "signal " + std::to_string(SIGTERM));
  EXPECT_EXIT(
      {
        StopWatcher watcher(0.2, nullptr, 0.2);
        watcher.Disarm();
        kill(getpid(), SIGTERM);
        std::this_thread::sleep_for(std::chrono::milliseconds(800));
        std::_Exit(7);
      },
      ::testing::ExitedWithCode(7), "");
}

}  // namespace
}  // namespace testbed::cli
