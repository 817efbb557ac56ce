#include "sim/sim_devices.hpp"

#include <cmath>
#include <deque>
#include <limits>
#include <random>

#include "sim/gyro_model.hpp"
#include "sim/render/offscreen_renderer.hpp"
#include "sim/scenario_runner.hpp"
#include "sim/simulation.hpp"
#include "sim/wheel_encoders.hpp"

namespace testbed::sim {
namespace {

constexpr std::int64_t kNsPerSecond = 1'000'000'000;

// Stamp of sample `index` of a `rate_hz` stream on the nanosecond grid.
std::int64_t ScheduleNs(std::int64_t index, double rate_hz) {
  return static_cast<std::int64_t>(std::llround(static_cast<double>(index) * 1e9 / rate_hz));
}

// Independent random streams per sensor, all derived from the one seed.
enum Stream : std::uint64_t { kEncoderStream = 1, kGyroStream = 2, kDepthStream = 3 };

}  // namespace

class SimRobotImpl {
 public:
  class ClockDevice : public hal::Clock {
   public:
    explicit ClockDevice(SimRobotImpl* r) : r_(r) {}
    std::int64_t NowNs() const override { return r_->sim->NowNs(); }

   private:
    SimRobotImpl* r_;
  };

  class CameraDevice : public hal::DepthCamera {
   public:
    explicit CameraDevice(SimRobotImpl* r) : r_(r) {}
    hal::CameraIntrinsics Intrinsics() const override { return r_->intrinsics; }
    hal::ReadStatus Read(hal::DepthFrame* depth, hal::ColorFrame* color) override {
      return r_->ReadFrame(depth, color);
    }
    std::int64_t LastStampNs() const override { return r_->last_frame_ns; }
    bool CanRetrieve() const override { return true; }
    hal::ReadStatus Retrieve(hal::DepthFrame* depth, hal::ColorFrame* color) override {
      return r_->RetrieveFrame(depth, color);
    }
    std::string LastError() const override {
      return r_->camera_error.empty() ? r_->retrieve_error : r_->camera_error;
    }

   private:
    SimRobotImpl* r_;
  };

  class BaseDevice : public hal::Base {
   public:
    explicit BaseDevice(SimRobotImpl* r) : r_(r) {}
    hal::ReadStatus ReadEncoders(std::int64_t until_ns,
                                 std::vector<hal::WheelEncoderSample>* out) override {
      return Drain(&r_->encoder_queue, until_ns, out);
    }
    void SetVelocity(const hal::VelocityCommand& command) override {
      if (r_->runner) r_->runner->DisableRoute();
      r_->sim->SetBaseVelocity(command.linear, command.angular);
    }
    std::string LastError() const override { return {}; }

   private:
    SimRobotImpl* r_;
  };

  class GyroDevice : public hal::Gyro {
   public:
    explicit GyroDevice(SimRobotImpl* r) : r_(r) {}
    hal::ReadStatus Read(std::int64_t until_ns, std::vector<hal::GyroSample>* out) override {
      return Drain(&r_->gyro_queue, until_ns, out);
    }
    std::string LastError() const override { return {}; }

   private:
    SimRobotImpl* r_;
  };

  template <typename Sample>
  static hal::ReadStatus Drain(std::deque<Sample>* queue, std::int64_t until_ns,
                               std::vector<Sample>* out) {
    while (!queue->empty() && queue->front().stamp_ns <= until_ns) {
      out->push_back(queue->front());
      queue->pop_front();
    }
    return hal::ReadStatus::kOk;
  }

  SimRobotImpl(const SimRobotOptions& o, std::unique_ptr<Simulation> s,
               std::unique_ptr<ScenarioRunner> run, const RobotProfile& profile)
      : options(o),
        sim(std::move(s)),
        runner(std::move(run)),
        encoders(o.encoders, profile.ticks_per_rev,
                 slam::DeriveStreamSeed(o.seed, kEncoderStream, 0)),
        gyro_model(o.gyro, slam::DeriveStreamSeed(o.seed, kGyroStream, 0)),
        depth_rng(slam::DeriveStreamSeed(o.seed, kDepthStream, 0)),
        depth_noise(o.camera.noise),
        clock_device(this),
        camera_device(this),
        base_device(this),
        gyro_device(this) {
    geometry.profile = profile;
    sim->CameraInBase(geometry.camera_position, geometry.camera_rotation);
  }

