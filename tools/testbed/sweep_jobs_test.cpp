// The sweep's job lines and Slurm script, and the three ways of running them (the local runner,
// `bash jobs.txt` as GNU parallel runs each line, the sbatch script's array tasks) giving the same
// summary.csv, with a fake `testbed` (a shell script written here) standing in for `testbed run`.
#include "tools/testbed/sweep_jobs.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "hal/atomic_file.hpp"
#include "tools/testbed/sweep_grid.hpp"
#include "tools/testbed/sweep_local.hpp"
#include "tools/testbed/sweep_summary.hpp"

namespace testbed::cli {
namespace {

std::string Dir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/sweep_jobs_" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::string Read(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

SweepGrid SmallGrid(int runs) {
  SweepGrid grid;
  grid.name = "small";
  grid.robot = "/r/robot.yaml";
  grid.threads = 2;
  grid.swept_keys = {"k"};
  for (int i = 0; i < runs; ++i) {
    const std::string seed = std::to_string(1 + i / 2), k = i % 2 ? "a b" : "c";
    grid.runs.push_back(SweepRun{"s__seed" + seed + "__k=" + SanitizeName(k),
                                 "s.yaml",
                                 "/s/s.yaml",
                                 static_cast<unsigned long long>(1 + i / 2),
                                 {{"k", k}, {"fixed", "1"}}});
  }
  return grid;
}

// A stand-in for `testbed run`: writes metrics.json from --seed (a per-process wall_seconds) and
// exits 0 for seed 1, 3 (an expectation failed) for seed 2, 1 otherwise.
std::string FakeTestbed(const std::string& dir) {
  const std::string path = dir + "/fake-testbed";
  std::ofstream(path)
      << "#!/bin/sh\n"
         "out= seed=\n"
         "while [ $# -gt 0 ]; do\n"
         "  case \"$1\" in --out) out=$2; shift;; --seed) seed=$2; shift;; esac\n"
         "  shift\n"
         "done\n"
         "echo \"fake run of seed $seed\"\n"
         "pass=true; [ \"$seed\" = 2 ] && pass=false\n"
         "printf '{\"seed\": %s, \"ate_rmse_m\": 0.0%s, \"wall_seconds\": %s, \"ended\": "
         "\"duration\",\\n \"passed\": %s, \"expectations\": {\"ate_rmse_max_m\": {\"value\": "
         "0.0%s, \"limit\": 0.015, \"pass\": %s}}}\\n' \"$seed\" \"$seed\" \"$$\" \"$pass\" "
         "\"$seed\" \"$pass\" > \"$out/metrics.json\"\n"
         "case \"$seed\" in 1) exit 0;; 2) exit 3;; *) exit 1;; esac\n";
  std::filesystem::permissions(path, std::filesystem::perms::owner_all);
  return path;
}

TEST(SweepJobs, QuotesForTheShell) {
  EXPECT_EQ(ShellQuote("plain/path-1.yaml"), "plain/path-1.yaml");
  EXPECT_EQ(ShellQuote("k=v,w:x@y%z+"), "k=v,w:x@y%z+");
  EXPECT_EQ(ShellQuote(""), "''");
  EXPECT_EQ(ShellQuote("a b"), "'a b'");
  EXPECT_EQ(ShellQuote("it's $HOME"), "'it'\\''s $HOME'");
}

TEST(SweepJobs, JobLineRunsTestbedRunIntoItsFolder) {
  SweepGrid grid = SmallGrid(2);
  grid.duration = "4";
  const std::string d = "/tmp/my dir";
  const std::string r = "'/tmp/my dir/runs/s__seed1__k=a_b";
  EXPECT_EQ(JobLine(grid, grid.runs[1], "/bin/testbed", d),
            "mkdir -p " + r + "' && rm -f " + r + "/exit_code' " + r +
                "/metrics.json' && /bin/testbed run /s/s.yaml --robot /r/robot.yaml --seed 1 "
                "--out " +
                r + "' --threads 2 --duration 4 --set 'k=a b' --set fixed=1 > " + r +
                "/log.txt' 2>&1; echo $? > " + r + "/exit_code'");
  const std::string jobs = JobsText(grid, "/bin/testbed", d);
  EXPECT_EQ(jobs, JobLine(grid, grid.runs[0], "/bin/testbed", d) + "\n" +
                      JobLine(grid, grid.runs[1], "/bin/testbed", d) + "\n");
}

TEST(SweepJobs, SbatchArrayCoversEveryLine) {
  const std::string script = SbatchScript(SmallGrid(3), "/w/sweep");
  EXPECT_NE(script.find("\n#SBATCH --array=0-2\n"), std::string::npos) << script;
  EXPECT_NE(script.find("\n#SBATCH --cpus-per-task=2\n"), std::string::npos) << script;
  EXPECT_NE(script.find("\n#SBATCH --output=/w/sweep/runs/slurm-%A_%a.out\n"), std::string::npos)
      << script;
  EXPECT_NE(script.find("jobs=/w/sweep/jobs.txt\n"), std::string::npos) << script;
  EXPECT_NE(script.find("line <= 3; line += 3"), std::string::npos) << script;
  EXPECT_EQ(SlurmArrayTasks(1000), 1000);
  EXPECT_EQ(SlurmArrayTasks(2500), 1000);
  const std::string big = SbatchScript(SmallGrid(2500), "/w/my sweep");
  EXPECT_NE(big.find("\n#SBATCH --array=0-999\n"), std::string::npos) << big;
  EXPECT_NE(big.find("line <= 2500; line += 1000"), std::string::npos) << big;
  EXPECT_NE(big.find("\n#SBATCH --output=\"/w/my sweep/runs/slurm-%A_%a.out\"\n"),
            std::string::npos);
}

// Local runner, `bash jobs.txt` and the sbatch script's tasks leave the same exit codes and
// metrics, hence the same summary.csv (timing.csv differs: the fake's wall_seconds is its pid).
TEST(SweepJobs, LocalJobsTxtAndSbatchGiveTheSameSummary) {
  const std::string tmp = Dir("three_ways");
  const std::string fake = FakeTestbed(tmp);
  const SweepGrid grid = SmallGrid(6);
  std::string error;
  std::vector<std::string> summaries, timings;
  for (const std::string how : {"local", "jobs", "sbatch"}) {
    const std::string dir = tmp + "/" + how;
    ASSERT_TRUE(hal::MakeDirectories(dir + "/runs", &error)) << error;
    ASSERT_TRUE(WriteSweepGrid(dir, grid, &error)) << error;
    ASSERT_TRUE(hal::WriteFileAtomically(dir + "/jobs.txt", JobsText(grid, fake, dir), &error));
    ASSERT_TRUE(hal::WriteFileAtomically(dir + "/sweep.sbatch", SbatchScript(grid, dir), &error));
    if (how == std::string("local")) {
      const LocalSweepResult r = RunSweepLocally(grid, dir, fake, 2);
      EXPECT_EQ(r.launched, 6);
      EXPECT_EQ(r.finished, 6);
      EXPECT_FALSE(r.interrupted);
    } else if (how == std::string("jobs")) {
      ASSERT_EQ(std::system(("bash " + ShellQuote(dir + "/jobs.txt")).c_str()), 0);
    } else {
      for (int task = 0; task < SlurmArrayTasks(grid.runs.size()); ++task)
        ASSERT_EQ(std::system(("SLURM_ARRAY_TASK_ID=" + std::to_string(task) + " bash " +
                               ShellQuote(dir + "/sweep.sbatch"))
                                  .c_str()),
                  0);
    }
    SweepGrid read;
    ASSERT_TRUE(ReadSweepGrid(dir, &read, &error)) << error;
    const std::vector<RunOutcome> outcomes = CollectRuns(dir, read);
    const SweepTally t = Tally(outcomes);
    EXPECT_EQ(t.passed, 2) << how;
    EXPECT_EQ(t.expectation_failed, 2) << how;
    EXPECT_EQ(t.errors, 2) << how;
    EXPECT_EQ(SweepExitCode(t), 1);
    EXPECT_EQ(Read(dir + "/runs/s__seed2__k=a_b/exit_code"), "3\n") << how;
    EXPECT_EQ(Read(dir + "/runs/s__seed1__k=c/log.txt"), "fake run of seed 1\n") << how;
    summaries.push_back(SummaryCsv(read, outcomes));
    timings.push_back(TimingCsv(read, outcomes));
  }
  EXPECT_EQ(summaries[0], summaries[1]);
  EXPECT_EQ(summaries[0], summaries[2]);
  EXPECT_NE(timings[0], timings[1]);
  EXPECT_NE(summaries[0].find("\ns__seed2__k=c,s.yaml,2,c,expectation failed,3,0.02,"),
            std::string::npos)
      << summaries[0];
}

TEST(SweepJobs, DefaultJobsDividesTheCpusByTheThreads) {
  EXPECT_GE(DefaultJobs(1), 1);
  EXPECT_EQ(DefaultJobs(100000), 1);
  EXPECT_GE(DefaultJobs(1), DefaultJobs(2));
}

}  // namespace
}  // namespace testbed::cli
