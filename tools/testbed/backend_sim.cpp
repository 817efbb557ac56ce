// The simulation backend: the simulated camera with the simulated base, or with the Kobuki driver
// talking to the emulator on a pseudo-terminal; the simulated or the Kobuki gyro.
#include <cmath>
#include <cstdio>
#include <string>

#include "drivers/kobuki/kobuki_config.hpp"
#include "hal/sim_section.hpp"
#include "tools/testbed/robot_impl.hpp"
#ifdef TESTBED_HAVE_SIM
#include "sim/render/ground_truth_grid.hpp"
#include "sim/sim_config.hpp"
#include "sim/simulation.hpp"
#endif

namespace testbed::cli {
namespace {
using hal::Backend;
}  // namespace

#ifdef TESTBED_HAVE_SIM
namespace {

bool BuildSim(const hal::RobotConfig& c, RobotImpl* r, std::string* error) {
  sim::SimRobotOptions options;
  if (c.has_sim && !sim::ParseSimRobotOptions(c.sim->node, c.path, c.sim_base_dir, &options, error))
    return false;
  if (options.scene_file.empty() && options.scenario_file.empty()) {
    *error = c.path + ": the sim backend needs sim.scenario (or sim.scene)";
    return false;
  }
  r->sim = sim::MakeSimRobot(options, error);
  if (!r->sim) return false;
  r->sim_realtime = options.realtime;
  const sim::SimRobotGeometry& g = r->sim->geometry();
  hal::RobotGeometry nominal;
  nominal.wheels = sim::WheelGeometryOf(g.profile);
  nominal.camera = hal::CameraMountFromOpticalFrame(g.camera_position, g.camera_rotation);
  r->geometry_ = c.has_geometry ? c.geometry : nominal;
  if (c.has_geometry) {
    const auto& a = c.geometry;
    if (std::abs(a.wheels.wheel_radius - nominal.wheels.wheel_radius) > 1e-9 ||
        std::abs(a.wheels.track_width - nominal.wheels.track_width) > 1e-9 ||
        std::abs(a.wheels.ticks_per_revolution - nominal.wheels.ticks_per_revolution) > 1e-9 ||
        std::abs(a.camera.z - nominal.camera.z) > 1e-6 ||
        std::abs(a.camera.pitch - nominal.camera.pitch) > 1e-6) {
      char note[256];
      std::snprintf(
          note, sizeof note,
          "the robot file's geometry differs from the simulated robot's (wheel radius %.4f, "
          "track %.4f, %.2f ticks/rev, camera height %.3f, pitch %.3f): the odometry "
          "believes the file",
          nominal.wheels.wheel_radius, nominal.wheels.track_width,
          nominal.wheels.ticks_per_revolution, nominal.camera.z, nominal.camera.pitch);
      r->notes_.push_back(note);
    }
  }
  sim::SimRobot* robot = r->sim.get();
  r->ground_truth_ = [robot](std::int64_t t, slam::Pose2* p) {
    return hal::InterpolatePose(robot->GroundTruth(), t, 0, p);
  };
  r->truth_grid_ = [robot](double resolution, double band_min_z, double band_max_z,
                           slam::ProbabilityGrid* grid, std::string* error) {
    sim::Simulation& world = robot->simulation();
    world.UpdateKinematics();  // the bodies' poses now (moved chairs where they ended)
    sim::GroundTruthGridOptions o;
    o.resolution = resolution;
    o.band_min_z = band_min_z;
    o.band_max_z = band_max_z;
    // People (the scenes' mocap bodies) walk: they are not part of the map.
    const mjModel* m = world.model();
    for (int b = 0; b < m->nbody; ++b) {
      const char* name = mj_id2name(m, mjOBJ_BODY, b);
      if (m->body_mocapid[b] >= 0 && name) o.exclude_bodies.push_back(name);
    }
    sim::GroundTruthGrid truth;
    if (!sim::RasterizeGroundTruthGrid(m, world.data(), o, &truth, error)) return false;
    *grid = std::move(truth.grid);
    return true;
  };
  r->description_ = "simulation of " +
                    (options.scenario_file.empty() ? options.scene_file : options.scenario_file) +
                    " (seed " + std::to_string(options.seed) +
                    (options.realtime ? ", real time" : "") + ")";
  r->summary_ = [robot]() {
    const sim::SimRobot::Stats s = robot->stats();
    return Stat("simulated s", robot->clock().NowNs() / 1000000000LL) + ", " +
           Stat("frames", s.frames) + " (" + Stat("dropped by faults", s.frames_dropped) + "), " +
           Stat("encoder samples", s.encoder_samples) + ", " +
           Stat("gyro samples", s.gyro_samples) + ", " +
           Stat("waypoints reached", s.waypoints_reached);
  };
  return true;
}

}  // namespace
#endif

// A simulated camera with the simulated base, or the Kobuki driver on the emulator's pty; the
// simulated or the Kobuki gyro.
bool BuildWithSimCamera(const hal::RobotConfig& c, RobotImpl* r, std::string* error) {
#ifndef TESTBED_HAVE_SIM
  (void)r;
  *error = c.camera.backend_entry.Where() +
           ": this testbed was built without the simulation (TESTBED_BUILD_SIM=OFF)";
  return false;
#else
  const Backend base = c.base.backend, gyro = c.gyro.backend;
  if (!NoEntries(c.camera, "the simulated camera is set in the sim section: sim.camera.*", error))
    return false;
  if (base != Backend::kSim && base != Backend::kKobuki) {
    *error = c.base.backend_entry.Where() +
             ": a simulated camera needs a simulated base (sim, or kobuki "
             "with port: emulator)";
    return false;
  }
  if (!BuildSim(c, r, error)) return false;
  r->camera_ = &r->sim->camera();
  if (base == Backend::kSim) {
    if (!NoEntries(c.base, "the simulated base is set in the sim section", error)) return false;
    r->base_ = &r->sim->base();
  }
  if (gyro == Backend::kSim) r->gyro_ = &r->sim->gyro();  // combinations: ParseRobotConfig
  if (base == Backend::kKobuki) {
    drivers::KobukiOptions options;
    bool emulator = false;
    if (!drivers::ReadKobukiSection(c.base, &options, &emulator, error)) return false;
    if (!emulator) {
      *error = c.base.backend_entry.Where() +
               ": a simulated camera with a real Kobuki base cannot map "
               "one world: use port: emulator";
      return false;
    }
    if (!r->sim_realtime) {
      *error = c.base.backend_entry.Where() +
               ": the Kobuki emulator runs on the wall clock: set "
               "sim.realtime: true";
      return false;
    }
    r->kobuki_loop = SimKobukiLoop::Start(r->sim.get(), options, error);
    if (!r->kobuki_loop) return false;
    r->camera_ = &r->kobuki_loop->camera();
    r->base_ = &r->kobuki_loop->base();
    if (gyro == Backend::kKobuki) r->gyro_ = &r->kobuki_loop->gyro();
    r->description_ +=
        ", wheels and gyro through the Kobuki driver and emulator on " + r->kobuki_loop->pty_path();
    SimKobukiLoop* loop = r->kobuki_loop.get();
    r->summary_ = [loop, sim_summary = r->summary_]() {
      const drivers::KobukiStats k = loop->driver_stats();
      return sim_summary() +
             "; Kobuki driver: " + Stat("packets", static_cast<long long>(k.packets)) + ", " +
             Stat("bad checksums", static_cast<long long>(k.bad_checksums)) + ", " +
             Stat("discarded bytes", static_cast<long long>(k.discarded_bytes));
    };
  }
  return true;
#endif
}

}  // namespace testbed::cli
