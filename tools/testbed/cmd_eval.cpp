// `testbed eval GT EST`: ATE after SE(2) alignment and relative errors (slam/trajectory_eval.hpp).
#include <cstdio>

#include "hal/atomic_file.hpp"
#include "hal/text_number.hpp"
#include "hal/trajectory_io.hpp"
#include "slam/trajectory_eval.hpp"
#include "tools/testbed/args.hpp"
#include "tools/testbed/commands.hpp"

namespace testbed::cli {

int RunEval(int argc, char** argv) {
  Args args(
      "eval", "testbed eval GT EST [--out FILE.json] [--associate auto|index|stamp]",
      "Scores the trajectory EST against the ground truth GT (both `t x y theta` files, as\n"
      "`testbed replay` and `testbed corrupt` write them): ATE RMSE after the SE(2) alignment "
      "that\nminimises it, and the relative errors between consecutive poses.");
  args.AddPositional("GT", "ground-truth trajectory file");
  args.AddPositional("EST", "estimated trajectory file");
  args.AddOption("out", "also write the figures to this JSON file");
  args.AddOption("associate",
                 "auto (by timestamp; by index if no stamp matches and the sizes agree), index, "
                 "stamp",
                 "auto");
  args.AddOption("max-dt", "seconds: the largest stamp difference of an association", "0.01");
  if (!args.Parse(argc, argv)) return args.exit_code();
  double max_dt = 0;
  if (!args.GetDouble("max-dt", &max_dt)) return 2;
  const std::string mode = args.Get("associate");
  if ((mode != "auto" && mode != "index" && mode != "stamp") || max_dt < 0) {
    args.PrintError("--associate expects auto, index or stamp and --max-dt >= 0");
    return 2;
  }

  std::vector<slam::StampedPose> gt, est;
  std::string error;
  if (!hal::ReadTrajectory(args.Positional("GT"), &gt, &error) ||
      !hal::ReadTrajectory(args.Positional("EST"), &est, &error)) {
    args.PrintError(error);
    return 1;
  }
  slam::PoseAssociation pairs;
  std::string used = mode;
  bool ok = false;
  const auto max_dt_ns = static_cast<std::int64_t>(max_dt * 1e9);
  if (mode == "index") {
    ok = slam::AssociateByIndex(gt, est, &pairs, &error);
  } else {
    ok = slam::AssociateByStamp(gt, est, max_dt_ns, &pairs, &error);
    used = "stamp";
    if (!ok && mode == "auto" && gt.size() == est.size()) {
      ok = slam::AssociateByIndex(gt, est, &pairs, &error);
      used = "index";
    }
  }
  slam::TrajectoryErrors e;
  if (!ok || !slam::EvaluateTrajectory(gt, est, pairs, &e, &error)) {
    args.PrintError(args.Positional("GT") + " vs " + args.Positional("EST") + ": " + error);
    return 1;
  }
  std::printf("pairs: %zu of %zu estimate poses (association by %s)\n", e.pairs, est.size(),
              used.c_str());
  std::printf("ATE RMSE: %.4f m (max %.4f m, heading RMSE %.3f deg)\n", e.ate_rmse_m, e.ate_max_m,
              e.ate_rot_rmse_deg);
  std::printf("relative translation error: mean %.4f m, std %.4f m\n", e.rel_trans_mean_m,
              e.rel_trans_std_m);
  std::printf("relative rotation error: mean %.3f deg, std %.3f deg\n", e.rel_rot_mean_deg,
              e.rel_rot_std_deg);
  std::printf("along-track scale error: %+.2f %% (negative: the estimate's steps fall short)\n",
              100.0 * e.along_track_scale_error);
  if (args.Has("out")) {
    using hal::FormatDouble;
    const std::string json =
        "{\n  \"pairs\": " + std::to_string(e.pairs) + ",\n  \"association\": \"" + used +
        "\",\n  \"ate_rmse_m\": " + FormatDouble(e.ate_rmse_m) +
        ",\n  \"ate_max_m\": " + FormatDouble(e.ate_max_m) +
        ",\n  \"ate_rot_rmse_deg\": " + FormatDouble(e.ate_rot_rmse_deg) +
        ",\n  \"rel_trans_mean_m\": " + FormatDouble(e.rel_trans_mean_m) +
        ",\n  \"rel_trans_std_m\": " + FormatDouble(e.rel_trans_std_m) +
        ",\n  \"rel_rot_mean_deg\": " + FormatDouble(e.rel_rot_mean_deg) +
        ",\n  \"rel_rot_std_deg\": " + FormatDouble(e.rel_rot_std_deg) +
        ",\n  \"along_track_scale_error\": " + FormatDouble(e.along_track_scale_error) +
        ",\n  \"alignment\": {\"x\": " + FormatDouble(e.alignment.x) +
        ", \"y\": " + FormatDouble(e.alignment.y) +
        ", \"theta\": " + FormatDouble(e.alignment.theta) + "}\n}\n";
    if (!hal::WriteFileAtomically(args.Get("out"), json, &error)) {
      args.PrintError(error);
      return 1;
    }
  }
  return 0;
}

}  // namespace testbed::cli
