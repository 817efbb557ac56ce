#include "tools/testbed/sweep_local.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <sched.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <vector>

#include "hal/atomic_file.hpp"
#include "tools/testbed/sweep_jobs.hpp"

namespace testbed::cli {
namespace {

using Clock = std::chrono::steady_clock;

struct Child {
  pid_t pid = -1;
  std::size_t index = 0;
  Clock::time_point start;
};

const char* Outcome(int code) {
  return code == 0 ? "passed" : code == 3 ? "expectation failed" : "error";
}

void RecordExit(const std::string& folder, int code) {
  std::string error;
  if (!hal::WriteFileAtomically(folder + "/exit_code", std::to_string(code) + "\n", &error))
    std::fprintf(stderr, "testbed sweep: %s\n", error.c_str());
}

// Starts one run; -1 when it could not be started (its exit_code then says why: 126).
pid_t Launch(const SweepGrid& grid, const SweepRun& run, const std::string& dir,
             const std::string& testbed, const sigset_t& child_mask) {
  const std::string folder = RunFolder(dir, run);
  std::string error;
  if (!hal::MakeDirectories(folder, &error)) {
    std::fprintf(stderr, "testbed sweep: %s\n", error.c_str());
    return -1;
  }
  std::remove((folder + "/exit_code").c_str());
  std::remove((folder + "/metrics.json").c_str());
  const std::string log = folder + "/log.txt";
  const int out = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  const int in = open("/dev/null", O_RDONLY | O_CLOEXEC);
  if (out < 0 || in < 0) {
    std::fprintf(stderr, "testbed sweep: %s: %s\n", log.c_str(), std::strerror(errno));
    if (out >= 0) close(out);
    if (in >= 0) close(in);
    RecordExit(folder, 126);
    return -1;
  }
  std::vector<std::string> args = RunArguments(grid, run, testbed, dir);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {  // the child: async-signal-safe calls only
    pthread_sigmask(SIG_SETMASK, &child_mask, nullptr);
    dup2(in, 0);
    dup2(out, 1);
    dup2(out, 2);
    execv(argv[0], argv.data());
    static constexpr char kMessage[] = "testbed sweep: cannot execute the testbed binary\n";
    (void)!write(2, kMessage, sizeof kMessage - 1);
    _exit(127);
  }
  close(out);
  close(in);
  if (pid < 0) {
    std::fprintf(stderr, "testbed sweep: fork: %s\n", std::strerror(errno));
    RecordExit(folder, 126);
  }
  return pid;
}

}  // namespace

int DefaultJobs(int threads_per_run) {
  cpu_set_t set;
  CPU_ZERO(&set);
  int cpus = sched_getaffinity(0, sizeof set, &set) == 0 ? CPU_COUNT(&set) : 1;
  if (cpus < 1) cpus = 1;
  return std::max(1, cpus / std::max(1, threads_per_run));
}

LocalSweepResult RunSweepLocally(const SweepGrid& grid, const std::string& dir,
                                 const std::string& testbed, int jobs) {
  LocalSweepResult result;
  sigset_t wait_set, old_mask;
  sigemptyset(&wait_set);
  sigaddset(&wait_set, SIGINT);
  sigaddset(&wait_set, SIGTERM);
  sigaddset(&wait_set, SIGCHLD);
  pthread_sigmask(SIG_BLOCK, &wait_set, &old_mask);
  sigset_t child_mask = old_mask;  // the children get the mask this process had, unblocked
  sigdelset(&child_mask, SIGINT);
  sigdelset(&child_mask, SIGTERM);
  sigdelset(&child_mask, SIGCHLD);

  const std::size_t total = grid.runs.size();
  std::size_t next = 0;
  int stop_signals = 0;
  std::vector<Child> running;
  while (true) {
    while (stop_signals == 0 && next < total && static_cast<int>(running.size()) < jobs) {
      const std::size_t i = next++;
      const pid_t pid = Launch(grid, grid.runs[i], dir, testbed, child_mask);
      ++result.launched;
      if (pid < 0) {
        std::fprintf(stderr, "testbed sweep: [%d/%zu] %s: not started\n", ++result.finished, total,
                     grid.runs[i].name.c_str());
        continue;
      }
      running.push_back(Child{pid, i, Clock::now()});
    }
    if (running.empty()) break;
    const timespec timeout{0, 250 * 1000 * 1000};
    siginfo_t info;
    const int sig = sigtimedwait(&wait_set, &info, &timeout);
    if (sig == SIGINT || sig == SIGTERM) {
      ++stop_signals;
      result.interrupted = true;
      std::fprintf(
          stderr, "testbed sweep: %s: %s %zu running run(s), launching no more (%zu not run)\n",
          strsignal(sig), stop_signals == 1 ? "stopping" : "killing", running.size(), total - next);
      for (const Child& c : running) kill(c.pid, stop_signals == 1 ? sig : SIGKILL);
    }
    for (auto it = running.begin(); it != running.end();) {
      int status = 0;
      if (waitpid(it->pid, &status, WNOHANG) != it->pid) {
        ++it;
        continue;
      }
      const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      const SweepRun& run = grid.runs[it->index];
      RecordExit(RunFolder(dir, run), code);
      ++result.finished;
      const double seconds = std::chrono::duration<double>(Clock::now() - it->start).count();
      std::fprintf(stderr, "testbed sweep: [%d/%zu] %s: %s (exit %d, %.1f s), %zu running\n",
                   result.finished, total, run.name.c_str(), Outcome(code), code, seconds,
                   running.size() - 1);
      it = running.erase(it);
    }
  }
  // A stop signal that came after the last child ended must not kill this process once unblocked.
  const timespec now{0, 0};
  siginfo_t info;
  for (int sig; (sig = sigtimedwait(&wait_set, &info, &now)) > 0;)
    if (sig != SIGCHLD) result.interrupted = true;
  pthread_sigmask(SIG_SETMASK, &old_mask, nullptr);
  return result;
}

}  // namespace testbed::cli
