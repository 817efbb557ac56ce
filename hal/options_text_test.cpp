#include "hal/options_text.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace testbed::hal {
namespace {

TEST(OptionsText, SetsEachTypeAndAliases) {
  slam::RbpfOptions o;
  std::string error;
  ASSERT_TRUE(ApplyRbpfOptionAssignments(
      {"particles=7", "resolution=0.1", "update_every_scan=true", "srr=0.25", "minimumScore=50"},
      "--set", &o, &error))
      << error;
  EXPECT_EQ(o.particles, 7);
  EXPECT_EQ(o.map.resolution, 0.1);
  EXPECT_TRUE(o.update.every_scan);
  EXPECT_EQ(o.motion.trans_from_trans, 0.25);  // srr: translation from translation
  EXPECT_EQ(o.match.min_score, 50.0);
  ASSERT_TRUE(SetRbpfOption("update_every_scan", "0", &o, &error));
  EXPECT_FALSE(o.update.every_scan);
  EXPECT_EQ(CanonicalRbpfOptionName("srr"), "alpha_trans_from_trans");
  EXPECT_EQ(CanonicalRbpfOptionName("particles"), "particles");
  EXPECT_EQ(CanonicalRbpfOptionName("nope"), "");
  // One option under two names: the order would decide, so it is an error.
  EXPECT_FALSE(
      ApplyRbpfOptionAssignments({"srr=0.1", "alpha_trans_from_trans=0.2"}, "--set", &o, &error));
  EXPECT_NE(error.find("keys 'alpha_trans_from_trans' and 'srr' set the same option"),
            std::string::npos)
      << error;
}

TEST(OptionsText, UnknownKeyAndBadValuesNameTheKey) {
  slam::RbpfOptions o;
  const slam::RbpfOptions before = o;
  std::string error;
  EXPECT_FALSE(ApplyRbpfOptionAssignments({"partcles=7"}, "--set", &o, &error));
  EXPECT_NE(error.find("partcles"), std::string::npos) << error;
  EXPECT_FALSE(SetRbpfOption("particles", "7.5", &o, &error));
  EXPECT_NE(error.find("'particles' expects an integer"), std::string::npos) << error;
  EXPECT_FALSE(SetRbpfOption("resolution", "fine", &o, &error));
  EXPECT_NE(error.find("resolution"), std::string::npos) << error;
  EXPECT_FALSE(SetRbpfOption("update_every_scan", "yes", &o, &error));
  EXPECT_FALSE(ApplyRbpfOptionAssignments({"particles=5", "particles=6"}, "--set", &o, &error));
  EXPECT_EQ(error, "--set 'particles=6': key 'particles' given twice");
  EXPECT_FALSE(ApplyRbpfOptionAssignments({"particles"}, "--set", &o, &error));
  EXPECT_NE(error.find("key=value"), std::string::npos) << error;
  EXPECT_EQ(o.particles, before.particles);
  EXPECT_EQ(o.map.resolution, before.map.resolution);
}

TEST(OptionsText, ValidationNamesTheKey) {
  slam::RbpfOptions o;
  std::string error;
  EXPECT_TRUE(ValidateRbpfOptions(o, &error)) << error;
  o.particles = 0;
  EXPECT_FALSE(ValidateRbpfOptions(o, &error));
  EXPECT_NE(error.find("particles"), std::string::npos);
  o = {};
  o.map.resolution = -0.05;
  EXPECT_FALSE(ValidateRbpfOptions(o, &error));
  EXPECT_NE(error.find("resolution"), std::string::npos);
}

TEST(OptionsText, KeysListEveryOption) {
  const auto keys = RbpfOptionKeys();
  for (const char* k : {"particles", "max_usable_range", "stt", "linearUpdate"}) {
    EXPECT_NE(std::find(keys.begin(), keys.end(), k), keys.end()) << k;
  }
}

}  // namespace
}  // namespace testbed::hal
