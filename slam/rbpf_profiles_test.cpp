// The named profiles: lidar is the defaults; depth-camera changes exactly the options the Xtion +
// Kobuki robot files used to copy, to the values they held.
#include "slam/rbpf_profiles.hpp"

#include <gtest/gtest.h>

#include <map>
#include <set>
#include <string>

#include "slam/rbpf_options_fields.hpp"

namespace testbed::slam {
namespace {

// Every option by its own name (aliases, visited after it with the same field, are skipped).
std::map<std::string, double> Values(const RbpfOptions& o) {
  std::map<std::string, double> out;
  std::set<const void*> seen;
  VisitRbpfOptions(o, [&](const char* key, const auto& field) {
    if (seen.insert(&field).second) out[key] = static_cast<double>(field);
  });
  return out;
}

TEST(RbpfProfile, LidarIsTheDefaultsAndDepthCameraChangesItsOwnOptions) {
  RbpfOptions o;
  o.particles = 3;
  ASSERT_TRUE(RbpfProfile("lidar", &o));
  EXPECT_EQ(Values(o), Values(RbpfOptions{}));
  ASSERT_TRUE(RbpfProfile("depth-camera", &o));
  const std::map<std::string, double> expected_changes = {{"particles", 30},
                                                          {"linear_update", 0.25},
                                                          {"angular_update", 0.2},
                                                          {"max_range", 4.0},
                                                          {"max_usable_range", 3.5},
                                                          {"alpha_rot_from_rot", 0.03},
                                                          {"alpha_rot_from_trans", 0.015},
                                                          {"alpha_trans_from_trans", 0.05},
                                                          {"match_prior_weight", 1.0},
                                                          {"match_sweep_max", 0.0},
                                                          {"match_within_reach", 1.0},
                                                          {"normal_radius", 0.3},
                                                          {"match_along_weight", 0.0},
                                                          {"match_free_space_log_odds", -2.0},
                                                          {"odometry_calibration", 1.0},
                                                          {"calibration_drift_sigma", 0.00175},
                                                          {"loop_closure", 1.0},
                                                          {"proposal_sample_scale", 0.1},
                                                          {"proposal_min_sigma_angular", 0.0002},
                                                          {"proposal_min_sigma_linear", 0.001}};
  std::map<std::string, double> expected = Values(RbpfOptions{});
  for (const auto& [key, value] : expected_changes) expected.at(key) = value;
  EXPECT_EQ(Values(o), expected);
  EXPECT_EQ(RbpfOptionsError(o), "");
  const RbpfOptions before = o;
  EXPECT_FALSE(RbpfProfile("sonar", &o));
  EXPECT_EQ(Values(o), Values(before));
  EXPECT_EQ(RbpfProfileNames(), (std::vector<std::string>{"lidar", "depth-camera"}));
}

}  // namespace
}  // namespace testbed::slam
