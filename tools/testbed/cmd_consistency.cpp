// `testbed consistency LOG --traj FILE ...`: how consistent trajectories are with the log's own
// scans, without ground truth (slam/scan_consistency.hpp).
#include <cstdio>

#include "hal/atomic_file.hpp"
#include "hal/carmen_log.hpp"
#include "hal/text_number.hpp"
#include "hal/trajectory_io.hpp"
#include "slam/scan_consistency.hpp"
#include "tools/testbed/args.hpp"
#include "tools/testbed/commands.hpp"
#include "tools/testbed/run_report.hpp"

namespace testbed::cli {
namespace {

// The trajectories to score, each with one pose per scan of `log`; false with *error naming the
// file otherwise.
bool ReadTrajectories(const std::vector<std::string>& files, const hal::CarmenLog& log,
                      const std::string& log_path, std::vector<std::string>* names,
                      std::vector<std::vector<slam::Pose2>>* trajectories, std::string* error) {
  for (const std::string& file : files) {
    std::vector<slam::StampedPose> poses;
    if (!hal::ReadTrajectory(file, &poses, error)) return false;
    if (poses.size() != log.scans.size()) {
      *error = file + ": " + std::to_string(poses.size()) + " poses for the " +
               std::to_string(log.scans.size()) + " scans of " + log_path +
               " (expected one pose per scan)";
      return false;
    }
    names->push_back(file);
    trajectories->emplace_back();
    for (const slam::StampedPose& p : poses) trajectories->back().push_back(p.pose);
  }
  return true;
}

}  // namespace

int RunConsistency(int argc, char** argv) {
  Args args("consistency",
            "testbed consistency LOG [--traj FILE ...] [--log-poses] [--gap K] [--stride S] "
            "[--out FILE.json]",
            "For pairs of scans (i, i + K) of the CARMEN log LOG, matches scan i + K against a "
            "grid of\nscan i alone and compares each trajectory's relative pose with the match "
            "(RMS translation\nand heading). No ground truth needed: it shows which of several "
            "trajectories of the same\nscans the scans contradict more, e.g. an estimate against "
            "a corrected log's poses. Pairs\nwhose match the scans do not fix (a corridor) are "
            "left out. Each trajectory holds one pose\nper scan (`t x y theta`, as `testbed "
            "replay --every-scan` and `testbed corrupt` write).");
  args.AddPositional("LOG", "CARMEN log (FLASER or ROBOTLASER1 scans)");
  args.AddRepeated("traj",
                   "trajectory file, one pose per scan; the first one starts the matches and "
                   "decides which pairs the scans fix (put a ground truth first)");
  args.AddFlag("log-poses", "also score the log's own pose triples (a corrected log's poses)");
  args.AddOption("gap", "pairs (i, i + K)", "1");
  args.AddOption("stride", "a pair every S-th scan", "1");
  args.AddOption("out", "also write the figures to this JSON file");
  if (!args.Parse(argc, argv)) return args.exit_code();
  slam::ScanConsistencyOptions options;
  if (!args.GetInt("gap", &options.gap) || !args.GetInt("stride", &options.stride)) return 2;
  if (options.gap < 1 || options.stride < 1) {
    args.PrintError("--gap and --stride must be >= 1");
    return 2;
  }
  const std::vector<std::string> files = args.GetAll("traj");
  if (files.empty() && !args.Flag("log-poses")) {
    args.PrintError("nothing to score: give --traj FILE and/or --log-poses");
    return 2;
  }

  const std::string log_path = args.Positional("LOG");
  hal::CarmenLog log;
  std::string error;
  if (!hal::ReadCarmenLog(log_path, &log, &error)) {
    args.PrintError(error);
    return 1;
  }
  PrintLogWarnings(log.warnings);
  std::vector<std::string> names;
  std::vector<std::vector<slam::Pose2>> trajectories;
  if (!ReadTrajectories(files, log, log_path, &names, &trajectories, &error)) {
    args.PrintError(error);
    return 1;
  }
  if (args.Flag("log-poses")) {
    names.push_back(log_path + " (its pose triples)");
    trajectories.push_back(log.scan_poses);
  }

  const slam::ScanConsistency c = slam::MeasureScanConsistency(log.scans, trajectories, options);
  std::printf("pairs (i, i + %d): %d of %d with a match the scans fix\n", options.gap, c.pairs_used,
              c.pairs_tried);
  if (c.pairs_used == 0) {
    args.PrintError("no pair has a match the scans fix: nothing to compare");
    return 1;
  }
  std::string rows;
  for (std::size_t t = 0; t < names.size(); ++t) {
    std::printf("  RMS vs match: %.4f m, %.3f deg  %s\n", c.rms_trans_m[t], c.rms_rot_deg[t],
                names[t].c_str());
    rows += std::string(t ? ",\n" : "") + "    {\"trajectory\": " + JsonString(names[t]) +
            ", \"rms_trans_m\": " + hal::FormatDouble(c.rms_trans_m[t]) +
            ", \"rms_rot_deg\": " + hal::FormatDouble(c.rms_rot_deg[t]) + "}";
  }
  if (args.Has("out")) {
    const std::string json = "{\n  \"log\": " + JsonString(log_path) +
                             ",\n  \"gap\": " + std::to_string(options.gap) +
                             ",\n  \"pairs_tried\": " + std::to_string(c.pairs_tried) +
                             ",\n  \"pairs_used\": " + std::to_string(c.pairs_used) +
                             ",\n  \"trajectories\": [\n" + rows + "\n  ]\n}\n";
    if (!hal::WriteFileAtomically(args.Get("out"), json, &error)) {
      args.PrintError(error);
      return 1;
    }
  }
  return 0;
}

}  // namespace testbed::cli
