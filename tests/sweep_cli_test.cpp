// `testbed sweep` from the command line over real `testbed run`s (3 s of the simulated restaurant
// at 320x240): a local sweep's statuses and exit code, the same spec's jobs.txt run by bash (as
// GNU parallel runs each line) then `--collect` giving a byte-identical summary.csv and
// comparison.csv, and the usage and spec errors.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/run_testbed.hpp"

namespace {

using testbed::testing::ReadAll;
using testbed::testing::Result;
using testbed::testing::RunTestbed;

const std::string kSource = TESTBED_SOURCE_DIR_DEFAULT;

std::string Dir(const std::string& name) { return testbed::testing::FreshDir("sweep_cli_" + name); }

int CountLines(const std::string& text) {
  int n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

// Two scenarios (the restaurant loop; beside the spec, the same start with an ATE limit no run
// meets) x seed 1 x particles 5 or 0 (0: a config error, `testbed run` exits 2).
std::string WriteSpec(const std::string& dir) {
  std::ofstream(dir + "/strict.yaml") << "scene: " << kSource << "/scenes/restaurant.xml\n"
                                      << "robot: " << kSource << "/robots/sim-restaurant.yaml\n"
                                      << "start: {x: -6.6, y: -1.65, yaw_deg: 0}\n"
                                      << "route: {speed: 0.45, waypoints: [[5.9, -1.65]]}\n"
                                      << "expect: {ate_rmse_max_m: 0.000001}\n";
  std::ofstream(dir + "/spec.yaml")
      << "name: cli\n"
      << "scenarios: [" << kSource << "/scenarios/restaurant_loop.yaml, strict.yaml]\n"
      << "seeds: [1]\nduration: 3\n"
      << "set: {sim.camera.width: 320, sim.camera.height: 240, particles: [5, 0]}\n";
  return dir + "/spec.yaml";
}

TEST(SweepCli, LocalSweepAndJobsTxtGiveTheSameSummary) {
  const std::string dir = Dir("sweep");
  const std::string spec = WriteSpec(dir);
  Result r = RunTestbed("sweep " + spec + " --out " + dir + "/local --jobs 2");
  EXPECT_EQ(r.exit_code, 1) << r.output;  // the particles=0 runs are errors
  EXPECT_NE(r.output.find("cli: 4 runs: 1 passed, 1 expectation failed, 2 errors, 0 missing"),
            std::string::npos)
      << r.output;
  const std::string summary = ReadAll(dir + "/local/summary.csv");
  ASSERT_EQ(CountLines(summary), 5) << summary;
  EXPECT_NE(summary.find("\nrestaurant_loop__seed1__particles=5," + kSource +
                         "/scenarios/restaurant_loop.yaml,1,5,passed,0,"),
            std::string::npos)
      << summary;
  EXPECT_NE(summary.find("\nrestaurant_loop__seed1__particles=0,"), std::string::npos);
  EXPECT_NE(summary.find("\nstrict__seed1__particles=5,strict.yaml,1,5,expectation failed,3,"),
            std::string::npos)
      << summary;
  EXPECT_NE(summary.find(",ate_rmse_max_m\n"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\nstrict__seed1__particles=0,strict.yaml,1,0,error,2,"),
            std::string::npos)
      << summary;
  // particles=0 against 5: both of its runs errored, so nothing pairs.
  const std::string comparison = ReadAll(dir + "/local/comparison.csv");
  EXPECT_NE(comparison.find("\nparticles,5,0,all,0,2,,,0,,,,0,0,0,,\n"), std::string::npos)
      << comparison;
  EXPECT_NE(r.output.find("particles=0 against 5 (paired by scenario, seed"), std::string::npos)
      << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir + "/local/runs/strict__seed1__particles=5/report.png"));
  const std::string html = ReadAll(dir + "/local/index.html");
  EXPECT_NE(html.find("<h1>Sweep cli</h1>"), std::string::npos);
  EXPECT_NE(html.find("runs/restaurant_loop__seed1__particles=5/report.png"), std::string::npos);
  EXPECT_NE(ReadAll(dir + "/local/runs/strict__seed1__particles=0/log.txt").find("particles"),
            std::string::npos);

  r = RunTestbed("sweep " + spec + " --out " + dir + "/emitted --emit gnu-parallel --jobs 3");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("parallel -j 3 < " + dir + "/emitted/jobs.txt"), std::string::npos)
      << r.output;
  const std::string jobs = ReadAll(dir + "/emitted/jobs.txt");
  EXPECT_EQ(CountLines(jobs), 4) << jobs;
  EXPECT_NE(jobs.find(" run " + dir + "/strict.yaml --seed 1 --out " + dir +
                      "/emitted/runs/strict__seed1__particles=5 --threads 1 --duration 3"),
            std::string::npos)
      << jobs;
  EXPECT_FALSE(std::filesystem::exists(dir + "/emitted/runs/strict__seed1__particles=5"));
  ASSERT_EQ(std::system(("bash " + dir + "/emitted/jobs.txt").c_str()), 0);
  r = RunTestbed("sweep --collect " + dir + "/emitted");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_EQ(ReadAll(dir + "/emitted/summary.csv"), summary);
  EXPECT_EQ(ReadAll(dir + "/emitted/comparison.csv"), comparison);
}

