// The command lines of a sweep's runs: each run's `testbed run` arguments, DIR/jobs.txt (one shell
// line per run, for GNU parallel, Slurm or `bash jobs.txt`) and DIR/sweep.sbatch (a Slurm array
// over jobs.txt). Every line records the run's exit status in DIR/runs/NAME/exit_code, as the
// local runner does, so that `testbed sweep --collect` sees the same figures whichever ran them.
#pragma once

#include <string>
#include <vector>

#include "tools/testbed/sweep_spec.hpp"

namespace testbed::cli {

/// Slurm's default MaxArraySize is 1001 (indices 0..1000): an array never has more tasks than
/// this; beyond it each task runs every kSlurmMaxArrayTasks-th line of jobs.txt.
constexpr int kSlurmMaxArrayTasks = 1000;

/// DIR/runs/NAME.
std::string RunFolder(const std::string& dir, const SweepRun& run);

/// argv of one run: TESTBED run SCENARIO [--robot R] --seed S --out DIR/runs/NAME --threads T
/// [--duration D] [--set key=value ...] (every `set:` key, file order).
std::vector<std::string> RunArguments(const SweepGrid& grid, const SweepRun& run,
                                      const std::string& testbed, const std::string& dir);

/// `text` quoted for a POSIX shell (bare when it only holds [A-Za-z0-9_./=+:,@%-]).
std::string ShellQuote(const std::string& text);

/// One line of jobs.txt (no newline): `mkdir -p R && rm -f R/exit_code R/metrics.json && ARGS >
/// R/log.txt 2>&1; echo $? > R/exit_code`, R the run's folder.
std::string JobLine(const SweepGrid& grid, const SweepRun& run, const std::string& testbed,
                    const std::string& dir);

/// jobs.txt: one JobLine per run, in the grid's order.
std::string JobsText(const SweepGrid& grid, const std::string& testbed, const std::string& dir);

/// Removes every run's exit_code and metrics.json left by an earlier sweep into DIR, so that a
/// collect never counts a run of this sweep that did not run (the job lines also do it, per run).
void RemoveStaleResults(const std::string& dir, const SweepGrid& grid);

/// The number of Slurm array tasks for `runs` runs: min(runs, kSlurmMaxArrayTasks).
int SlurmArrayTasks(std::size_t runs);

/// sweep.sbatch: `#SBATCH --array=0-(tasks-1)`, `--cpus-per-task=threads`, output to
/// DIR/runs/slurm-%A_%a.out; task i runs lines i+1, i+1+tasks, ... of DIR/jobs.txt.
std::string SbatchScript(const SweepGrid& grid, const std::string& dir);

}  // namespace testbed::cli
