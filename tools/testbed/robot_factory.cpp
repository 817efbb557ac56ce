#include "tools/testbed/robot_factory.hpp"

#include <cmath>
#include <cstdio>
#include <functional>

#include "drivers/kobuki/kobuki_base.hpp"
#include "hal/recording.hpp"
#include "hal/replay_devices.hpp"
#include "hal/text_number.hpp"
#include "hal/trajectory_io.hpp"
#ifdef TESTBED_HAVE_SIM
#include "sim/render/ground_truth_grid.hpp"
#include "sim/sim_config.hpp"
#include "sim/sim_devices.hpp"
#include "sim/simulation.hpp"
#include "tools/testbed/sim_kobuki_loop.hpp"
#endif
#ifdef TESTBED_HAVE_OPENNI2
#include "drivers/openni2/openni2_camera.hpp"
#endif

namespace testbed::cli {
namespace {

using hal::Backend;
using hal::ConfigEntry;
using hal::DeviceConfig;

bool Fail(const ConfigEntry& e, const std::string& what, std::string* error) {
  *error = e.Where() + ": " + what;
  return false;
}

bool EntryInt(const ConfigEntry& e, int* out, std::string* error) {
  long long v = 0;
  if (!hal::ParseInt(e.value, &v) || v < 0 || v > 100000000)
    return Fail(e, "expected a non-negative integer, got '" + e.value + "'", error);
  *out = static_cast<int>(v);
  return true;
}

[[maybe_unused]] bool EntryBool(const ConfigEntry& e, bool* out, std::string* error) {
  if (e.value != "true" && e.value != "false")
    return Fail(e, "expected true or false, got '" + e.value + "'", error);
  *out = e.value == "true";
  return true;
}

// Every key of a device section must be one its backend knows.
bool NoEntries(const DeviceConfig& d, const std::string& why, std::string* error) {
  if (d.entries.empty()) return true;
  return Fail(
      d.entries.front(),
      "unknown key for the " + std::string(hal::BackendName(d.backend)) + " backend (" + why + ")",
      error);
}

[[maybe_unused]] bool ParseKobuki(const DeviceConfig& d, drivers::KobukiOptions* o, bool* emulator,
                                  std::string* error) {
  bool has_port = false;
  for (const ConfigEntry& e : d.entries) {
    const std::string name = e.Name();
    if (name == "port") {
      if (e.value.empty()) return Fail(e, "expected a serial device path or 'emulator'", error);
      *emulator = e.value == "emulator";
      o->port = e.value;
      has_port = true;
    } else if (name == "baud") {
      if (!EntryInt(e, &o->baud, error)) return false;
    } else if (name == "connect_timeout_ms") {
      if (!EntryInt(e, &o->connect_timeout_ms, error)) return false;
    } else if (name == "data_timeout_ms") {
      if (!EntryInt(e, &o->data_timeout_ms, error)) return false;
    } else {
      return Fail(e,
                  "unknown key for the kobuki backend (port, baud, connect_timeout_ms, "
                  "data_timeout_ms)",
                  error);
    }
  }
  if (!has_port) {
    *error = d.backend_entry.Where() +
             ": the kobuki backend needs 'port' (e.g. /dev/ttyUSB0, or "
             "'emulator' with a simulated camera)";
    return false;
  }
  return true;
}

class RobotImpl : public Robot {
 public:
  hal::ScanSource& scans() override { return *source_; }
  hal::DepthCamera* camera() override { return camera_; }
  hal::Base* base() override { return base_; }
  hal::Gyro* gyro() override { return gyro_; }
  bool GroundTruthAt(std::int64_t stamp_ns, slam::Pose2* pose) const override {
    return ground_truth_ && ground_truth_(stamp_ns, pose);
  }
  bool knows_ground_truth() const override { return static_cast<bool>(ground_truth_); }
  bool GroundTruthGrid(double resolution, double band_min_z, double band_max_z,
                       slam::ProbabilityGrid* grid, std::string* error) override {
    return truth_grid_ && truth_grid_(resolution, band_min_z, band_max_z, grid, error);
  }
  const hal::RobotGeometry& geometry() const override { return geometry_; }
  std::string Description() const override { return description_; }
  std::string Summary() const override { return summary_ ? summary_() : ""; }
  std::vector<std::string> Notes() const override { return notes_; }
  hal::MappingOptions::BadStamps AutoBadStamps() const override {
    return carmen ? hal::MappingOptions::BadStamps::kKeep : hal::MappingOptions::BadStamps::kError;
  }

  // Owned parts, in construction order (destroyed in reverse: the scan source first, the simulation
  // last, so no device outlives what it reads).
#ifdef TESTBED_HAVE_SIM
  std::unique_ptr<sim::SimRobot> sim;
  bool sim_realtime = false;
  std::unique_ptr<SimKobukiLoop> kobuki_loop;
#endif
#ifdef TESTBED_HAVE_OPENNI2
  std::unique_ptr<drivers::OpenNI2Camera> openni2;
#endif
  std::unique_ptr<drivers::KobukiBase> kobuki;
  std::unique_ptr<hal::Gyro> kobuki_gyro;
  std::unique_ptr<hal::RecordingReplay> recording;
  std::unique_ptr<hal::CarmenScanSource> carmen;
  std::unique_ptr<hal::DeviceScanSource> device_source;

