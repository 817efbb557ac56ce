#include "tools/testbed/sweep_jobs.hpp"

#include <algorithm>
#include <cstdio>

namespace testbed::cli {

std::string RunFolder(const std::string& dir, const SweepRun& run) {
  return dir + "/runs/" + run.name;
}

std::vector<std::string> RunArguments(const SweepGrid& grid, const SweepRun& run,
                                      const std::string& testbed, const std::string& dir) {
  std::vector<std::string> args = {testbed, "run", run.scenario_path};
  if (!grid.robot.empty()) args.insert(args.end(), {"--robot", grid.robot});
  args.insert(args.end(), {"--seed", std::to_string(run.seed), "--out", RunFolder(dir, run),
                           "--threads", std::to_string(grid.threads)});
  if (!grid.duration.empty()) args.insert(args.end(), {"--duration", grid.duration});
  for (const auto& [key, value] : run.set) args.insert(args.end(), {"--set", key + "=" + value});
  return args;
}

std::string ShellQuote(const std::string& text) {
  const bool bare = !text.empty() && std::all_of(text.begin(), text.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
           std::string("_./=+:,@%-").find(c) != std::string::npos;
  });
  if (bare) return text;
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string JobLine(const SweepGrid& grid, const SweepRun& run, const std::string& testbed,
                    const std::string& dir) {
  const std::string folder = RunFolder(dir, run);
  const std::string q = ShellQuote(folder);
  std::string line = "mkdir -p " + q + " && rm -f " + ShellQuote(folder + "/exit_code") + " " +
                     ShellQuote(folder + "/metrics.json") + " &&";
  for (const std::string& a : RunArguments(grid, run, testbed, dir)) line += " " + ShellQuote(a);
  return line + " > " + ShellQuote(folder + "/log.txt") + " 2>&1; echo $? > " +
         ShellQuote(folder + "/exit_code");
}

std::string JobsText(const SweepGrid& grid, const std::string& testbed, const std::string& dir) {
  std::string text;
  for (const SweepRun& run : grid.runs) text += JobLine(grid, run, testbed, dir) + "\n";
  return text;
}

void RemoveStaleResults(const std::string& dir, const SweepGrid& grid) {
  for (const SweepRun& run : grid.runs) {
    std::remove((RunFolder(dir, run) + "/exit_code").c_str());
    std::remove((RunFolder(dir, run) + "/metrics.json").c_str());
  }
}

int SlurmArrayTasks(std::size_t runs) {
  return static_cast<int>(std::min<std::size_t>(runs, kSlurmMaxArrayTasks));
}

std::string SbatchScript(const SweepGrid& grid, const std::string& dir) {
  const std::string tasks = std::to_string(SlurmArrayTasks(grid.runs.size()));
  const std::string n = std::to_string(grid.runs.size());
  // sbatch reads #SBATCH values with shell-like quoting.
  std::string output = dir + "/runs/slurm-%A_%a.out";
  if (output.find_first_of(" \t\"'\\") != std::string::npos) output = "\"" + output + "\"";
  std::string s = "#!/bin/bash\n";
  s += "# Written by `testbed sweep --emit slurm` (sweep " + SanitizeName(grid.name) + ", " + n +
       " runs).\n";
  s += "# Submit: sbatch " + ShellQuote(dir + "/sweep.sbatch") +
       "; afterwards: testbed sweep --collect " + ShellQuote(dir) + "\n";
  s += "#SBATCH --job-name=" + SanitizeName(grid.name) + "\n";
  s += "#SBATCH --array=0-" + std::to_string(SlurmArrayTasks(grid.runs.size()) - 1) + "\n";
  s += "#SBATCH --ntasks=1\n";
  s += "#SBATCH --cpus-per-task=" + std::to_string(grid.threads) + "\n";
  s += "#SBATCH --output=" + output + "\n";
  s += "# Array task i runs line i+1 of jobs.txt, then lines i+1+T, i+1+2T, ... (T = " + tasks +
       " tasks):\n# Slurm caps array indices (MaxArraySize, 1001 by default), so more than " +
       std::to_string(kSlurmMaxArrayTasks) + " runs share " + std::to_string(kSlurmMaxArrayTasks) +
       " tasks.\n";
  s += "jobs=" + ShellQuote(dir + "/jobs.txt") + "\n";
  s += "for ((line = SLURM_ARRAY_TASK_ID + 1; line <= " + n + "; line += " + tasks + ")); do\n";
  s += "  bash -c \"$(sed -n \"${line}p\" \"$jobs\")\"\n";
  s += "done\n";
  return s;
}

}  // namespace testbed::cli
