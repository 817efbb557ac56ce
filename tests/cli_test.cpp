// The `testbed` CLI at its error paths: clear messages naming the culprit, non-zero exits, no
// crash.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "tests/run_testbed.hpp"

namespace {

using testbed::testing::FreshDir;
using testbed::testing::ReadAll;
using testbed::testing::Result;
using testbed::testing::RunTestbed;

int CountLines(const std::string& text, char first) {
  int n = 0;
  bool at_start = true;
  for (const char c : text) {
    if (at_start && c == first) ++n;
    at_start = c == '\n';
  }
  return n;
}

const std::string kSlice = std::string(TESTBED_SOURCE_DIR_DEFAULT) + "/tests/data/intel-300";

// `testbed replay --log FIFO --out DIR/out FLAGS` in the background, the FIFO (made in `dir`, a
// fresh folder) fed by the shell command `writer` in the background, then `then` (e.g.
// "sleep 2; kill -INT $pid; "), then waiting for the replay: its output and exit code in `*r`.
void ReplayFromFifo(const std::string& dir, const std::string& flags, const std::string& writer,
                    const std::string& then, Result* r) {
  const std::string fifo = dir + "/log.fifo";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  *r = RunTestbed("replay --log " + fifo + " --out " + dir + "/out " + flags + " 2>&1 & pid=$!; " +
                  writer + " > " + fifo + " 2>/dev/null & " + then + "wait $pid");
}

// Poses in a trajectory file's text (lines but the `#` header).
long Poses(const std::string& trajectory) {
  return std::count(trajectory.begin(), trajectory.end(), '\n') - CountLines(trajectory, '#');
}

// A log that stops coming (a FIFO whose writer hangs after 61 lines): the watchdog ends the run
// after 1 s without a scan and still writes every output, as far as the filter got (the stream
// hands a scan out once a later one is more than 0.5 s after it, so the last few are held).
TEST(Cli, AReplayWhoseLogHangsWritesWhatItMappedWhenTheWatchdogEndsIt) {
  const std::string dir = FreshDir("cli_test_watchdog");
  Result r;
  ASSERT_NO_FATAL_FAILURE(ReplayFromFifo(dir, "--particles 3 --every-scan --threads 1 --watchdog 1",
                                         "(head -n 61 " + kSlice + "/log; sleep 30)", "", &r));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("no progress for"), std::string::npos) << r.output;
  const std::string metrics = ReadAll(dir + "/out/metrics.json");
  EXPECT_NE(metrics.find("\"ended\": \"watchdog\""), std::string::npos) << metrics;
  EXPECT_NE(metrics.find("what was mapped up to scan"), std::string::npos) << metrics;
  const long poses = Poses(ReadAll(dir + "/out/trajectory.txt"));
  EXPECT_GE(poses, 50) << metrics;
  EXPECT_LE(poses, 60) << metrics;
  EXPECT_EQ(ReadAll(dir + "/out/map.pgm").rfind("P5\n", 0), 0u);
  EXPECT_TRUE(std::filesystem::exists(dir + "/out/odometry.txt"));
  std::filesystem::remove_all(dir);
}

// Ctrl-C during a replay whose log keeps coming (a line every 20 ms through a FIFO): the run
// stops after the scan in progress and writes every output, exit 0 (issue 13, finding 1: replay
// used to write nothing, exit 130).
TEST(Cli, AnInterruptedReplayStopsAfterTheScanInProgressAndWritesEverything) {
  const std::string dir = FreshDir("cli_test_sigint");
  Result r;
  ASSERT_NO_FATAL_FAILURE(ReplayFromFifo(
      dir, "--particles 3 --every-scan --threads 1 --watchdog 0",
      "(while read -r line; do echo \"$line\"; sleep 0.02; done < " + kSlice + "/log)",
      "sleep 2; kill -INT $pid; ", &r));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const std::string metrics = ReadAll(dir + "/out/metrics.json");
  EXPECT_NE(metrics.find("\"ended\": \"interrupted\""), std::string::npos) << metrics;
  EXPECT_NE(metrics.find("\"signal\": \"Interrupt\""), std::string::npos) << metrics;
  const long poses = Poses(ReadAll(dir + "/out/trajectory.txt"));
  EXPECT_GT(poses, 5) << metrics;    // what came in the first 2 s
  EXPECT_LT(poses, 290) << metrics;  // not the whole log: it stopped
  EXPECT_EQ(ReadAll(dir + "/out/map.pgm").rfind("P5\n", 0), 0u);
  std::filesystem::remove_all(dir);
}

