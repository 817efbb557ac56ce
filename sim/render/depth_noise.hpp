// The structured-light depth camera's errors (Xtion PRO LIVE / Kinect v1), applied to a noise-free
// rendered depth image. Every effect can be switched off; every random draw comes from the
// generator passed in, so the same seed and input give the same image bit for bit.
//
// The effects, in the order they are applied:
//  1. invalid pixels from the clean geometry (a pixel the sensor cannot measure becomes 0):
//     - projector shadow: the IR projector sits `baseline_m` to the camera's right (+x of the
//       optical frame); a surface point hidden from the projector by a nearer surface gets no
//       pattern: the band of missing depth on the left of every foreground object,
//       fx b (1/z_near - 1/z_far) pixels wide (fx of the image at hand);
//     - depth edges: both pixels of every pair of 8-neighbours whose depths differ by more than
//       `edge_jump_ratio` times the nearer one (or where one has nothing there), grown to
//       `edge_radius_px` pixels (the pattern is smeared across the discontinuity);
//     - grazing incidence: surfaces seen at more than `max_incidence_deg` from their normal; the
//       normals are estimated from the image (cross product of the back-projected neighbours'
//       differences); a pixel without a same-surface neighbour along its row or its column (a
//       one-pixel sliver, or a surface so oblique that depth jumps by edge_jump_ratio per pixel)
//       has no normal and is lost;
//  2. axial noise: z += N(0, sigma_z), sigma_z = axial_sigma_coeff z^2 (Khoshelham & Elberink
//     2012: about 1.4 mm at 1 m, 4 cm at 5 m);
//  3. disparity quantisation: the device measures the disparity f b / z in 1/`subpixel_steps`
//     pixel steps, so depth comes in steps of about z^2 / (subpixel_steps f b) (8 f b = 342 m:
//     2.9 mm at 1 m, 36 mm at 3.5 m); f is the sensor's native focal length, whatever the output
//     image size;
//  4. range: no return outside [min_range_m, max_range_m] (tested on the measured depth; pixels
//     whose clean depth is more than 10 sigma plus a quantisation step outside are dropped first,
//     without random draws);
//  5. random dropout: each pixel is lost with probability `dropout_probability` (drawn as
//     geometric gaps between lost pixels: one draw per lost pixel, not one per pixel).
// Cost: proportional to the pixel count; bench/render_bench.cpp BM_DepthNoise times a 640x480
// frame of the restaurant.
#pragma once

#include <random>
#include <string>
#include <vector>

#include "hal/sensor_data.hpp"
#include "sim/render/ziggurat_normal.hpp"

namespace testbed::sim {

struct DepthNoiseOptions {
  bool axial_noise = true;
  double axial_sigma_coeff = 1.4e-3;  ///< 1/m: sigma_z = coeff * z^2 (sigma in m, z in m)

  bool quantisation = true;
  double focal_px = 570.0;      ///< px: the sensor's native focal length (640x480 mode)
  double baseline_m = 0.075;    ///< m: projector to IR camera (also used by the shadow)
  double subpixel_steps = 8.0;  ///< disparity resolution: 1/8 pixel

  bool range_limits = true;
  double min_range_m = 0.8;  ///< m: nearest measurable depth
  double max_range_m = 3.5;  ///< m: farthest (the specification; real units often return up to 5 m)

  bool projector_shadow = true;  ///< uses baseline_m above and the image's fx

  bool edge_dropout = true;
  double edge_jump_ratio = 0.05;  ///< neighbours differing by more than this fraction of the nearer
                                  ///< depth are on two surfaces (a jump)
  int edge_radius_px = 1;         ///< px: pixels this close to a jump are lost

  bool grazing_dropout = true;
  double max_incidence_deg = 80.0;  ///< deg: beyond this angle between ray and normal, no return

  bool random_dropout = true;
  double dropout_probability = 0.005;  ///< per pixel
};

/// Returns an empty string when the options are usable, else what is wrong (e.g. "min_range_m (2)
/// must be below max_range_m (1)").
std::string ValidateDepthNoiseOptions(const DepthNoiseOptions& options);

/// The noise model of one camera: its options and the scratch images reused from frame to frame (a
/// stream of frames then allocates nothing).
class DepthNoise {
 public:
  /// `options` must be valid (ValidateDepthNoiseOptions; asserted).
  explicit DepthNoise(const DepthNoiseOptions& options);

  /// Turns the clean depth image `frame` (z in metres, 0 = nothing hit) into what the sensor would
  /// report, in place; draws from `*rng`.
  void Apply(std::mt19937_64* rng, hal::DepthFrame* frame);

  const DepthNoiseOptions& options() const { return options_; }

 private:
  DepthNoiseOptions options_;
  ZigguratNormal unit_normal_;
  std::vector<char> lost_, edge_, grown_;  // per pixel, sized to the last frame
};

/// One-off form of DepthNoise::Apply (allocates its scratch images).
void ApplyDepthNoise(const DepthNoiseOptions& options, std::mt19937_64* rng,
                     hal::DepthFrame* frame);

/// sigma_z (m) of the axial noise at depth z (m).
inline double AxialSigma(const DepthNoiseOptions& options, double z) {
  return options.axial_sigma_coeff * z * z;
}

/// The depth (m) the device reports for a true depth z (m) after disparity quantisation: disparity
/// f b / z rounded to the nearest 1/subpixel_steps pixel.
double QuantiseDepth(const DepthNoiseOptions& options, double z);

}  // namespace testbed::sim
