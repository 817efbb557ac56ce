// `testbed render`: renders what the robot's depth camera sees in a scene, off-screen, and writes
// DIR/depth.png (16-bit, mm), DIR/depth_color.png (colorised), DIR/color.png (RGB, registered to
// depth) and optionally the scene's ground-truth occupancy grid (DIR/ground_truth.pgm + .yaml).
// Every file is written atomically.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <random>
#include <sstream>
#include <vector>

#include "hal/atomic_file.hpp"
#include "hal/grid_map_io.hpp"
#include "hal/png_image.hpp"
#include "sim/render/depth_images.hpp"
#include "sim/render/depth_noise.hpp"
#include "sim/render/ground_truth_grid.hpp"
#include "sim/render/offscreen_renderer.hpp"
#include "sim/simulation.hpp"
#include "tools/testbed/args.hpp"
#include "tools/testbed/commands.hpp"

namespace testbed::cli {
namespace {

// "x,y,yaw" (metres, metres, radians).
bool ParsePose(const std::string& text, double pose[3]) {
  std::istringstream in(text);
  char c1 = 0, c2 = 0;
  in >> pose[0] >> c1 >> pose[1] >> c2 >> pose[2];
  return in && c1 == ',' && c2 == ',' && (in >> std::ws).eof();
}

bool WriteOutput(const Args& args, const std::string& path, const std::string& bytes) {
  std::string error;
  if (!hal::WriteFileAtomically(path, bytes, &error)) {
    args.PrintError(error);
    return false;
  }
  std::printf("wrote %s\n", path.c_str());
  return true;
}

// What the flags ask for.
struct RenderRequest {
  sim::OffscreenRenderer::Options render;
  unsigned long long seed = 0;
  bool noise_on = true;
  sim::DepthNoiseOptions noise;
  sim::GroundTruthGridOptions grid;
  bool has_pose = false;
  double pose[3] = {0.0, 0.0, 0.0};
};

// The flags into `*r`; false (after printing why) on a bad value.
bool ReadRenderRequest(const Args& args, RenderRequest* r) {
  if (!args.GetInt("width", &r->render.width) || !args.GetInt("height", &r->render.height) ||
      !args.GetUint64("seed", &r->seed) || !args.GetDouble("max-range", &r->noise.max_range_m) ||
      !args.GetDouble("band-min", &r->grid.band_min_z) ||
      !args.GetDouble("band-max", &r->grid.band_max_z) ||
      !args.GetDouble("resolution", &r->grid.resolution)) {
    return false;
  }
  const std::string noise_mode = args.Get("noise");
  if (noise_mode != "on" && noise_mode != "off") {
    args.PrintError("--noise expects on or off, got '" + noise_mode + "'");
    return false;
  }
  r->noise_on = noise_mode == "on";
  if (const std::string why = sim::ValidateDepthNoiseOptions(r->noise); !why.empty()) {
    args.PrintError("--max-range: " + why);
    return false;
  }
  r->has_pose = args.Has("pose");
  if (r->has_pose && !ParsePose(args.Get("pose"), r->pose)) {
    args.PrintError("--pose expects x,y,yaw (e.g. 1.5,-2,0.3), got '" + args.Get("pose") + "'");
    return false;
  }
  return true;
}

// depth.png, depth_color.png and color.png in `out`.
bool WriteImages(const Args& args, const RenderRequest& r, const hal::DepthFrame& depth,
                 const hal::ColorFrame& color, const std::string& out) {
  std::string png, error;
  // Encoding fails only on an inconsistent frame; writing on a missing or read-only folder.
  auto write = [&](bool encoded, const std::string& path) {
    if (!encoded) {
      args.PrintError(path + ": " + error);
      return false;
    }
    return WriteOutput(args, path, png);
  };
  const double color_max = r.noise_on ? r.noise.max_range_m : 8.0;
  const hal::CameraIntrinsics& k = depth.intrinsics;
  std::vector<std::uint16_t> mm;
  std::vector<std::uint8_t> colorised;
  return write(sim::DepthMillimetres(depth, &mm, &error) &&
                   hal::EncodePng16(k.width, k.height, mm, &png, &error),
               out + "/depth.png") &&
         write(sim::ColorizeDepth(depth, color_max, &colorised, &error) &&
                   hal::EncodePng8(k.width, k.height, 3, colorised, &png, &error),
               out + "/depth_color.png") &&
         write(hal::EncodePng8(color.width, color.height, 3, color.rgb, &png, &error),
               out + "/color.png");
}

// ground_truth.pgm + .yaml in `out`: the scene's occupancy in the height band.
bool WriteGroundTruthGrid(const Args& args, const sim::Simulation& simulation,
                          const RenderRequest& r, const std::string& out) {
  std::string error;
  sim::GroundTruthGrid truth;
  if (!sim::RasterizeGroundTruthGrid(simulation.model(), simulation.data(), r.grid, &truth,
                                     &error)) {
    args.PrintError(args.Get("scene") + ": " + error);
    return false;
  }
  for (const std::string& name : truth.skipped_geoms) {
    std::fprintf(stderr,
                 "testbed render: warning: geom '%s' (mesh or height field) is not in the "
                 "ground-truth grid\n",
                 name.c_str());
  }
  if (!hal::WriteGridMap(out + "/ground_truth.pgm", out + "/ground_truth.yaml", truth.grid,
                         &error)) {
    args.PrintError(error);
    return false;
  }
  std::printf(
      "wrote %s/ground_truth.pgm + .yaml: %dx%d cells of %.3f m, %d geoms in the band "
      "%.2f..%.2f m\n",
      out.c_str(), truth.grid.width, truth.grid.height, truth.grid.resolution,
      truth.rasterised_geoms, r.grid.band_min_z, r.grid.band_max_z);
  return true;
}

// What was rendered: the robot's pose, the intrinsics, the time and how many pixels have depth.
void PrintView(const Args& args, const sim::Simulation& simulation,
               const sim::OffscreenRenderer& renderer, const hal::DepthFrame& depth,
               double render_ms, bool noise_on) {
  const hal::CameraIntrinsics k = renderer.Intrinsics();
  const slam::Pose2 robot = simulation.TruePose();
  std::printf("scene %s, camera '%s', robot at x %.3f m, y %.3f m, yaw %.4f rad\n",
              args.Get("scene").c_str(), args.Get("camera").c_str(), robot.x, robot.y, robot.theta);
  std::printf("intrinsics: %dx%d fx %.3f fy %.3f cx %.2f cy %.2f (px); clip planes %.3f..%.1f m\n",
              k.width, k.height, k.fx, k.fy, k.cx, k.cy, renderer.near_m(), renderer.far_m());
  std::size_t valid = 0;
  for (float z : depth.depth_m) valid += z > 0.0f;
  std::printf(
      "rendered in %.1f ms (first frame, includes warm-up); %zu of %zu pixels with depth "
      "(noise %s)\n",
      render_ms, valid, depth.depth_m.size(), noise_on ? "on" : "off");
}

}  // namespace

int RunRender(int argc, char** argv) {
  Args args(
      "render",
      "testbed render --scene FILE --out DIR [--camera NAME] [--width W --height H] [--seed S] "
      "[--noise on|off] [--pose X,Y,YAW] [--grid]",
      "Renders the robot camera's view of a scene off-screen (OSMesa, no display) and writes\n"
      "DIR/depth.png (16-bit depth in mm, 0 = no return), DIR/depth_color.png (colorised depth,\n"
      "black = no return), DIR/color.png (RGB registered to depth); prints the intrinsics. With\n"
      "--grid also DIR/ground_truth.pgm + .yaml, the scene's occupancy in the scan's height band.");
  args.AddOption("scene", "MJCF scene that includes the robot (e.g. scenes/restaurant.xml)", "",
                 true);
  args.AddOption("out", "output folder (created if missing)", "", true);
  args.AddOption("camera", "MJCF camera to render", "xtion");
  args.AddOption("width", "image width, pixels (Xtion: 640 or 320)", "640");
  args.AddOption("height", "image height, pixels (Xtion: 480 or 240)", "480");
  args.AddOption("seed", "seed of the depth noise", "1");
  args.AddOption("noise", "structured-light depth noise: on or off", "on");
  args.AddOption("max-range", "metres: farthest depth returned with noise on (Xtion spec 3.5)",
                 "3.5");
  args.AddOption("pose", "robot pose x,y,yaw (m, m, rad); default: the scene's robot_start");
  args.AddFlag("grid", "also write the ground-truth occupancy grid");
  args.AddOption("band-min", "metres: lowest height in the ground-truth grid", "0.05");
  args.AddOption("band-max", "metres: highest height in the ground-truth grid", "1.2");
  args.AddOption("resolution", "metres per cell of the ground-truth grid", "0.05");
  if (!args.Parse(argc, argv)) return args.exit_code();
  RenderRequest r;
  if (!ReadRenderRequest(args, &r)) return 2;

  sim::SimulationOptions sim_options;
  sim_options.scene_file = args.Get("scene");
  sim_options.camera_name = args.Get("camera");
  std::string error;
  std::unique_ptr<sim::Simulation> simulation = sim::Simulation::Load(sim_options, &error);
  if (!simulation) {
    args.PrintError(error);
    return 1;
  }
  if (r.has_pose) simulation->SetBasePose(r.pose[0], r.pose[1], r.pose[2]);
  simulation->UpdateKinematics();

  auto renderer =
      sim::OffscreenRenderer::Create(simulation->model(), args.Get("camera"), r.render, &error);
  if (!renderer) {
    args.PrintError(sim_options.scene_file + ": " + error);
    return 1;
  }
  hal::DepthFrame depth;
  hal::ColorFrame color;
  const auto start = std::chrono::steady_clock::now();
  if (!renderer->Render(simulation->data(), &depth, &color, &error)) {
    args.PrintError(error);
    return 1;
  }
  const double render_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (r.noise_on) {
    std::mt19937_64 rng(r.seed);
    sim::ApplyDepthNoise(r.noise, &rng, &depth);
  }

  PrintView(args, *simulation, *renderer, depth, render_ms, r.noise_on);

  const std::string out = args.Get("out");
  if (!hal::MakeDirectories(out, &error)) {
    args.PrintError(error);
    return 1;
  }
  if (!WriteImages(args, r, depth, color, out)) return 1;
  if (args.Flag("grid") && !WriteGroundTruthGrid(args, *simulation, r, out)) return 1;
  return 0;
}

}  // namespace testbed::cli