// Ctrl-C while the log stops coming (its writer holds the FIFO open after one comment line): the
// loop, blocked in the read, cannot see the request, so after the 5 s grace the watcher writes
// every output ("interrupted", nothing mapped). What the outputs hold when scans were mapped is
// the watchdog test's above. Nothing here depends on how fast the filter is.
TEST(Cli, AReplayInterruptedWhileItsLogHangsStillWritesItsOutputs) {
  const std::string dir = FreshDir("cli_test_interrupt");
  Result r;
  ASSERT_NO_FATAL_FAILURE(ReplayFromFifo(dir, "--particles 3 --every-scan --threads 1 --watchdog 0",
                                         "(head -n 1 " + kSlice + "/log; sleep 10)",
                                         "sleep 2; kill -INT $pid; ", &r));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("did not stop within 5 s of Interrupt"), std::string::npos) << r.output;
  const std::string metrics = ReadAll(dir + "/out/metrics.json");
  EXPECT_NE(metrics.find("\"ended\": \"interrupted\""), std::string::npos) << metrics;
  EXPECT_NE(metrics.find("\"signal\": \"Interrupt\""), std::string::npos) << metrics;
  EXPECT_NE(metrics.find("nothing was mapped"), std::string::npos) << metrics;
  for (const char* file : {"trajectory.txt", "odometry.txt", "map.pgm", "map.yaml", "updates.csv"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/out/" + file)) << file;
  std::filesystem::remove_all(dir);
}

TEST(Cli, CorruptReplayEvalEndToEnd) {
  const std::string dir = ::testing::TempDir() + "/cli_test_end_to_end";
  std::filesystem::remove_all(dir);
  // A 40-scan cropped case from the committed slice (its poses are the odometry: a smoke test).
  Result r = RunTestbed("corrupt --log " + kSlice + "/log --out " + dir + "/case --seed 3 --crop " +
                        "--max-scans 40");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(CountLines(ReadAll(dir + "/case/log"), 'R'), 40);  // ROBOTLASER1: cropped geometry
  r = RunTestbed("replay --log " + dir + "/case/log --out " + dir + "/slam --particles 3 " +
                 "--every-scan --threads 1 --set resolution=0.1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string trajectory = ReadAll(dir + "/slam/trajectory.txt");
  EXPECT_EQ(CountLines(trajectory, '#'), 1);
  EXPECT_EQ(std::count(trajectory.begin(), trajectory.end(), '\n'), 41);  // header + 40 poses
  EXPECT_EQ(ReadAll(dir + "/slam/map.yaml").rfind("image: map.pgm\nresolution: 0.1\n", 0), 0u);
  EXPECT_EQ(ReadAll(dir + "/slam/map.pgm").rfind("P5\n", 0), 0u);
  const std::string metrics = ReadAll(dir + "/slam/metrics.json");
  for (const char* key : {"\"scans_read\": 40,", "\"scans_processed\": 40,", "\"wall_seconds\"",
                          "\"update_ms_mean\"", "\"update_ms_p95\"", "\"peak_rss_mb\""}) {
    EXPECT_NE(metrics.find(key), std::string::npos) << key << " in " << metrics;
  }
  r = RunTestbed("eval " + dir + "/case/groundtruth.txt " + dir + "/slam/trajectory.txt --out " +
                 dir + "/eval.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("pairs: 40 of 40"), std::string::npos) << r.output;
  EXPECT_NE(ReadAll(dir + "/eval.json").find("\"ate_rmse_m\": "), std::string::npos);
  std::filesystem::remove_all(dir);
}

// `--scans-log` writes the scans the filter processed as a CARMEN log a peer can map: replayed
// with the same options and seed, it gives the same trajectory, byte for byte (the 300-scan intel
// slice, every scan).
TEST(Cli, AScansLogReplaysToTheSameTrajectory) {
  const std::string dir = FreshDir("cli_test_scans_log");
  const std::string flags = " --every-scan --particles 3 --threads 1";
  const Result first =
      RunTestbed("replay --log " + kSlice + "/log --scans-log --out " + dir + "/a" + flags);
  ASSERT_EQ(first.exit_code, 0) << first.output;
  const Result again =
      RunTestbed("replay --log " + dir + "/a/scans.clf --out " + dir + "/b" + flags);
  ASSERT_EQ(again.exit_code, 0) << again.output;
  const std::string a = ReadAll(dir + "/a/trajectory.txt");
  EXPECT_EQ(Poses(a), 300);
  EXPECT_EQ(a, ReadAll(dir + "/b/trajectory.txt"));
}

TEST(CliErrors, ReplayMissingLogNamesTheFile) {
  const Result r =
      RunTestbed("replay --log /nonexistent/run.log --out " + ::testing::TempDir() + "/x");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("/nonexistent/run.log: cannot open"), std::string::npos) << r.output;
}

TEST(CliErrors, ReplayUnknownOptionKeyIsNamed) {
  const Result r = RunTestbed("replay --log x.log --set partcles=3");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("partcles"), std::string::npos) << r.output;
  const Result bad = RunTestbed("replay --log x.log --set particles=many");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("'particles' expects an integer"), std::string::npos) << bad.output;
  const Result zero = RunTestbed("replay --log x.log --particles 0");
  EXPECT_EQ(zero.exit_code, 2);
  EXPECT_NE(zero.output.find("particles"), std::string::npos) << zero.output;
}

