// Scenario files: the shipped ones parse and fit their scenes; malformed ones are rejected with the
// file, the line and the key; people walk their paths exactly.
#include "sim/scenario.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "sim/scenario_runner.hpp"
#include "sim/simulation.hpp"
#include "sim/test_paths.hpp"

namespace testbed::sim {
namespace {

std::string ParseError(const std::string& text) {
  Scenario s;
  std::string error;
  EXPECT_FALSE(ParseScenario(text, "bad.yaml", "scenarios", &s, &error)) << text;
  return error;
}

TEST(ScenarioParse, ShippedScenariosLoadAndFitTheirScenes) {
  for (const char* name :
       {"restaurant_loop", "restaurant_busy", "corridor_loop", "office_loop", "kobuki_square"}) {
    Scenario s;
    std::string error;
    const std::string path = SourcePath(std::string("scenarios/") + name + ".yaml");
    ASSERT_TRUE(LoadScenario(path, &s, &error)) << error;
    SimulationOptions o;
    o.scene_file = s.scene;
    if (!s.profile.empty()) {
      ASSERT_TRUE(LoadRobotProfile(s.profile, &o.profile, &error)) << error;
    }
    auto sim = Simulation::Load(o, &error);
    ASSERT_TRUE(sim) << name << ": " << error;
    EXPECT_TRUE(ScenarioRunner::Validate(s, *sim, &error)) << error;
    EXPECT_FALSE(s.route.waypoints.empty()) << name;
  }
}

TEST(ScenarioParse, FieldsAndRelativePaths) {
  Scenario s;
  std::string error;
  ASSERT_TRUE(ParseScenario(R"(
scene: ../scenes/restaurant.xml
duration_s: 12.5
start: {x: 1, y: -2, yaw_deg: 90}
route: {speed: 0.3, laps: 2, waypoints: [[1, 2], [3, 4]]}
people: [{body: person_1, path: [[0, 0], [1, 0]], pingpong: true}]
moves: [{body: chair_free, at_s: 3, to: [1, 2, 180]}]
faults:
  - {type: encoder_slip, wheel: right, scale: 0.5, from_s: 1, to_s: 2}
  - {type: camera_drop, from_s: 3, to_s: 4}
)",
                            "x.yaml", "scenarios", &s, &error))
      << error;
  EXPECT_EQ(s.scene, "scenarios/../scenes/restaurant.xml");
  EXPECT_DOUBLE_EQ(s.duration_s, 12.5);
  EXPECT_TRUE(s.has_start);
  EXPECT_DOUBLE_EQ(s.start_yaw, M_PI / 2);
  EXPECT_EQ(s.route.laps, 2);
  ASSERT_EQ(s.route.waypoints.size(), 2u);
  EXPECT_DOUBLE_EQ(s.route.waypoints[1].y, 4.0);
  ASSERT_EQ(s.people.size(), 1u);
  EXPECT_TRUE(s.people[0].pingpong);
  ASSERT_EQ(s.moves.size(), 1u);
  EXPECT_DOUBLE_EQ(s.moves[0].yaw, M_PI);
  ASSERT_EQ(s.faults.size(), 2u);
  EXPECT_EQ(s.faults[0].kind, SensorFault::Kind::kEncoderSlip);
  EXPECT_EQ(s.faults[0].wheel, "right");
  EXPECT_EQ(s.faults[1].kind, SensorFault::Kind::kCameraDrop);
}

// A timeout of the scenario fuzz target (fuzz/regressions/scenario/): RouteLength looped over the
// laps, 2^31 times for `laps: 2147483647`; it is now the first lap plus laps - 1 further ones.
TEST(ScenarioParse, RouteLengthOfManyLapsIsImmediate) {
  Scenario s;
  std::string error;
  const char* text =
      "scene: a.xml\n"
      "start: {x: 0, y: -4}\n"
      "route: {laps: 2147483647, waypoints: [[0, 0], [3, 4]]}\n";
  ASSERT_TRUE(ParseScenario(text, "x.yaml", "", &s, &error)) << error;
  // 4 m to the first waypoint and 5 m to the second; each further lap 5 m back and 5 m out.
  EXPECT_EQ(RouteLength(s), 9.0 + 2147483646.0 * 10.0);
  s.route.laps = 2;
  EXPECT_EQ(RouteLength(s), 19.0);
  s.route.laps = 1;
  EXPECT_EQ(RouteLength(s), 9.0);
}

TEST(ScenarioParse, UnknownKeysNameFileLineAndKey) {
  std::string e = ParseError("scene: a.xml\nroute:\n  waypoints: [[0, 0]]\n  sped: 0.4\n");
  EXPECT_NE(e.find("bad.yaml:4:"), std::string::npos) << e;
  EXPECT_NE(e.find("key 'route.sped': unknown key (keys of 'route': speed,"), std::string::npos)
      << e;
  e = ParseError("scene: a.xml\nroute: {waypoint: [[2, 0]]}\n");  // misspelt, not just missing
  EXPECT_NE(e.find("key 'route.waypoint': unknown key"), std::string::npos) << e;
  e = ParseError("scene: a.xml\ndurations: 3\n");
  EXPECT_NE(e.find("bad.yaml:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("'durations'"), std::string::npos) << e;
  e = ParseError("scene: a.xml\nfaults: [{type: camera_drop, from_s: 1, to_s: 2, scale: 1}]\n");
  EXPECT_NE(e.find("key 'faults[0].scale': only applies to an encoder_slip fault"),
            std::string::npos)
      << e;
}

// yaml-cpp accepts a repeated key and reads the first: an error, with the second's line.
TEST(ScenarioParse, ARepeatedKeyIsAnError) {
  std::string e = ParseError("scene: a.xml\nduration_s: 30\nduration_s: 60\n");
  EXPECT_NE(e.find("bad.yaml:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("key 'duration_s': given twice"), std::string::npos) << e;
  e = ParseError("scene: a.xml\nroute:\n  waypoints: [[0, 0]]\n  speed: 0.4\n  speed: 0.5\n");
  EXPECT_NE(e.find("bad.yaml:5:"), std::string::npos) << e;
  EXPECT_NE(e.find("key 'route.speed': given twice"), std::string::npos) << e;
}

TEST(ScenarioParse, BadValuesAreErrors) {
  EXPECT_NE(ParseError("duration_s: 3\n").find("key 'scene': missing (required)"),
            std::string::npos);
  EXPECT_NE(ParseError("scene: a.xml\nduration_s: soon\n")
                .find("key 'duration_s': expected a number, got 'soon'"),
            std::string::npos);
  EXPECT_NE(ParseError("scene: a.xml\nduration_s: -1\n").find("must not be negative"),
            std::string::npos);
  // issue 13, finding 2: 1e12 s overflowed llround in the runner and read as "the stream was
  // empty"; times are bounded to a day at parse time.
  EXPECT_NE(ParseError("scene: a.xml\nduration_s: 1e12\n").find("must be at most 86400 s (a day)"),
            std::string::npos);
  EXPECT_NE(ParseError("scene: a.xml\nroute: {waypoints: [[0, 0]], time_limit_s: 1e12}\n")
                .find("time_limit_s"),
            std::string::npos);
  EXPECT_NE(ParseError("scene: a.xml\nroute: {waypoints: [[0, 0, 1]]}\n").find("list of 2 numbers"),
            std::string::npos);
  EXPECT_NE(ParseError("scene: a.xml\nroute: {laps: 0, waypoints: [[0, 0]]}\n").find("at least 1"),
            std::string::npos);
  EXPECT_NE(ParseError("scene: a.xml\nfaults: [{type: gremlins, from_s: 1, to_s: 2}]\n")
                .find("'gremlins'"),
            std::string::npos);
  EXPECT_NE(ParseError("scene: a.xml\nfaults: [{type: camera_drop, from_s: 2, to_s: 1}]\n")
                .find("must be after from_s"),
            std::string::npos);
  EXPECT_NE(ParseError("scene: a.xml\nfaults: [{type: encoder_slip, wheel: middle, scale: 0, "
                       "from_s: 1, to_s: 2}]\n")
                .find("left, right or both"),
            std::string::npos);
  EXPECT_NE(ParseError("scene: a.xml\npeople: [{body: p, path: [[0, 0]]}]\n").find("at least 2"),
            std::string::npos);
  EXPECT_NE(ParseError("scene: [a\n").find("not valid YAML"), std::string::npos);
  EXPECT_NE(ParseError("- just\n- a list\n").find("expected a mapping"), std::string::npos);
}

TEST(ScenarioParse, MissingFileIsAnError) {
  Scenario s;
  std::string error;
  EXPECT_FALSE(LoadScenario("scenarios/nope.yaml", &s, &error));
  EXPECT_NE(error.find("scenarios/nope.yaml"), std::string::npos) << error;
  // A file beyond 1 MiB is refused before the YAML parser sees it (it takes ~100x in memory).
  const std::string big = ::testing::TempDir() + "big_scenario.yaml";
  std::ofstream(big) << "# " << std::string(2 << 20, 'x') << "\n";
  EXPECT_FALSE(LoadScenario(big, &s, &error));
  EXPECT_NE(error.find("bytes: larger than a scenario can be (1 MiB)"), std::string::npos) << error;
}

TEST(ScenarioValidate, PeopleMustBeMocapAndMovesFreeOrMocap) {
  SimulationOptions o;
  o.scene_file = SourcePath("scenes/restaurant.xml");
  std::string error;
  auto sim = Simulation::Load(o, &error);
  ASSERT_TRUE(sim) << error;
  Scenario s;
  s.file = "x.yaml";
  s.people.push_back({"chair_free", {{0, 0}, {1, 0}}, 1.0, 0.0, false});
  EXPECT_FALSE(ScenarioRunner::Validate(s, *sim, &error));
  EXPECT_NE(error.find("'chair_free' is not a mocap body"), std::string::npos) << error;
  s.people.clear();
  s.moves.push_back({"floor", 1.0, 0, 0, 0});
  EXPECT_FALSE(ScenarioRunner::Validate(s, *sim, &error));
  EXPECT_NE(error.find("'floor' is not a free or mocap body"), std::string::npos) << error;
}

TEST(ScenarioPeople, LoopAndPingpongPositions) {
  PersonPath p{"p", {{0, 0}, {2, 0}, {2, 1}}, 1.0, 1.0, false};
  double x, y, yaw;
  ScenarioRunner::PersonPoseAt(p, 0.5, &x, &y, &yaw);  // before start_s: at the first point
  EXPECT_DOUBLE_EQ(x, 0.0);
  ScenarioRunner::PersonPoseAt(p, 3.5, &x, &y, &yaw);  // 2.5 m along: on the second segment
  EXPECT_NEAR(x, 2.0, 1e-12);
  EXPECT_NEAR(y, 0.5, 1e-12);
  EXPECT_NEAR(yaw, M_PI / 2, 1e-12);
  // Loop: the closing segment (2, 1) -> (0, 0) has length sqrt(5); total 3 + sqrt(5).
  const double total = 3.0 + std::sqrt(5.0);
  ScenarioRunner::PersonPoseAt(p, 1.0 + total + 1.0, &x, &y, &yaw);
  EXPECT_NEAR(x, 1.0, 1e-9);
  EXPECT_NEAR(y, 0.0, 1e-9);
  p.pingpong = true;  // length 3, back after 3 m: at 3.5 m walked it is 0.5 m back from the end
  ScenarioRunner::PersonPoseAt(p, 1.0 + 3.5, &x, &y, &yaw);
  EXPECT_NEAR(x, 2.0, 1e-12);
  EXPECT_NEAR(y, 0.5, 1e-12);
  EXPECT_NEAR(slam::NormalizeAngle(yaw), -M_PI / 2, 1e-12);  // walking back down the segment
}

}  // namespace
}  // namespace testbed::sim