  std::int64_t EndNs() const {
    return runner ? runner->EndNs() : std::numeric_limits<std::int64_t>::max();
  }

  void RecordTruth() {
    const std::int64_t now = sim->NowNs();
    if (!truth.empty() && truth.back().stamp_ns == now) return;
    truth.push_back({now, sim->TruePose()});
  }

  // One physics step, then the proprioceptive sensors due at the new time.
  void StepOnce() {
    if (runner) runner->BeforeStep(sim.get());
    sim->Step();
    ++stats.physics_steps;
    SampleDueSensors();
  }

  // Encoder and gyro samples due at the current time (their schedules: k / rate, from t = 0).
  void SampleDueSensors() {
    const std::int64_t now = sim->NowNs();
    if (now >= ScheduleNs(encoder_index, options.encoders.rate_hz)) {
      ++encoder_index;
      double ls = 1.0, rs = 1.0;
      if (runner) runner->EncoderScales(now, &ls, &rs);
      encoder_queue.push_back(
          encoders.Sample(now, sim->LeftWheelAngle(), sim->RightWheelAngle(), ls, rs));
      ++stats.encoder_samples;
      RecordTruth();
    }
    if (now >= ScheduleNs(gyro_index, options.gyro.rate_hz)) {
      ++gyro_index;
      if (!runner || !runner->GyroDropped(now)) {
        gyro_queue.push_back(gyro_model.Sample(now, sim->TrueYawRate()));
        ++stats.gyro_samples;
        RecordTruth();
      }
    }
  }

  bool Failed() const { return runner && !runner->failure().empty(); }

  bool AdvanceTo(std::int64_t until_ns) {
    while (sim->NowNs() < until_ns && sim->NowNs() < EndNs() && !Failed()) StepOnce();
    return sim->NowNs() < EndNs() && !Failed();
  }

  hal::ReadStatus ReadFrame(hal::DepthFrame* depth, hal::ColorFrame* color) {
    if (!camera_error.empty()) return hal::ReadStatus::kError;
    for (;;) {
      const std::int64_t due = ScheduleNs(frame_index, options.camera.rate_hz);
      if (due >= EndNs()) return hal::ReadStatus::kEndOfStream;
      if (!AdvanceTo(due)) {
        if (!Failed()) return hal::ReadStatus::kEndOfStream;
        camera_error = "simulation: " + runner->failure();
        return hal::ReadStatus::kError;
      }
      ++frame_index;
      if (runner && runner->CameraDropped(sim->NowNs())) {
        ++stats.frames_dropped;
        continue;
      }
      break;
    }
    const std::int64_t now = sim->NowNs();
    RecordTruth();
    ++stats.frames;
    last_frame_ns = now;
    // Kinematics refreshed at every frame, images asked or not: the route follower reads them, so
    // the physics (and every sensor's data) does not depend on which frames are rendered.
    if (renderer) sim->UpdateKinematics();
    retrievable = !depth && !color;
    return RenderFrame(depth, color);
  }

  // hal::DepthCamera::Retrieve: the frame last read without images, while the simulation is still
  // at its instant.
  hal::ReadStatus RetrieveFrame(hal::DepthFrame* depth, hal::ColorFrame* color) {
    if (!retrievable || sim->NowNs() != last_frame_ns) {
      // Not sticky like camera_error: the camera still works.
      retrieve_error = "simulated camera: no frame read without its images to retrieve";
      return hal::ReadStatus::kError;
    }
    retrievable = false;
    return RenderFrame(depth, color);
  }