TEST(SweepCli, CollectsWhatFinished) {
  const std::string dir = Dir("collect");
  const std::string spec = WriteSpec(dir);
  Result r = RunTestbed("sweep " + spec + " --out " + dir + " --emit slurm");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("sbatch " + dir + "/sweep.sbatch"), std::string::npos) << r.output;
  const std::string sbatch = ReadAll(dir + "/sweep.sbatch");
  EXPECT_NE(sbatch.find("\n#SBATCH --array=0-3\n"), std::string::npos) << sbatch;
  EXPECT_NE(sbatch.find("\n#SBATCH --cpus-per-task=1\n"), std::string::npos) << sbatch;
  // A result left from an earlier sweep into the folder is not this sweep's.
  std::filesystem::create_directories(dir + "/runs/strict__seed1__particles=0");
  std::ofstream(dir + "/runs/strict__seed1__particles=0/exit_code") << "0\n";
  std::ofstream(dir + "/runs/strict__seed1__particles=0/metrics.json") << "{\"passed\": true}\n";
  r = RunTestbed("sweep " + WriteSpec(dir) + " --out " + dir + " --emit slurm");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = RunTestbed("sweep --collect " + dir);  // nothing ran yet
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("4 runs: 0 passed, 0 expectation failed, 0 errors, 4 missing"),
            std::string::npos)
      << r.output;
  EXPECT_NE(ReadAll(dir + "/summary.csv")
                .find("\nstrict__seed1__particles=0,strict.yaml,1,0,"
                      "missing,,"),
            std::string::npos);
}

TEST(SweepCli, UsageAndSpecErrorsExitTwo) {
  const std::string dir = Dir("errors");
  std::ofstream(dir + "/bad.yaml") << "scenarios: [a.yaml]\nseeds: [1]\nsets: {a: 1}\n";
  Result r = RunTestbed("sweep " + dir + "/bad.yaml --out " + dir + "/out");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find(dir + "/bad.yaml:3: key 'sets': unknown key"), std::string::npos)
      << r.output;
  const std::string spec = WriteSpec(dir);
  r = RunTestbed("sweep " + spec + " --emit make");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--emit expects gnu-parallel or slurm"), std::string::npos) << r.output;
  r = RunTestbed("sweep " + spec + " --jobs 0");
  EXPECT_EQ(r.exit_code, 2);
  r = RunTestbed("sweep --collect " + dir + " --jobs 2");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--collect takes no --jobs"), std::string::npos) << r.output;
  r = RunTestbed("sweep --collect " + dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("not a sweep folder"), std::string::npos) << r.output;
  r = RunTestbed("sweep");
  EXPECT_EQ(r.exit_code, 2);
  r = RunTestbed("sweep --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("byte-identical"), std::string::npos);
}

}  // namespace
