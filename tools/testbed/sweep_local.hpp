// Running a sweep on this machine: the grid's runs as up to N concurrent child processes of the
// testbed binary (fork/exec, the same arguments as the job lines of jobs.txt), each with stdin from
// /dev/null and stdout/stderr to DIR/runs/NAME/log.txt, its exit status recorded in
// DIR/runs/NAME/exit_code as `echo $?` would (128 + signal when killed).
#pragma once

#include <string>

#include "tools/testbed/sweep_spec.hpp"

namespace testbed::cli {

struct LocalSweepResult {
  int launched = 0;
  int finished = 0;
  bool interrupted = false;  ///< SIGINT or SIGTERM arrived: the rest was not launched
};

/// Runs the grid's runs, at most `jobs` at once, printing a progress line on stderr as each ends.
/// SIGINT/SIGTERM stop the launching, are passed on to the running children, which are waited for
/// (a second signal kills them with SIGKILL). The signals are blocked while it runs (no handler)
/// and the mask restored after.
LocalSweepResult RunSweepLocally(const SweepGrid& grid, const std::string& dir,
                                 const std::string& testbed, int jobs);

/// Runs that fit this machine: the CPUs this process may use / threads per run, at least 1.
int DefaultJobs(int threads_per_run);

}  // namespace testbed::cli