  // The images of the frame at the simulation's instant (last_frame_ns); none when both are null.
  hal::ReadStatus RenderFrame(hal::DepthFrame* depth, hal::ColorFrame* color) {
    const std::int64_t now = last_frame_ns;
    if (depth) {
      depth->stamp_ns = now;
      depth->intrinsics = intrinsics;
      depth->depth_m.clear();
    }
    if (color) {
      color->stamp_ns = now;
      color->width = intrinsics.width;
      color->height = intrinsics.height;
      color->rgb.clear();
    }
    if (!renderer || (!depth && !color)) return hal::ReadStatus::kOk;
    std::string error;
    const bool band = band_end > band_begin;
    const bool rendered =
        band && !color ? renderer->RenderDepthBand(sim->data(), band_begin, band_end, depth, &error)
                       : renderer->Render(sim->data(), depth, color, &error);
    if (!rendered) {
      camera_error = "simulated camera: " + error;
      return hal::ReadStatus::kError;
    }
    if (depth && band && color) CropRows(depth);
    if (depth) {
      depth->stamp_ns = now;
      depth->intrinsics = intrinsics;
      if (options.camera.depth_noise) {
        // One stream per frame: a frame's noise does not depend on which other frames were
        // rendered (the mapping loop renders only the frames its filter uses).
        depth_rng.seed(slam::DeriveStreamSeed(options.seed, kDepthStream,
                                              static_cast<std::uint64_t>(frame_index)));
        depth_noise.Apply(&depth_rng, depth);
      }
    }
    if (color) color->stamp_ns = now;
    return hal::ReadStatus::kOk;
  }

  // Keeps rows [band_begin, band_end) of a full depth frame.
  void CropRows(hal::DepthFrame* depth) const {
    const std::size_t w = static_cast<std::size_t>(depth->intrinsics.width);
    depth->depth_m.erase(depth->depth_m.begin() + static_cast<std::ptrdiff_t>(band_end * w),
                         depth->depth_m.end());
    depth->depth_m.erase(depth->depth_m.begin(),
                         depth->depth_m.begin() + static_cast<std::ptrdiff_t>(band_begin * w));
  }

