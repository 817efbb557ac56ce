// The sweep spec: parsing (paths, seeds, set), errors naming file, line and key, the grid's order
// and run names, and DIR/grid.yaml's round trip.
#include "tools/testbed/sweep_spec.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "hal/robot_config.hpp"
#include "tools/testbed/sweep_grid.hpp"

namespace testbed::cli {
namespace {

std::string Dir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/sweep_spec_" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::string Write(const std::string& dir, const std::string& text) {
  const std::string path = dir + "/spec.yaml";
  std::ofstream(path) << text;
  return path;
}

// The error of loading `text`, "" when it loads.
std::string ErrorOf(const std::string& text) {
  const std::string path = Write(Dir("errors"), text);
  SweepSpec spec;
  std::string error;
  return LoadSweepSpec(path, &spec, &error) ? "" : error;
}

TEST(SweepSpec, ParsesEveryKey) {
  const std::string dir = Dir("keys");
  const std::string path = Write(dir,
                                 "name: my sweep\n"
                                 "scenarios: [a.yaml, ../b/c.yaml, /abs/d.yaml]\n"
                                 "seeds: {from: 3, to: 5}\n"
                                 "robot: robots/r.yaml\n"
                                 "threads: 2\n"
                                 "duration: 12.5\n"
                                 "set:\n  particles: [5, 10]\n  scan.beams: 90\n  one: [x]\n");
  SweepSpec spec;
  std::string error;
  ASSERT_TRUE(LoadSweepSpec(path, &spec, &error)) << error;
  EXPECT_EQ(spec.name, "my sweep");
  EXPECT_EQ(spec.scenarios, (std::vector<std::string>{"a.yaml", "../b/c.yaml", "/abs/d.yaml"}));
  const std::string base = std::filesystem::path(dir).lexically_normal().string();
  const std::string parent = std::filesystem::path(dir).parent_path().string();
  EXPECT_EQ(spec.scenario_paths,
            (std::vector<std::string>{base + "/a.yaml", parent + "/b/c.yaml", "/abs/d.yaml"}));
  EXPECT_EQ(spec.seeds, (std::vector<unsigned long long>{3, 4, 5}));
  EXPECT_EQ(spec.robot, base + "/robots/r.yaml");
  EXPECT_EQ(spec.threads, 2);
  EXPECT_EQ(spec.duration, "12.5");
  ASSERT_EQ(spec.set.size(), 3u);
  EXPECT_EQ(spec.set[0].key, "particles");
  EXPECT_EQ(spec.set[0].values, (std::vector<std::string>{"5", "10"}));
  EXPECT_EQ(spec.set[1].values, (std::vector<std::string>{"90"}));
  EXPECT_EQ(spec.set[2].values, (std::vector<std::string>{"x"}));
}

TEST(SweepSpec, DefaultsNameToTheFileStem) {
  const std::string path = Write(Dir("defaults"), "scenarios: [s.yaml]\nseeds: [7]\n");
  SweepSpec spec;
  std::string error;
  ASSERT_TRUE(LoadSweepSpec(path, &spec, &error)) << error;
  EXPECT_EQ(spec.name, "spec");
  EXPECT_EQ(spec.threads, 1);
  EXPECT_TRUE(spec.robot.empty());
  EXPECT_TRUE(spec.duration.empty());
  EXPECT_TRUE(spec.set.empty());
}

TEST(SweepSpec, ErrorsNameFileLineAndKey) {
  const std::string file = ::testing::TempDir() + "/sweep_spec_errors/spec.yaml";
  EXPECT_EQ(ErrorOf("scenarios: [a.yaml]\nseeds: [1]\nseedz: [2]\n"),
            file +
                ":3: key 'seedz': unknown key (keys: name, scenarios, seeds, robot, threads, "
                "duration, set)");
  EXPECT_EQ(ErrorOf("scenarios: [a.yaml]\nseeds: [1]\nscenarios: [b.yaml]\n"),
            file + ":3: key 'scenarios': given twice");
  EXPECT_EQ(ErrorOf("seeds: [1]\n"), file + ":1: key 'scenarios': missing (required)");
  EXPECT_EQ(ErrorOf("scenarios: []\nseeds: [1]\n"),
            file + ":1: key 'scenarios': the list is empty");
  EXPECT_EQ(ErrorOf("scenarios: [a.yaml]\nseeds:\n  - 1\n  - x\n"),
            file + ":4: key 'seeds': expected non-negative integers, got 'x'");
  EXPECT_EQ(ErrorOf("scenarios: [a.yaml]\nseeds: [1, 2, 1]\n"),
            file + ":2: key 'seeds': '1' is listed twice");
  EXPECT_EQ(ErrorOf("scenarios: [a.yaml]\nseeds: {from: 5, to: 2}\n"),
            file + ":2: key 'seeds.to': must not be below from");
  EXPECT_EQ(ErrorOf("scenarios: [a.yaml]\nseeds: {from: 1, upto: 2}\n"),
            file + ":2: key 'seeds.upto': unknown key (keys of 'seeds': from, to)");
  EXPECT_EQ(ErrorOf("scenarios: [a.yaml]\nseeds: 3\n"), file + ":2: key 'seeds': expected a list");
  EXPECT_EQ(ErrorOf("scenarios: [a.yaml]\nseeds: [1]\nthreads: 0\n"),
            file + ":3: key 'threads': must be at least 1");
  EXPECT_EQ(ErrorOf("scenarios: [a.yaml]\nseeds: [1]\nduration: -1\n"),
            file + ":3: key 'duration': must not be negative, got -1");
  EXPECT_EQ(ErrorOf("scenarios: [a.yaml]\nseeds: [1]\nset:\n  particles: []\n"),
            file + ":4: key 'set.particles': the list is empty");
  EXPECT_EQ(ErrorOf("scenarios: [a.yaml]\nseeds: [1]\nset:\n  a: 1\n  a: 2\n"),
            file + ":5: key 'set.a': given twice");
  EXPECT_EQ(ErrorOf("scenarios: [a.yaml]\nseeds: [1]\nset:\n  a: {b: 1}\n"),
            file + ":4: key 'set.a': expected a value or a list of values");
  EXPECT_EQ(ErrorOf("scenarios: [a.yaml]\nseeds: [1]\nset:\n  a:\n"),
            file + ":4: key 'set.a': has no value");
  EXPECT_EQ(ErrorOf("scenarios: [a.yaml]\nseeds: [1]\nset:\n  a: [1, [2]]\n"),
            file + ":4: key 'set.a': expected plain values in its list");
  EXPECT_EQ(ErrorOf("scenarios: [a.yaml\n"),
            file + ":2: not valid YAML: end of sequence flow not found");
}

TEST(SweepSpec, ExpandsScenarioThenSeedThenSweptKeys) {
  const std::string path = Write(Dir("expand"),
                                 "scenarios: [x/loop.yaml, busy.yml]\nseeds: [2, 1]\n"
                                 "set: {a: [1, 2], fixed: 9, b.c: [p/q, 'r s']}\n");
  SweepSpec spec;
  std::string error;
  ASSERT_TRUE(LoadSweepSpec(path, &spec, &error)) << error;
  const SweepGrid grid = ExpandSweep(spec);
  EXPECT_EQ(grid.swept_keys, (std::vector<std::string>{"a", "b.c"}));
  ASSERT_EQ(grid.constants.size(), 1u);
  EXPECT_EQ(grid.constants[0], (std::pair<std::string, std::string>{"fixed", "9"}));
  ASSERT_EQ(grid.runs.size(), 16u);
  std::vector<std::string> names;
  for (const SweepRun& r : grid.runs) names.push_back(r.name);
  EXPECT_EQ(names[0], "loop__seed2__a=1__b.c=p_q");
  EXPECT_EQ(names[1], "loop__seed2__a=1__b.c=r_s");
  EXPECT_EQ(names[2], "loop__seed2__a=2__b.c=p_q");
  EXPECT_EQ(names[4], "loop__seed1__a=1__b.c=p_q");
  EXPECT_EQ(names[8], "busy__seed2__a=1__b.c=p_q");
  EXPECT_EQ(names[15], "busy__seed1__a=2__b.c=r_s");
  EXPECT_EQ(grid.runs[1].scenario, "x/loop.yaml");
  EXPECT_EQ(grid.runs[1].seed, 2u);
  // Every key is passed on, in file order; the constant is not in the name.
  EXPECT_EQ(grid.runs[1].set, (std::vector<std::pair<std::string, std::string>>{
                                  {"a", "1"}, {"fixed", "9"}, {"b.c", "r s"}}));
}

TEST(SweepSpec, CollidingAndLongNamesStayDistinct) {
  const std::string long_value(200, 'v');
  const std::string path = Write(Dir("names"),
                                 "scenarios: [a/loop.yaml, b/loop.yaml]\nseeds: [1]\n"
                                 "set: {k: [" +
                                     long_value + "1, " + long_value + "2]}\n");
  SweepSpec spec;
  std::string error;
  ASSERT_TRUE(LoadSweepSpec(path, &spec, &error)) << error;
  const SweepGrid grid = ExpandSweep(spec);
  ASSERT_EQ(grid.runs.size(), 4u);
  std::set<std::string> names;
  for (const SweepRun& r : grid.runs) {
    EXPECT_LE(r.name.size(), 130u) << r.name;
    EXPECT_EQ(r.name.rfind("loop__seed1__k=vvv", 0), 0u) << r.name;
    names.insert(r.name);
  }
  EXPECT_EQ(names.size(), 4u);
  EXPECT_EQ(grid.runs[2].name.substr(grid.runs[2].name.size() - 3), "__2");
  EXPECT_EQ(SanitizeName("a b/c\"d=e+f-g.h_i"), "a_b_c_d=e+f-g.h_i");
  EXPECT_EQ(SanitizeName(""), "_");
}

TEST(SweepGridFile, RoundTrips) {
  const std::string dir = Dir("grid");
  const std::string path = Write(dir,
                                 "name: 'with: colon'\nscenarios: [s.yaml]\nseeds: [1, 2]\n"
                                 "robot: r.yaml\nthreads: 3\nduration: 4\n"
                                 "set: {particles: [5, 10], text: 'a \"b\"', yes: 'true'}\n");
  SweepSpec spec;
  std::string error;
  ASSERT_TRUE(LoadSweepSpec(path, &spec, &error)) << error;
  const SweepGrid grid = ExpandSweep(spec);
  ASSERT_TRUE(WriteSweepGrid(dir, grid, &error)) << error;
  SweepGrid back;
  ASSERT_TRUE(ReadSweepGrid(dir, &back, &error)) << error;
  EXPECT_EQ(back.name, grid.name);
  EXPECT_EQ(back.robot, grid.robot);
  EXPECT_EQ(back.threads, 3);
  EXPECT_EQ(back.duration, "4");
  EXPECT_EQ(back.swept_keys, grid.swept_keys);
  EXPECT_EQ(back.constants, grid.constants);
  ASSERT_EQ(back.runs.size(), grid.runs.size());
  for (std::size_t i = 0; i < grid.runs.size(); ++i) {
    EXPECT_EQ(back.runs[i].name, grid.runs[i].name);
    EXPECT_EQ(back.runs[i].scenario, grid.runs[i].scenario);
    EXPECT_EQ(back.runs[i].scenario_path, grid.runs[i].scenario_path);
    EXPECT_EQ(back.runs[i].seed, grid.runs[i].seed);
    EXPECT_EQ(back.runs[i].set, grid.runs[i].set);
  }
  EXPECT_FALSE(ReadSweepGrid(dir + "/nowhere", &back, &error));
  EXPECT_NE(error.find("not a sweep folder"), std::string::npos) << error;
}

// Every spec shipped in scenarios/sweeps/ loads, names scenarios that exist, and each of its
// `set` values is accepted by hal::LoadRobotConfig on the robot file the runs use (its own, else
// robots/sim-restaurant.yaml, which every shipped scenario names): an unknown or ill-typed `slam.`
// key fails here; the `sim.` section's keys are checked only when a run reads them. The tree is
// TESTBED_SOURCE_DIR (CTest sets it), else the working directory.
TEST(SweepSpec, EveryShippedSpecLoads) {
  const char* source = std::getenv("TESTBED_SOURCE_DIR");  // set by CTest; else the cwd
  const std::string root = source ? source : ".";
  int specs = 0;
  for (const auto& entry : std::filesystem::directory_iterator(root + "/scenarios/sweeps")) {
    if (entry.path().extension() != ".yaml") continue;
    ++specs;
    SweepSpec spec;
    std::string error;
    ASSERT_TRUE(LoadSweepSpec(entry.path().string(), &spec, &error)) << error;
    for (const std::string& path : spec.scenario_paths)
      EXPECT_TRUE(std::filesystem::exists(path)) << entry.path() << ": " << path;
    EXPECT_FALSE(ExpandSweep(spec).runs.empty()) << entry.path();
    const std::string robot =
        spec.robot.empty() ? root + "/robots/sim-restaurant.yaml" : spec.robot;
    for (const SweepOption& option : spec.set) {
      for (const std::string& value : option.values) {
        hal::RobotConfig config;
        EXPECT_TRUE(hal::LoadRobotConfig(robot, {option.key + "=" + value}, &config, &error))
            << entry.path() << ": " << error;
      }
    }
  }
  EXPECT_GE(specs, 2);
}

}  // namespace
}  // namespace testbed::cli
