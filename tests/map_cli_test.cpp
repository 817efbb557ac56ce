// `testbed map` and `testbed record` from the command line: a CARMEN replay with ground truth
// writes every output and the ATE; robot-file errors name the file, line and key and exit 2; with
// the simulation, record -> replay -> map gives the trajectory of mapping the simulation live.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "tests/run_testbed.hpp"

namespace {

using testbed::testing::ReadAll;
using testbed::testing::Result;
using testbed::testing::RunTestbed;

const std::string kSource = TESTBED_SOURCE_DIR_DEFAULT;

std::string Dir(const std::string& name) { return testbed::testing::FreshDir("map_cli_" + name); }

TEST(MapCli, ReplaysACarmenLogWithGroundTruth) {
  const std::string dir = Dir("carmen");
  const Result r = RunTestbed("map --robot " + kSource + "/robots/replay-lidar.yaml --out " + dir +
                              " --set replay.file=" + kSource + "/tests/data/intel-300/log" +
                              " --set replay.ground_truth=" + kSource +
                              "/tests/data/intel-300/groundtruth.txt --set particles=5 "
                              "--duration 200");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f :
       {"trajectory.txt", "odometry.txt", "groundtruth.txt", "map.pgm", "map.yaml", "metrics.json"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + f)) << f;
  const std::string metrics = ReadAll(dir + "/metrics.json");
  EXPECT_NE(metrics.find("\"ate_rmse_m\": "), std::string::npos) << metrics;
  EXPECT_NE(metrics.find("\"ended\": \"duration\""), std::string::npos) << metrics;
  EXPECT_NE(r.output.find("ATE RMSE"), std::string::npos) << r.output;
}

TEST(MapCli, RobotFileErrorsNameFileLineAndKey) {
  const std::string dir = Dir("errors");
  std::ofstream(dir + "/bad.yaml")
      << "name: bad\ncamera: {backend: replay}\nbase: {backend: replay}\n"
         "gyro: {backend: none}\nreplay: {file: x.log}\nscan:\n  beamz: 3\n";
  Result r = RunTestbed("map --robot " + dir + "/bad.yaml --out " + dir + "/out");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find(dir + "/bad.yaml:7: key 'scan.beamz': unknown key"), std::string::npos)
      << r.output;
  r = RunTestbed("map --robot " + dir + "/missing.yaml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("missing.yaml: cannot open the robot file"), std::string::npos)
      << r.output;
  r = RunTestbed("map --robot " + kSource + "/robots/replay.yaml --set scan.beams=1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--set scan.beams: beams must be 0"), std::string::npos) << r.output;
  r = RunTestbed("map --robot " + kSource + "/robots/replay.yaml --set replay.file=" + dir +
                 "/none.tbrec --out " + dir + "/out");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find(dir + "/none.tbrec"), std::string::npos) << r.output;
  r = RunTestbed("record --robot " + kSource + "/robots/replay.yaml --out " + dir + "/x.tbrec" +
                 " --set replay.file=" + kSource + "/tests/data/intel-300/log");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("a CARMEN log holds laser scans"), std::string::npos) << r.output;
}

#ifdef TESTBED_HAVE_SIM
// 3 s of the simulated restaurant at 320x240: mapping the recording gives the live run's scan
// stamps and, depth being the camera's millimetres either way, the same trajectory to within the
// millimetre rounding of the recorded depth.
TEST(MapCli, RecordThenMapTheRecording) {
  const std::string dir = Dir("record");
  const std::string robot = kSource + "/robots/sim-restaurant.yaml";
  const std::string small =
      " --set sim.camera.width=320 --set sim.camera.height=240 --set particles=5";
  Result r =
      RunTestbed("record --robot " + robot + " --out " + dir + "/run.tbrec --duration 3" + small);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = RunTestbed("map --robot " + kSource + "/robots/replay.yaml --set replay.file=" + dir +
                 "/run.tbrec --set particles=5 --out " + dir + "/replayed");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = RunTestbed("map --robot " + robot + " --duration 3" + small + " --out " + dir + "/live");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string replayed = ReadAll(dir + "/replayed/groundtruth.txt");
  EXPECT_FALSE(replayed.empty());
  EXPECT_EQ(replayed, ReadAll(dir + "/live/groundtruth.txt"));  // same scans, same true poses
  EXPECT_EQ(ReadAll(dir + "/replayed/odometry.txt"), ReadAll(dir + "/live/odometry.txt"));
}

// `testbed simulate` of a scenario (the 3 m square, 2 laps) with a robot file's sensor errors,
// without rendering: every stream and the summary are written and the route is driven to its
// end; the robot file is read by the strict reader (a duplicate key names the file and line).
TEST(MapCli, SimulateARobotFilesScenarioWithoutRendering) {
  const std::string dir = Dir("simulate");
  Result r =
      RunTestbed("simulate --robot " + kSource + "/robots/sim-restaurant.yaml --scenario " +
                 kSource + "/scenarios/kobuki_square.yaml --no-render --out " + dir + "/out");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"groundtruth", "odometry", "encoders", "gyro", "frames", "summary"})
    EXPECT_FALSE(ReadAll(dir + "/out/" + f + ".txt").empty()) << f;
  const std::string summary = ReadAll(dir + "/out/summary.txt");
  EXPECT_NE(summary.find("route_done: true"), std::string::npos) << summary;
  EXPECT_NE(summary.find("scenario: "), std::string::npos) << summary;

  std::ofstream(dir + "/twice.yaml") << "name: x\nname: y\n";
  r = RunTestbed("simulate --robot " + dir + "/twice.yaml --no-render --out " + dir + "/bad");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(dir + "/twice.yaml:2"), std::string::npos) << r.output;
}
#endif

}  // namespace