  SimRobotOptions options;
  std::unique_ptr<Simulation> sim;
  std::unique_ptr<ScenarioRunner> runner;
  std::unique_ptr<OffscreenRenderer> renderer;
  hal::CameraIntrinsics intrinsics;
  WheelEncoderModel encoders;
  GyroModel gyro_model;
  std::mt19937_64 depth_rng;
  DepthNoise depth_noise;  // one per camera: its scratch images are reused from frame to frame
  SimRobotGeometry geometry;
  std::deque<hal::WheelEncoderSample> encoder_queue;
  std::deque<hal::GyroSample> gyro_queue;
  std::vector<slam::StampedPose> truth;
  std::int64_t encoder_index = 0, gyro_index = 0, frame_index = 0;
  std::int64_t last_frame_ns = -1;   // stamp of the last frame delivered (hal::DepthCamera)
  bool retrievable = false;          // that frame was read without images, none retrieved yet
  int band_begin = 0, band_end = 0;  // depth rows delivered (band_rows > 0), else empty
  std::string camera_error;          // the camera failed for good
  std::string retrieve_error;        // the last Retrieve out of turn
  SimRobot::Stats stats;
  ClockDevice clock_device;
  CameraDevice camera_device;
  BaseDevice base_device;
  GyroDevice gyro_device;
};

SimRobot::SimRobot(std::unique_ptr<SimRobotImpl> impl) : impl_(std::move(impl)) {}
SimRobot::~SimRobot() = default;

hal::Clock& SimRobot::clock() { return impl_->clock_device; }
hal::DepthCamera& SimRobot::camera() { return impl_->camera_device; }
hal::Base& SimRobot::base() { return impl_->base_device; }
hal::Gyro& SimRobot::gyro() { return impl_->gyro_device; }
const SimRobotGeometry& SimRobot::geometry() const { return impl_->geometry; }
bool SimRobot::AdvanceTo(std::int64_t until_ns) { return impl_->AdvanceTo(until_ns); }
slam::Pose2 SimRobot::TruePose() const { return impl_->sim->TruePose(); }
const std::vector<slam::StampedPose>& SimRobot::GroundTruth() const { return impl_->truth; }
std::int64_t SimRobot::EndNs() const { return impl_->EndNs(); }
std::string SimRobot::Failure() const {
  return impl_->runner ? impl_->runner->failure() : std::string();
}
Simulation& SimRobot::simulation() { return *impl_->sim; }

SimRobot::Stats SimRobot::stats() const {
  Stats s = impl_->stats;
  if (impl_->runner) {
    s.waypoints_reached = impl_->runner->waypoints_reached();
    s.route_done = impl_->runner->route_done();
  }
  return s;
}

namespace {

bool CheckOptions(const SimRobotOptions& o, std::string* error) {
  const SimCameraOptions& c = o.camera;
  if (!((c.width == 640 && c.height == 480) || (c.width == 320 && c.height == 240))) {
    *error = "simulated camera: resolution must be 640x480 or 320x240, got " +
             std::to_string(c.width) + "x" + std::to_string(c.height);
    return false;
  }
  if (!(c.rate_hz > 0) || !(o.encoders.rate_hz > 0) || !(o.gyro.rate_hz > 0)) {
    *error = "simulated sensors: rates must be positive";
    return false;
  }
  if (c.band_rows < 0 || c.band_rows > c.height) {
    *error = "simulated camera: band_rows must be within 0.." + std::to_string(c.height) +
             ", got " + std::to_string(c.band_rows);
    return false;
  }
  if (const std::string bad = ValidateDepthNoiseOptions(c.noise); !bad.empty()) {
    *error = "simulated camera noise: " + bad;
    return false;
  }
  if (!(o.encoders.tick_noise_fraction >= 0) || !(o.gyro.noise_density >= 0) ||
      !(o.gyro.bias_walk >= 0)) {
    *error = "simulated sensors: noise levels must not be negative";
    return false;
  }
  return true;
}

}  // namespace

std::unique_ptr<SimRobot> MakeSimRobot(const SimRobotOptions& options, std::string* error) {
  if (!CheckOptions(options, error)) return nullptr;
  Scenario scenario;
  bool has_scenario = false;
  if (!options.scenario_file.empty()) {
    if (!LoadScenario(options.scenario_file, &scenario, error)) return nullptr;
    has_scenario = true;
  }
  SimulationOptions so;
  so.scene_file = has_scenario ? scenario.scene : options.scene_file;
  const std::string profile_file =
      !options.profile_file.empty() ? options.profile_file : (has_scenario ? scenario.profile : "");
  if (!profile_file.empty() && !LoadRobotProfile(profile_file, &so.profile, error)) return nullptr;
  so.left_radius_scale = options.encoders.left_radius_scale;
  so.right_radius_scale = options.encoders.right_radius_scale;
  so.track_scale = options.encoders.track_scale;
  so.wheel_friction = options.wheel_friction;
  so.camera_name = options.camera.camera_name;
  so.camera_height_m = options.camera.height_m;
  so.camera_pitch_deg = options.camera.pitch_deg;
  so.realtime = options.realtime;
  std::unique_ptr<Simulation> sim = Simulation::Load(so, error);
  if (!sim) return nullptr;
  std::unique_ptr<ScenarioRunner> runner;
  if (has_scenario) {
    if (!ScenarioRunner::Validate(scenario, *sim, error)) return nullptr;
    if (scenario.has_start)
      sim->SetBasePose(scenario.start_x, scenario.start_y, scenario.start_yaw);
    runner = std::make_unique<ScenarioRunner>(scenario);
  }
  const RobotProfile profile = so.profile;
  auto impl = std::make_unique<SimRobotImpl>(options, std::move(sim), std::move(runner), profile);
  if (options.camera.render) {
    OffscreenRenderer::Options ro;
    ro.width = options.camera.width;
    ro.height = options.camera.height;
    impl->renderer =
        OffscreenRenderer::Create(impl->sim->model(), options.camera.camera_name, ro, error);
    if (!impl->renderer) return nullptr;
    impl->intrinsics = impl->renderer->Intrinsics();
  } else {
    // Same pinhole model as the renderer's: fy from fovy, square pixels, centred principal point.
    const double fovy = impl->sim->model()->cam_fovy[impl->sim->camera_id()] * M_PI / 180.0;
    hal::CameraIntrinsics& k = impl->intrinsics;
    k.width = options.camera.width;
    k.height = options.camera.height;
    k.fy = 0.5 * k.height / std::tan(0.5 * fovy);
    k.fx = k.fy;
    k.cx = 0.5 * (k.width - 1);
    k.cy = 0.5 * (k.height - 1);
  }
  if (const int n = options.camera.band_rows; n > 0) {
    impl->band_begin = (options.camera.height - n) / 2;
    impl->band_end = impl->band_begin + n;
    impl->intrinsics.height = n;
    impl->intrinsics.cy -= impl->band_begin;
  }
  impl->RecordTruth();
  impl->SampleDueSensors();  // the samples of t = 0
  return std::unique_ptr<SimRobot>(new SimRobot(std::move(impl)));
}

}  // namespace testbed::sim