// A second --log (or a flag twice) is an error, not "the last one wins" (issue 13 finding 5).
TEST(CliErrors, AnOptionGivenTwiceIsAnError) {
  const Result r = RunTestbed("replay --log a.log --log b.log");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--log given twice"), std::string::npos) << r.output;
  const Result flag = RunTestbed("replay --log a.log --every-scan --every-scan");
  EXPECT_EQ(flag.exit_code, 2);
  EXPECT_NE(flag.output.find("--every-scan given twice"), std::string::npos) << flag.output;
}

TEST(CliErrors, CorruptNeedsOutAndAReadableLog) {
  Result r = RunTestbed("corrupt --log x.log");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--out"), std::string::npos) << r.output;
  r = RunTestbed("corrupt --log /nonexistent/x.log --out " + ::testing::TempDir() + "/y");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("/nonexistent/x.log"), std::string::npos) << r.output;
}

TEST(CliErrors, EvalMissingOrMalformedTrajectory) {
  Result r = RunTestbed("eval /nonexistent/gt.txt /nonexistent/est.txt");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("/nonexistent/gt.txt"), std::string::npos) << r.output;
  const std::string bad = ::testing::TempDir() + "/cli_error_bad_trajectory.txt";
  FILE* f = std::fopen(bad.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fputs("0 0 0 0\n1 1 oops 0\n", f);
  std::fclose(f);
  r = RunTestbed("eval " + bad + " " + bad);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find(bad + ":2:"), std::string::npos) << r.output;
  r = RunTestbed("eval only-one-file.txt");
  EXPECT_EQ(r.exit_code, 2);
}

// The slice's corrected poses against its corrupted odometry (the log's own pose triples): the
// scans contradict the odometry's relative headings far more (measured on every third pair, 68 of
// 100 used: 0.454 against 4.229 degrees RMS; the corruption's heading noise alone is about 0.05
// rad/rad of turn and 0.02 rad/m of travel per step).
TEST(Cli, ConsistencyRanksCorrectedPosesAboveCorruptedOdometry) {
  const std::string json = ::testing::TempDir() + "/cli_test_consistency.json";
  Result r = RunTestbed("consistency " + kSlice + "/log --traj " + kSlice +
                        "/groundtruth.txt --log-poses --stride 3 --out " + json);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string text = ReadAll(json);
  auto value_after = [&](const std::string& key, std::size_t from) {
    const std::size_t at = text.find(key, from);
    EXPECT_NE(at, std::string::npos) << key << " in " << text;
    return at == std::string::npos ? 0.0 : std::stod(text.substr(at + key.size()));
  };
  const std::size_t second = text.find("(its pose triples)");
  ASSERT_NE(second, std::string::npos) << text;
  EXPECT_GT(value_after("\"pairs_used\": ", 0), 30);
  const double corrected = value_after("\"rms_rot_deg\": ", 0);
  const double odometry = value_after("\"rms_rot_deg\": ", second);
  EXPECT_LT(corrected, 1.0);
  EXPECT_GT(odometry, 3.0 * corrected);
}

TEST(CliErrors, ConsistencyNeedsOnePosePerScan) {
  const std::string bad = ::testing::TempDir() + "/cli_error_short_trajectory.txt";
  std::ofstream(bad) << "0 0 0 0\n1 0.1 0 0\n";
  Result r = RunTestbed("consistency " + kSlice + "/log --traj " + bad);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find(bad + ": 2 poses for the 300 scans"), std::string::npos) << r.output;
  r = RunTestbed("consistency " + kSlice + "/log");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("give --traj FILE and/or --log-poses"), std::string::npos) << r.output;
}

}  // namespace
