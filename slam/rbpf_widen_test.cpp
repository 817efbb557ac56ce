// The widened search (RbpfOptions::search.widen_ratio, slam/rbpf_update.cpp) on the synthetic
// room: a slip in one step turns the odometry's heading by more than that step's window holds
// (3 sigma of the motion model), and less than twice it. The first search then explains little of
// the scan; the search over the widened window finds the true heading.
#include <gtest/gtest.h>

#include <cmath>

#include "slam/motion_model.hpp"
#include "slam/rbpf.hpp"
#include "slam/synthetic_room.hpp"

namespace testbed::slam {
namespace {

constexpr int kSlipStep = 30;

// The run with every odometry reading from kSlipStep on turned by `slip` about the reading before:
// the odometry says the base turned `slip` more than it did, as a wheel slip in a turn does.
SyntheticRun Slipped(double slip) {
  SyntheticRun run = MakeSyntheticRun(60, 21);
  const Pose2 pivot = run.odometry[kSlipStep - 1].pose;
  for (std::size_t k = kSlipStep; k < run.odometry.size(); ++k) {
    const Pose2 rest = Between(pivot, run.odometry[k].pose);
    run.odometry[k].pose = Compose(pivot, Compose(Pose2{0.0, 0.0, slip}, rest));
  }
  return run;
}

// The slip step's report and the heading error of the filter's pose there.
struct Outcome {
  UpdateReport slip_step;
  double heading_error = 0.0;
};

Outcome MapSlipped(double slip, double widen_ratio) {
  const SyntheticRun run = Slipped(slip);
  RbpfOptions o;
  o.particles = 10;
  o.update.every_scan = true;
  o.search.recover_ratio = 0.0;  // the whole-circle recovery off: only the widening acts
  o.search.widen_ratio = widen_ratio;
  RbpfSlam slam(o, 5, 1);
  Outcome out;
  for (int k = 0; k <= kSlipStep; ++k) slam.AddScan(run.scans[k], run.odometry[k]);
  out.slip_step = slam.LastUpdate();
  out.heading_error = std::abs(NormalizeAngle(slam.Estimate().theta - run.truth[kSlipStep].theta));
  return out;
}

// Half-width in heading of the slip step's window: 3 sigma of the motion model, at least
// search.min_angular (SearchOptions).
double SlipStepWindow(double slip) {
  const SyntheticRun run = Slipped(slip);
  const RbpfOptions o;
  const MotionModel motion(o.motion);
  const OdometryDelta u =
      DecomposeMotion(run.odometry[kSlipStep - 1].pose, run.odometry[kSlipStep].pose);
  const double three_sigma = o.search.window_sigmas * std::sqrt(motion.RelativeCovariance(u)(2, 2));
  return std::max(three_sigma, o.search.min_angular);
}

TEST(RbpfWiden, ASlipBeyondTheStepsWindowIsFoundInTheWiderOne) {
  const double slip = 0.4;
  const double window = SlipStepWindow(slip);
  ASSERT_GT(slip, window);        // outside the step's window
  ASSERT_LT(slip, 2.0 * window);  // inside the widened one (widen_factor 2)
  const Outcome with = MapSlipped(slip, 0.8);
  const Outcome without = MapSlipped(slip, 0.0);
  // The step's window explains less than 0.8 of what the scans before explained ...
  const UpdateReport& first = without.slip_step;
  EXPECT_FALSE(first.widen_searched);
  EXPECT_LT(first.search_score_fraction, 0.8 * first.search_score_average);
  // ... the widened window at least half of what it lacked, at the true heading.
  const UpdateReport& wide = with.slip_step;
  EXPECT_TRUE(wide.widen_searched);
  EXPECT_TRUE(wide.widened);
  EXPECT_GE(wide.search_score_fraction,
            first.search_score_fraction +
                0.5 * (first.search_score_average - first.search_score_fraction));
  EXPECT_LT(with.heading_error, 0.02);
}

// A match as good as usual never widens: the runs without the slip are the same with and without.
TEST(RbpfWiden, AGoodMatchDoesNotWiden) {
  const Outcome with = MapSlipped(0.0, 0.8);
  const Outcome without = MapSlipped(0.0, 0.0);
  EXPECT_FALSE(with.slip_step.widen_searched);
  EXPECT_EQ(with.heading_error, without.heading_error);
}

}  // namespace
}  // namespace testbed::slam
