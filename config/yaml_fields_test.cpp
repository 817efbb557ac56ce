// The strict YAML reader on small hand-written documents: each error's exact text (file, line, full
// key path, what was expected), the one scalar grammar, and the flattening of robot files.
#include "config/yaml_fields.hpp"

#include <gtest/gtest.h>

namespace testbed::config {
namespace {

YAML::Node Yaml(const std::string& text) {
  YAML::Node node;
  std::string error;
  EXPECT_TRUE(ParseYaml(text, "t.yaml", &node, &error)) << error;
  return node;
}

TEST(YamlFields, ReadsTypedValuesWithOneGrammar) {
  const YAML::Node root = Yaml("speed: 0.5\ncount: 3\non: 1\noff: false\nname: a\nseed: 7\n");
  YamlFields f(root, "t.yaml", "route");
  double speed = 0.0;
  int count = 0;
  bool on = false, off = true;
  std::string name;
  unsigned long long seed = 0;
  f.PositiveDouble("speed", &speed);
  f.Int("count", &count);
  f.Bool("on", &on);
  f.Bool("off", &off);
  f.String("name", &name);
  f.Uint64("seed", &seed);
  double absent = 9.0;
  f.Double("absent", &absent);
  EXPECT_TRUE(f.Finish()) << f.error();
  EXPECT_EQ(speed, 0.5);
  EXPECT_EQ(count, 3);
  EXPECT_TRUE(on);  // 1 and 0 are booleans, as in robot files and --set (hal::ParseBool)
  EXPECT_FALSE(off);
  EXPECT_EQ(name, "a");
  EXPECT_EQ(seed, 7u);
  EXPECT_EQ(absent, 9.0);  // unchanged
}

// Reads `text` at key path `path` with one getter of each kind; the error.
std::string ErrorOf(const std::string& text, const std::string& path = "route") {
  YamlFields f(Yaml(text), "t.yaml", path);
  double speed = 1.0;
  int count = 0;
  bool on = false;
  f.PositiveDouble("speed", &speed);
  f.Int("count", &count);
  f.Bool("on", &on);
  f.Node("waypoints", true);
  EXPECT_FALSE(f.Finish());
  return f.error();
}

TEST(YamlFields, ErrorsNameFileLineAndFullKey) {
  EXPECT_EQ(ErrorOf("waypoints: []\nspeed: fast\n"),
            "t.yaml:2: key 'route.speed': expected a number, got 'fast'");
  EXPECT_EQ(ErrorOf("waypoints: []\nspeed: 0x10\n"),
            "t.yaml:2: key 'route.speed': expected a number, got '0x10'");
  EXPECT_EQ(ErrorOf("waypoints: []\nspeed: -1\n"),
            "t.yaml:2: key 'route.speed': must be positive, got -1");
  EXPECT_EQ(ErrorOf("waypoints: []\ncount: 2.5\n"),
            "t.yaml:2: key 'route.count': expected an integer, got '2.5'");
  EXPECT_EQ(ErrorOf("waypoints: []\non: yes\n"),
            "t.yaml:2: key 'route.on': expected true or false, got 'yes'");
  EXPECT_EQ(ErrorOf("waypoints: []\nspeed: {a: 1}\n"),
            "t.yaml:2: key 'route.speed': expected a number, got a section");
  EXPECT_EQ(ErrorOf("waypoints: []\nspeed:\n"), "t.yaml:2: key 'route.speed': has no value");
  EXPECT_EQ(ErrorOf("waypoints: []\nsped: 1\n"),
            "t.yaml:2: key 'route.sped': unknown key (keys of 'route': speed, count, on, "
            "waypoints)");
  EXPECT_EQ(ErrorOf("speed: 1\nspeed: 2\n"), "t.yaml:2: key 'route.speed': given twice");
  // A misspelt key is reported before the missing one it probably is.
  EXPECT_EQ(ErrorOf("speed: 1\n", "route"), "t.yaml:1: key 'route.waypoints': missing (required)");
  EXPECT_EQ(ErrorOf("sped: 1\n", ""),
            "t.yaml:1: key 'sped': unknown key (keys: speed, count, on, waypoints)");
  // Seeds span 64 bits (derived ones too); one past is an error.
  YamlFields seeds(Yaml("a: 18446744073709551615\nb: 18446744073709551616\n"), "t.yaml", "");
  unsigned long long a = 0, b = 0;
  seeds.Uint64("a", &a);
  EXPECT_TRUE(seeds.ok()) << seeds.error();
  EXPECT_EQ(a, 18446744073709551615ull);
  seeds.Uint64("b", &b);
  EXPECT_EQ(seeds.error(),
            "t.yaml:2: key 'b': expected a non-negative integer, got '18446744073709551616'");
  EXPECT_EQ(ErrorOf("- 1\n- 2\n", "faults[2]"),
            "t.yaml:1: key 'faults[2]': expected a mapping of keys to values");
}

TEST(YamlFields, ANodeAnOverrideCreatedIsReportedAsTheOverride) {
  YAML::Node root = Yaml("camera: {width: 640}\n");
  root["seed"] = "many";  // as hal/robot_config.cpp applies --set sim.seed=many
  YamlFields f(root, "r.yaml", "sim");
  unsigned long long seed = 0;
  f.Uint64("seed", &seed);
  f.Node("camera");
  EXPECT_FALSE(f.Finish());
  EXPECT_EQ(f.error(), "--set sim.seed: expected a non-negative integer, got 'many'");
}

TEST(YamlFields, SyntaxErrorsAndUnreadableFilesSayWhere) {
  YAML::Node node;
  std::string error;
  EXPECT_FALSE(ParseYaml("a: [1, 2\n", "t.yaml", &node, &error));
  EXPECT_EQ(error.rfind("t.yaml:", 0), 0u) << error;
  EXPECT_NE(error.find("not valid YAML"), std::string::npos) << error;
  EXPECT_FALSE(LoadYamlFile("/nonexistent/x.yaml", "scenario", &node, &error));
  EXPECT_EQ(error.rfind("/nonexistent/x.yaml: cannot open the scenario", 0), 0u) << error;
}

TEST(FlattenYaml, EntersEveryScalarUnderItsDottedKey) {
  const YAML::Node root = Yaml(
      "name: r\ncamera: {backend: sim, uri: x}\ngeometry:\n  camera: {z: 0.4}\nsim: {seed: 3}\n");
  std::vector<hal::ConfigEntry> entries;
  std::string error;
  ASSERT_TRUE(FlattenYaml(root, "", "r.yaml", "robots", {"sim"}, &entries, &error)) << error;
  ASSERT_EQ(entries.size(), 5u);
  EXPECT_EQ(entries[0].key, "name");
  EXPECT_EQ(entries[1].key, "camera.backend");
  EXPECT_EQ(entries[2].key, "camera.uri");
  EXPECT_EQ(entries[2].value, "x");
  EXPECT_EQ(entries[2].line, 2);
  EXPECT_EQ(entries[2].base_dir, "robots");
  EXPECT_EQ(entries[3].key, "geometry.camera.z");
  EXPECT_EQ(entries[3].line, 4);
  EXPECT_EQ(entries[4].key, "sim");
  EXPECT_EQ(entries[4].value, "<section>");
  const auto fails = [](const std::string& text) {
    std::vector<hal::ConfigEntry> entries;
    std::string error;
    EXPECT_FALSE(FlattenYaml(Yaml(text), "", "r.yaml", ".", {"sim"}, &entries, &error));
    return error;
  };
  EXPECT_EQ(fails("camera: {uri: a}\ncamera.uri: b\n"), "r.yaml:2: key 'camera.uri': given twice");
  EXPECT_EQ(fails("scan: {beams: [1, 2]}\n"),
            "r.yaml:1: key 'scan.beams': expected a single value or a section, got a list");
  EXPECT_EQ(fails("scan:\n  beams:\n"), "r.yaml:2: key 'scan.beams': has no value");
  EXPECT_EQ(fails("sim: 3\n"), "r.yaml:1: key 'sim': expected a section");
}

}  // namespace
}  // namespace testbed::config
