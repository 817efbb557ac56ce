// Physics speed of the simulation: MuJoCo steps per second (2 ms steps) with the robot driving, for
// each scene, and the whole proprioceptive pipeline (route follower, encoders, gyro, ground truth)
// without rendering. Real time is 500 steps per simulated second.
//   build/bench/sim_physics_bench   (from the repository root, or TESTBED_SOURCE_DIR set)
#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>

#include "sim/sim_devices.hpp"
#include "sim/simulation.hpp"

namespace {

std::string Source(const std::string& relative) {
  return std::string(TESTBED_SOURCE_DIR) + "/" + relative;
}

void BM_PhysicsStep(benchmark::State& state, const char* scene) {
  testbed::sim::SimulationOptions o;
  o.scene_file = Source(scene);
  std::string error;
  auto sim = testbed::sim::Simulation::Load(o, &error);
  if (!sim) {
    state.SkipWithError(error.c_str());
    return;
  }
  sim->SetBaseVelocity(0.4, 0.2);  // a gentle arc: wheel contacts and the servos active
  for (auto _ : state) sim->Step();
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["ngeom"] = sim->model()->ngeom;
}
BENCHMARK_CAPTURE(BM_PhysicsStep, empty, "scenes/empty.xml");
BENCHMARK_CAPTURE(BM_PhysicsStep, restaurant, "scenes/restaurant.xml");
BENCHMARK_CAPTURE(BM_PhysicsStep, corridor_loop, "scenes/corridor_loop.xml");
BENCHMARK_CAPTURE(BM_PhysicsStep, office, "scenes/office.xml");

// One simulated second of restaurant_busy (people, route, encoders, gyro, truth), no rendering.
void BM_ScenarioSecondNoRender(benchmark::State& state) {
  testbed::sim::SimRobotOptions o;
  o.scenario_file = Source("scenarios/restaurant_busy.yaml");
  o.camera.render = false;
  std::string error;
  auto robot = testbed::sim::MakeSimRobot(o, &error);
  if (!robot) {
    state.SkipWithError(error.c_str());
    return;
  }
  std::int64_t t = 0;
  for (auto _ : state) {
    t += 1'000'000'000;
    if (!robot->AdvanceTo(t)) {  // the scenario ended: start it again outside the timing
      state.PauseTiming();
      robot = testbed::sim::MakeSimRobot(o, &error);
      t = 0;
      state.ResumeTiming();
    }
  }
  state.counters["realtime_factor"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ScenarioSecondNoRender)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