  hal::ScanSource* source_ = nullptr;
  hal::DepthCamera* camera_ = nullptr;
  hal::Base* base_ = nullptr;
  hal::Gyro* gyro_ = nullptr;
  hal::GroundTruthFn ground_truth_;
  std::function<bool(double, double, double, slam::ProbabilityGrid*, std::string*)> truth_grid_;
  hal::RobotGeometry geometry_;
  std::string description_;
  std::function<std::string()> summary_;
  std::vector<std::string> notes_;
};

std::string Stat(const char* name, long long v) {
  return std::string(name) + " " + std::to_string(v);
}

bool BuildReplay(const hal::RobotConfig& c, RobotImpl* r, std::string* error) {
  const std::string file = c.replay.file.Path();
  hal::ReplayFormat format = c.replay.format;
  if (format == hal::ReplayFormat::kAuto)
    format = hal::IsRecording(file) ? hal::ReplayFormat::kRecording : hal::ReplayFormat::kCarmen;
  if (format == hal::ReplayFormat::kRecording) {
    if (!c.replay.ground_truth.key.empty())
      return Fail(c.replay.ground_truth, "a recording holds its own ground truth", error);
    r->recording = hal::RecordingReplay::Open(file, error);
    if (!r->recording) return false;
    const hal::RecordingHeader& h = r->recording->header();
    r->geometry_ = c.has_geometry ? c.geometry : h.geometry;
    if (c.has_geometry) r->notes_.push_back("the robot file's geometry overrides the recording's");
    r->camera_ = &r->recording->camera();
    r->base_ = &r->recording->base();
    r->gyro_ = c.gyro.backend == Backend::kNone ? nullptr : &r->recording->gyro();
    hal::RecordingReplay* rec = r->recording.get();
    if (h.has_ground_truth)
      r->ground_truth_ = [rec](std::int64_t t, slam::Pose2* p) { return rec->GroundTruthAt(t, p); };
    r->description_ = "replay of the recording " + file + " (robot '" + h.robot_name + "', " +
                      std::to_string(h.intrinsics.width) + "x" +
                      std::to_string(h.intrinsics.height) + " depth)";
    r->summary_ = [rec]() {
      const auto s = rec->stats();
      return Stat("depth frames", s.depth_frames) + ", " + Stat("color frames", s.color_frames) +
             ", " + Stat("encoder samples", s.encoder_samples) + ", " +
             Stat("gyro samples", s.gyro_samples);
    };
    return true;
  }
  // A CARMEN log: scans and odometry, no depth camera (scan and odometry options do not apply).
  hal::CarmenReadOptions read;
  read.flaser_max_range = c.replay.flaser_max_range;
  r->carmen = hal::CarmenScanSource::Open(file, read, error);
  if (!r->carmen) return false;
  if (!c.replay.ground_truth.key.empty()) {
    std::vector<slam::StampedPose> truth;
    if (!hal::ReadTrajectory(c.replay.ground_truth.Path(), &truth, error)) {
      *error = c.replay.ground_truth.Where() + ": " + *error;
      return false;
    }
    r->carmen->SetGroundTruth(std::move(truth));
    hal::CarmenScanSource* source = r->carmen.get();
    r->ground_truth_ = [source](std::int64_t t, slam::Pose2* p) {
      return source->GroundTruthAt(t, p);
    };
  }
  r->source_ = r->carmen.get();
  r->description_ = "replay of the CARMEN log " + file;
  const hal::CarmenScanSource* log = r->carmen.get();
  r->summary_ = [log]() {
    const hal::CarmenStream& s = log->stream();
    std::string line = Stat("laser scans read", static_cast<long long>(log->scans_read())) + ", " +
                       Stat("lines", static_cast<long long>(s.lines())) + ", " +
                       Stat("malformed lines", static_cast<long long>(s.malformed_lines()));
    if (!s.warnings().empty()) line += " (the first: " + s.warnings().front() + ")";
    return line;
  };
  return true;
}

#ifdef TESTBED_HAVE_SIM
bool BuildSim(const hal::RobotConfig& c, RobotImpl* r, std::string* error) {
  sim::SimRobotOptions options;
  if (c.has_sim && !sim::ParseSimRobotOptions(c.sim, c.path, c.sim_base_dir, &options, error))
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
  nominal.wheels = {g.profile.wheel_radius_m, g.profile.track_width_m, g.profile.ticks_per_rev};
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
    if (!ParseKobuki(c.base, &options, &emulator, error)) return false;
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

// The Xtion through OpenNI2, with a real Kobuki base (and its gyro).
bool BuildWithOpenNI2Camera(const hal::RobotConfig& c, RobotImpl* r, std::string* error) {
#ifndef TESTBED_HAVE_OPENNI2
  (void)r;
  *error = c.camera.backend_entry.Where() +
           ": this testbed was built without OpenNI2 (install libopenni2-dev and reconfigure)";
  return false;
#else
  const Backend base = c.base.backend, gyro = c.gyro.backend;
  drivers::OpenNI2CameraOptions options;
  for (const ConfigEntry& e : c.camera.entries) {
    const std::string name = e.Name();
    bool ok = true;
    if (name == "uri") {
      options.uri = e.value;
    } else if (name == "mode") {
      char tail = 0;
      if (std::sscanf(e.value.c_str(), "%dx%d@%d%c", &options.width, &options.height, &options.fps,
                      &tail) != 3 ||
          options.width <= 0 || options.height <= 0 || options.fps <= 0)
        ok = Fail(e, "expected WIDTHxHEIGHT@FPS (640x480@30 or 320x240@60), got '" + e.value + "'",
                  error);
    } else if (name == "color") {
      ok = EntryBool(e, &options.color, error);
    } else if (name == "registration") {
      ok = EntryBool(e, &options.registration, error);
    } else if (name == "read_timeout_ms") {
      ok = EntryInt(e, &options.read_timeout_ms, error);
    } else {
      ok = Fail(
          e,
          "unknown key for the openni2 backend (uri, mode, color, registration, read_timeout_ms)",
          error);
    }
    if (!ok) return false;
  }
  if (base == Backend::kSim) {
    *error =
        c.base.backend_entry.Where() + ": a real camera with a simulated base cannot map one world";
    return false;
  }
  r->openni2 = drivers::MakeOpenNI2Camera(options, nullptr, error);
  if (!r->openni2) {
    *error = c.camera.backend_entry.Where() + ": " + *error;
    return false;
  }
  r->camera_ = r->openni2.get();
  r->description_ =
      "OpenNI2 camera " + r->openni2->info().name + " (" + r->openni2->info().depth_mode + ")";
  drivers::OpenNI2Camera* cam = r->openni2.get();
  r->summary_ = [cam]() {
    const auto s = cam->stats();
    return Stat("frames", s.frames) + ", " + Stat("dropped", s.frames_dropped) + ", " +
           Stat("reconnects", s.reconnects) + ", " + Stat("timeouts", s.timeouts);
  };
  if (base == Backend::kKobuki) {
    drivers::KobukiOptions options_k;
    bool emulator = false;
    if (!ParseKobuki(c.base, &options_k, &emulator, error)) return false;
    if (emulator) {
      *error = c.base.backend_entry.Where() + ": port: emulator needs a simulated camera";
      return false;
    }
    r->kobuki = drivers::MakeKobukiBase(options_k, nullptr, error);
    if (!r->kobuki) {
      *error = c.base.backend_entry.Where() + ": " + *error;
      return false;
    }
    r->base_ = r->kobuki.get();
    if (gyro == Backend::kKobuki) {
      r->kobuki_gyro = r->kobuki->MakeGyro();
      r->gyro_ = r->kobuki_gyro.get();
    }
    r->description_ += ", Kobuki base on " + options_k.port;
    drivers::KobukiBase* kobuki = r->kobuki.get();
    r->summary_ = [kobuki, camera_summary = r->summary_]() {
      const drivers::KobukiStats k = kobuki->Stats();
      return camera_summary() + "; Kobuki: " + Stat("packets", static_cast<long long>(k.packets)) +
             ", " + Stat("bad checksums", static_cast<long long>(k.bad_checksums)) + ", " +
             Stat("dropped samples", static_cast<long long>(k.dropped_samples));
    };
  }
  return true;
#endif
}

}  // namespace

std::unique_ptr<Robot> MakeRobot(const hal::RobotConfig& c, std::string* error) {
  auto r = std::make_unique<RobotImpl>();
  const Backend camera = c.camera.backend;
  if (!c.has_geometry && camera != Backend::kSim && camera != Backend::kReplay) {
    *error = c.path +
             ": missing the geometry section: a real robot's wheel radius, track width, ticks "
             "per revolution and camera height cannot be guessed";
    return nullptr;
  }
  r->geometry_ = c.geometry;
  if (camera == Backend::kReplay) {
    if (!NoEntries(c.camera, "the replay is set in the replay section", error) ||
        !NoEntries(c.base, "the replay is set in the replay section", error) ||
        !NoEntries(c.gyro, "the replay is set in the replay section", error) ||
        !BuildReplay(c, r.get(), error))
      return nullptr;
    if (r->carmen) return r;
  } else if (camera == Backend::kSim) {
    if (!BuildWithSimCamera(c, r.get(), error)) return nullptr;
  } else if (camera == Backend::kOpenNi2) {
    if (!BuildWithOpenNI2Camera(c, r.get(), error)) return nullptr;
  }
  if (!r->camera_ || !r->base_) {
    *error = c.path + ": no backend combination serves both the camera and the base";
    return nullptr;
  }
  r->device_source = std::make_unique<hal::DeviceScanSource>(
      r->camera_, r->base_, r->gyro_, r->geometry_, c.scan, c.odometry,
      slam::RbpfSlam::GateFor(c.slam), r->ground_truth_);
  r->source_ = r->device_source.get();
  return r;
}

}  // namespace testbed::cli
