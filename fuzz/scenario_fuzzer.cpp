// libFuzzer target: the scenario reader (sim::ParseScenario, sim/scenario.hpp) on arbitrary YAML
// text. The reader must return true or false with an error message, never throw, crash or leak.
// On success the values the runner relies on are checked (sim/scenario.hpp: finite, in range) and
// RouteLength, which `testbed run` computes for every scenario, is evaluated.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz/check.hpp"
#include "sim/scenario.hpp"

using testbed::fuzz::Check;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace testbed::sim;
  const std::string text(reinterpret_cast<const char*>(data), size);
  Scenario s;
  std::string error;
  if (!ParseScenario(text, "scenarios/fuzz.yaml", "scenarios", &s, &error)) {
    Check(!error.empty(), "a rejected scenario has an error message");
    return 0;
  }
  Check(!s.scene.empty(), "a scenario names its scene");
  Check(s.duration_s >= 0.0 && s.duration_s <= kMaxDurationS, "duration in [0, a day]");
  Check(s.route.laps >= 1 && s.route.speed > 0.0 && s.route.tolerance > 0.0, "route limits");
  for (const PersonPath& p : s.people) Check(p.path.size() >= 2 && p.speed > 0.0, "people paths");
  for (const SensorFault& f : s.faults) Check(f.to_s > f.from_s, "fault intervals");
  const double length = RouteLength(s);
  Check(length >= 0.0 && !std::isnan(length), "a route length");
  return 0;
}
