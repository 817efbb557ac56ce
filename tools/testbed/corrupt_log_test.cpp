#include "tools/testbed/corrupt_log.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace testbed::cli {
namespace {

// Statistics of one component over N samples: the sample mean has standard error sigma / sqrt(N),
// the sample standard deviation ~ sigma / sqrt(2 (N - 1)); tests allow 5 of those.
struct Moments {
  double mean = 0, std_dev = 0;
};
Moments MomentsOf(const std::vector<double>& v) {
  Moments m;
  for (double x : v) m.mean += x;
  m.mean /= v.size();
  for (double x : v) m.std_dev += (x - m.mean) * (x - m.mean);
  m.std_dev = std::sqrt(m.std_dev / (v.size() - 1));
  return m;
}

std::vector<slam::Pose2> RepeatedSteps(const MotionDecomposition& step, int n) {
  std::vector<slam::Pose2> path = {{1.0, -2.0, 0.5}};
  for (int i = 0; i < n; ++i) path.push_back(ApplyMotion(path.back(), step));
  return path;
}

TEST(CorruptLog, DecomposeInvertsApplyMotion) {
  const slam::Pose2 a{1.0, 2.0, 3.0}, b{-0.5, 2.7, -2.9};
  const slam::Pose2 c = ApplyMotion(a, Decompose(a, b, 0.01));
  EXPECT_NEAR(c.x, b.x, 1e-12);
  EXPECT_NEAR(c.y, b.y, 1e-12);
  EXPECT_NEAR(c.theta, b.theta, 1e-12);
  const MotionDecomposition tiny = Decompose(a, {1.001, 2.0, 3.1}, 0.01);
  EXPECT_EQ(tiny.rot1, 0.0);
  EXPECT_NEAR(tiny.rot2, 0.1, 1e-12);
}

TEST(CorruptLog, NoNoiseNoScaleReproducesTheTruth) {
  CorruptOptions o;
  o.a1 = o.a2 = o.a3 = o.a4 = 0.0;
  o.trans_scale = o.rot_scale = 1.0;
  const auto truth = RepeatedSteps({0.3, 0.7, -0.1}, 50);
  const auto odom = CorruptOdometry(truth, o, 3);
  ASSERT_EQ(odom.size(), truth.size());
  for (std::size_t i = 0; i < truth.size(); ++i) {
    EXPECT_NEAR(odom[i].x, truth[i].x, 1e-9);
    EXPECT_NEAR(odom[i].y, truth[i].y, 1e-9);
    EXPECT_NEAR(odom[i].theta, truth[i].theta, 1e-9);
  }
}

TEST(CorruptLog, NoiseAndSystematicErrorMatchTheReadmeModel) {
  const CorruptOptions o;  // README defaults: a1 0.05, a2 0.02, a3 0.05, a4 0.01, x1.01, x0.99
  const MotionDecomposition step{0.3, 1.0, -0.2};
  const int n = 20000;
  const auto odom = CorruptOdometry(RepeatedSteps(step, n), o, 42);
  std::vector<double> rot1, trans, rot2;
  for (int i = 1; i <= n; ++i) {
    const MotionDecomposition m = Decompose(odom[i - 1], odom[i], o.min_trans_for_rot1);
    rot1.push_back(m.rot1);
    trans.push_back(m.trans);
    rot2.push_back(m.rot2);
  }
  const double s_rot1 = o.a1 * 0.3 + o.a2 * 1.0;
  const double s_trans = o.a3 * 1.0 + o.a4 * (0.3 + 0.2);
  const double s_rot2 = o.a1 * 0.2 + o.a2 * 1.0;
  const struct {
    const std::vector<double>& samples;
    double mean, sigma;
  } cases[] = {{rot1, 0.3 * o.rot_scale, s_rot1 * o.rot_scale},
               {trans, 1.0 * o.trans_scale, s_trans * o.trans_scale},
               {rot2, -0.2 * o.rot_scale, s_rot2 * o.rot_scale}};
  for (const auto& c : cases) {
    const Moments m = MomentsOf(c.samples);
    EXPECT_NEAR(m.mean, c.mean, 5 * c.sigma / std::sqrt(n));
    EXPECT_NEAR(m.std_dev, c.sigma, 5 * c.sigma / std::sqrt(2.0 * (n - 1)));
  }
}

TEST(CorruptLog, GmappingModelNoisesTheStepInTheFirstPosesFrame) {
  CorruptOptions o;
  o.model = NoiseModel::kGmapping;
  o.a1 = 0.2, o.a2 = 0.2, o.a3 = 0.1, o.a4 = 0.1;  // slam_gmapping's stt, srt, srr, str
  const slam::Pose2 step{0.8, 0.2, 0.3};
  const int n = 20000;
  std::vector<slam::Pose2> truth = {{1.0, -2.0, 0.5}};
  for (int i = 0; i < n; ++i) truth.push_back(slam::Compose(truth.back(), step));
  const auto odom = CorruptOdometry(truth, o, 42);
  std::vector<double> dx, dy, dtheta;
  for (int i = 1; i <= n; ++i) {
    const slam::Pose2 d = slam::Between(odom[i - 1], odom[i]);
    dx.push_back(d.x);
    dy.push_back(d.y);
    dtheta.push_back(d.theta);
  }
  // GMapping's drawFromMotion: sigma_x = srr |dx| + str |dtheta| + 0.3 srr |dy|, and so on.
  const double s_x = 0.1 * 0.8 + 0.1 * 0.3 + 0.03 * 0.2;
  const double s_y = 0.1 * 0.2 + 0.1 * 0.3 + 0.03 * 0.8;
  const double s_theta = 0.2 * 0.3 + 0.2 * std::hypot(0.8, 0.2);
  const struct {
    const std::vector<double>& samples;
    double mean, sigma;
  } cases[] = {{dx, 0.8 * o.trans_scale, s_x * o.trans_scale},
               {dy, 0.2 * o.trans_scale, s_y * o.trans_scale},
               {dtheta, 0.3 * o.rot_scale, s_theta * o.rot_scale}};
  for (const auto& c : cases) {
    const Moments m = MomentsOf(c.samples);
    EXPECT_NEAR(m.mean, c.mean, 5 * c.sigma / std::sqrt(n));
    EXPECT_NEAR(m.std_dev, c.sigma, 5 * c.sigma / std::sqrt(2.0 * (n - 1)));
  }
}

TEST(CorruptLog, SeededAndDeterministic) {
  const CorruptOptions o;
  const auto truth = RepeatedSteps({0.1, 0.5, 0.1}, 20);
  const auto a = CorruptOdometry(truth, o, 7), b = CorruptOdometry(truth, o, 7),
             c = CorruptOdometry(truth, o, 8);
  EXPECT_EQ(a.back().x, b.back().x);
  EXPECT_EQ(a.back().theta, b.back().theta);
  EXPECT_NE(a.back().x, c.back().x);
}

TEST(CorruptLog, CropKeepsTheCentralBeamsAndRange) {
  slam::LaserScan s;
  s.angle_min = -M_PI / 2;
  s.angle_increment = M_PI / 180;
  s.range_max = 80;
  for (int i = 0; i < 180; ++i) s.ranges.push_back(i % 2 ? 3.5f : 4.0f);
  s.ranges[90] = std::numeric_limits<float>::infinity();
  const slam::LaserScan c = CropScan(s, 58 * M_PI / 180, 4.0);
  ASSERT_EQ(c.ranges.size(), 59u);  // -29 .. +29 degrees
  EXPECT_NEAR(c.angle_min, -29 * M_PI / 180, 1e-12);
  EXPECT_EQ(c.range_max, 4.0);
  EXPECT_EQ(c.ranges[0], 3.5f);           // beam 61 (-29 deg) is odd
  EXPECT_TRUE(std::isinf(c.ranges[1]));   // 4.0 m: at the cropped max range -> no return
  EXPECT_TRUE(std::isinf(c.ranges[29]));  // beam 90 (0 deg) had no return
}

TEST(CorruptLog, KeptScansEveryNth) {
  const std::vector<slam::Pose2> truth(7);
  ScanSpacing s;
  s.every = 3;
  EXPECT_EQ(KeptScans(truth, s), (std::vector<std::size_t>{0, 3, 6}));
}

TEST(CorruptLog, KeptScansByDistanceOrAngleSummedStepByStep) {
  // 0.4 m forward per scan, then three turns of 0.3 rad on the spot.
  const std::vector<slam::Pose2> truth = {{0, 0, 0},     {0.4, 0, 0},   {0.8, 0, 0},  {1.2, 0, 0},
                                          {1.2, 0, 0.3}, {1.2, 0, 0.6}, {1.2, 0, 0.9}};
  ScanSpacing s;
  s.min_distance = 1.0;
  s.min_angle = 0.5;
  // 1.2 m reached at scan 3; 0.6 rad at scan 5; scan 6 has turned only 0.3 since.
  EXPECT_EQ(KeptScans(truth, s), (std::vector<std::size_t>{0, 3, 5}));
}

}  // namespace
}  // namespace testbed::cli
