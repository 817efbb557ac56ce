// `testbed sweep`: `testbed run` over a grid of scenarios x seeds x option values (SPEC.yaml), run
// here as parallel child processes or emitted as jobs for GNU parallel or a Slurm array, and
// summarised (`--collect`) into summary.csv, timing.csv and index.html.
#include <unistd.h>

#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

#include "hal/atomic_file.hpp"
#include "tools/testbed/args.hpp"
#include "tools/testbed/commands.hpp"
#include "tools/testbed/sweep_compare.hpp"
#include "tools/testbed/sweep_grid.hpp"
#include "tools/testbed/sweep_jobs.hpp"
#include "tools/testbed/sweep_local.hpp"
#include "tools/testbed/sweep_spec.hpp"
#include "tools/testbed/sweep_summary.hpp"

namespace testbed::cli {
namespace {

constexpr char kUsage[] =
    "testbed sweep SPEC.yaml [--out DIR] [--jobs N] [--emit gnu-parallel|slurm] [--testbed PATH]\n"
    "       testbed sweep --collect DIR";

constexpr char kDescription[] =
    "Runs `testbed run` over a grid: every scenario x seed x combination of swept values of\n"
    "SPEC.yaml (unknown or repeated keys, empty lists: errors naming file, line and key):\n"
    "  name: particles                  # optional; default: the spec's file name\n"
    "  scenarios: [../scenarios/restaurant_loop.yaml]   # required; relative to the spec\n"
    "  seeds: [1, 2, 3]                 # required; or {from: 1, to: 5}\n"
    "  robot: ../robots/sim-restaurant.yaml   # optional: --robot of every run\n"
    "  threads: 1                       # optional: --threads of every run (default 1)\n"
    "  duration: 30                     # optional: --duration of every run (s of sensor time)\n"
    "  set: {particles: [30, 60], scan.beams: 180}   # optional --set: a list is swept\n"
    "Order: scenario, then seed, then the swept keys in file order (the last fastest). Run R\n"
    "writes to DIR/runs/R, R = <scenario stem>__seed<S>[__<key>=<value>...] (sanitised);\n"
    "DIR/jobs.txt holds its shell line (output to R/log.txt, exit status to R/exit_code) and\n"
    "DIR/grid.yaml the grid.\n"
    "By default the runs run here, --jobs at once; Ctrl-C (or SIGTERM) stops launching, passes\n"
    "the signal on to the running ones, waits for them and still summarises (twice: kills them).\n"
    "--emit only writes the jobs and prints how to run them, then `testbed sweep --collect DIR`:\n"
    "  gnu-parallel: `parallel -j N < DIR/jobs.txt`;\n"
    "  slurm: DIR/sweep.sbatch, an array job (--cpus-per-task = threads, output to\n"
    "  DIR/runs/slurm-%A_%a.out) of one task per line of jobs.txt; Slurm caps array indices\n"
    "  (MaxArraySize), so beyond 1000 runs the 1000 tasks each run every 1000th line in turn.\n"
    "  The runs then need DIR, the testbed binary and the scenarios at the same paths.\n"
    "The summary, DIR/summary.csv: one row per run in grid order: name, scenario (as in the "
    "spec),\n"
    "seed, the swept values, status (passed; expectation failed; error, including an interrupted\n"
    "run; missing), exit_code, ate_rmse_m, odometry_ate_rmse_m, final_error_m, sensor_seconds,\n"
    "map_precision_1/2, map_recall_1/2, map_free_agreement, map_occupied_beyond_0.5m, ended,\n"
    "passed, failed_expectations;\n"
    "missing values empty. It holds only figures that are deterministic for a seed, so it is\n"
    "byte-identical whether the runs ran here, under GNU parallel or under Slurm: the wall-clock\n"
    "figures (wall_seconds, real_time_factor, update_ms_mean/p95, peak_rss_mb) go to\n"
    "DIR/timing.csv and DIR/index.html (a self-contained page: each run's figures, report.png and\n"
    "log, failures highlighted). Runs in DIR/runs/ that are not in DIR/grid.yaml are ignored.\n"
    "With swept values, DIR/comparison.csv (also printed, and at the top of index.html) pairs\n"
    "each value's runs with the first value's on the same scenario, seed and other swept values:\n"
    "per scenario and over all, the mean ATE of both, on how many pairs the value was lower and\n"
    "the geometric mean of the per-run ATE ratios with two standard errors (below 1: better).\n"
    "Exit: 0 every run passed; 3 an expectation failed and no run errored; 1 a run errored, is\n"
    "missing or was interrupted; 2 usage or spec error. --collect exits the same way.";

Args MakeArgs(bool collect) {
  Args args("sweep", kUsage, kDescription);
  if (!collect) args.AddPositional("SPEC.yaml", "the sweep's spec (see above)");
  args.AddOption("out", "the sweep's folder [default: out/sweep/<name>]");
  args.AddOption(
      "jobs",
      "runs at once here (and the -j printed for GNU parallel) [default: CPUs / threads, "
      "at least 1]");
  args.AddOption("emit", "gnu-parallel or slurm: write the jobs and run nothing");
  args.AddOption("testbed", "the testbed binary the runs use [default: this one]");
  args.AddOption("collect", "summarise the sweep folder DIR (no SPEC.yaml, no other option)");
  return args;
}

bool WantsCollect(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (!std::strcmp(argv[i], "--collect") || !std::strncmp(argv[i], "--collect=", 10)) return true;
  return false;
}

std::string Absolute(const std::string& path) {
  return std::filesystem::absolute(path).lexically_normal().string();
}

// Collects DIR and prints where the summary went and the tally; returns the sweep's exit code.
int Collect(const std::string& dir, const SweepGrid& grid) {
  const std::vector<RunOutcome> outcomes = CollectRuns(dir, grid);
  const std::vector<PairedComparison> comparisons = CompareSweptValues(grid, outcomes);
  std::string error;
  if (!WriteSweepSummary(dir, grid, outcomes, comparisons, &error)) {
    std::fprintf(stderr, "testbed sweep: %s\n", error.c_str());
    return 1;
  }
  const SweepTally tally = Tally(outcomes);
  std::printf("testbed sweep: wrote %s/summary.csv (and timing.csv, index.html)\n", dir.c_str());
  std::printf("testbed sweep: %s: %s\n", grid.name.c_str(), TallyText(tally).c_str());
  if (!comparisons.empty()) {
    std::printf("testbed sweep: wrote %s/comparison.csv\n%s", dir.c_str(),
                ComparisonText(comparisons).c_str());
  }
  return SweepExitCode(tally);
}

int Emit(const std::string& how, const SweepGrid& grid, const std::string& dir,
         const std::string& testbed, int jobs) {
  const std::string collect = ShellQuote(testbed) + " sweep --collect " + ShellQuote(dir);
  std::printf("testbed sweep: wrote %zu jobs to %s/jobs.txt\n", grid.runs.size(), dir.c_str());
  if (how == "gnu-parallel") {
    std::printf("run them with:\n  parallel -j %d < %s\nthen summarise with:\n  %s\n", jobs,
                ShellQuote(dir + "/jobs.txt").c_str(), collect.c_str());
    return 0;
  }
  std::string error;
  if (!hal::WriteFileAtomically(dir + "/sweep.sbatch", SbatchScript(grid, dir), &error)) {
    std::fprintf(stderr, "testbed sweep: %s\n", error.c_str());
    return 1;
  }
  std::printf(
      "submit them (a %d-task array) with:\n  sbatch %s\nthen, once done, summarise with:\n"
      "  %s\n",
      SlurmArrayTasks(grid.runs.size()), ShellQuote(dir + "/sweep.sbatch").c_str(),
      collect.c_str());
  return 0;
}

}  // namespace

int RunSweep(int argc, char** argv) {
  const bool collect = WantsCollect(argc, argv);
  Args args = MakeArgs(collect);
  if (!args.Parse(argc, argv)) return args.exit_code();
  std::string error;
  if (collect) {
    for (const char* other : {"out", "jobs", "emit", "testbed"}) {
      if (args.Has(other)) {
        args.PrintError(std::string("--collect takes no --") + other);
        return 2;
      }
    }
    const std::string dir = Absolute(args.Get("collect"));
    SweepGrid grid;
    if (!ReadSweepGrid(dir, &grid, &error)) {
      args.PrintError(error);
      return 2;
    }
    return Collect(dir, grid);
  }

  SweepSpec spec;
  if (!LoadSweepSpec(args.Positional("SPEC.yaml"), &spec, &error)) {
    args.PrintError(error);
    return 2;
  }
  const SweepGrid grid = ExpandSweep(spec);
  const std::string emit = args.Get("emit");
  if (!emit.empty() && emit != "gnu-parallel" && emit != "slurm") {
    args.PrintError("--emit expects gnu-parallel or slurm, got '" + emit + "'");
    return 2;
  }
  int jobs = DefaultJobs(grid.threads);
  if (args.Has("jobs") && !args.GetInt("jobs", &jobs)) return 2;
  if (jobs < 1) {
    args.PrintError("--jobs must be at least 1");
    return 2;
  }
  std::string testbed;
  if (args.Has("testbed")) {
    testbed = Absolute(args.Get("testbed"));
  } else {
    char self[PATH_MAX];
    if (!realpath("/proc/self/exe", self)) {
      args.PrintError("cannot resolve /proc/self/exe: give --testbed PATH");
      return 2;
    }
    testbed = self;
  }
  if (access(testbed.c_str(), X_OK) != 0) {
    args.PrintError("--testbed " + testbed + " is not an executable file");
    return 2;
  }
  const std::string dir =
      Absolute(args.Has("out") ? args.Get("out") : "out/sweep/" + SanitizeName(grid.name));
  RemoveStaleResults(dir, grid);
  if (!hal::MakeDirectories(dir + "/runs", &error) || !WriteSweepGrid(dir, grid, &error) ||
      !hal::WriteFileAtomically(dir + "/jobs.txt", JobsText(grid, testbed, dir), &error)) {
    args.PrintError(error);
    return 1;
  }
  if (!emit.empty()) return Emit(emit, grid, dir, testbed, jobs);

  std::fprintf(stderr, "testbed sweep: %s: %zu runs, %d at once, in %s\n", grid.name.c_str(),
               grid.runs.size(), jobs, dir.c_str());
  const LocalSweepResult ran = RunSweepLocally(grid, dir, testbed, jobs);
  if (ran.interrupted)
    std::fprintf(stderr, "testbed sweep: interrupted: %d of %zu runs finished\n", ran.finished,
                 grid.runs.size());
  const int code = Collect(dir, grid);
  return ran.interrupted && code == 0 ? 1 : code;
}

}  // namespace testbed::cli
