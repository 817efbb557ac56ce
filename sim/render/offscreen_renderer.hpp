// Off-screen rendering of a MuJoCo camera with OSMesa (software OpenGL: no display, no GPU): metric
// depth along the optical axis and a registered RGB image, as an Xtion-like depth camera delivers
// them.
//
// The renderer is created for one model and one named camera and owns its OSMesa context, MuJoCo
// render context and abstract scene. Each call renders the current state of an mjData (poses must
// be up to date: mj_forward or mj_step ran). A full frame gives depth and color; a band of rows
// renders only a short, wide viewport with the band's vertical field of view, which is what a
// virtual laser scan needs and costs a fraction of a full frame.
//
// Not thread-safe: one renderer is used from one thread at a time (its GL context is made current
// at every call, so several renderers may live in one thread).
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <string>
#include <vector>

#include "hal/sensor_data.hpp"

namespace testbed::sim {

class OffscreenRenderer {
 public:
  struct Options {
    int width = 640;   ///< pixels; the Xtion streams 640x480 or 320x240
    int height = 480;  ///< pixels
    /// Tessellation of cylinders, spheres and capsules (MuJoCo's <quality numslices>), raised to at
    /// least this. MuJoCo's default 28 puts a 0.3 m table top up to 1.9 mm inside the true circle
    /// (chord error r (1 - cos(pi / n))); 64 bounds it by 0.12 % of the radius (0.36 mm at 0.3 m).
    int min_slices = 64;
    /// Shadows in color images (a shadow-map pass per light: slow in software GL). Off by default.
    bool shadows = false;
    /// Planar reflections (renders the scene again per reflective plane). Off by default.
    bool reflections = false;
    /// Skybox in color images (depth of sky pixels is 0 either way).
    bool skybox = true;
    /// Drop geoms whose bounding sphere is outside the view before drawing (exact: they could not
    /// cover a pixel). Skipped in renders with shadows or reflections, where they could.
    bool frustum_culling = true;
    /// Subdivision of box faces (MuJoCo's <quality numquads>, default 4: 16 quads a face, for
    /// lighting). Depth does not depend on it and the restaurant's color image looks the same at 1,
    /// while vertex work (done on the calling thread by llvmpipe) drops a lot. 0: keep the model's.
    int box_quads = 1;
    /// Planes are drawn as a grid of quads with the spacing of their third size (0.1 m: 26 000
    /// quads for the restaurant's 19 x 14 m floor). Spacing is raised to at least this, metres; 0:
    /// keep the model's. Depth does not depend on it.
    double min_plane_grid_m = 1.0;
  };

  /// Creates the OSMesa context and MuJoCo render context for `model` and the camera `camera_name`.
  /// Returns null and sets `*error` when OSMesa cannot create a context, the camera does not exist
  /// or the size is not positive. The model must outlive the renderer and must not change.
  static std::unique_ptr<OffscreenRenderer> Create(const mjModel* model,
                                                   const std::string& camera_name,
                                                   const Options& options, std::string* error);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  /// Pinhole intrinsics of the full image, from the camera's vertical field of view (MJCF fovy) and
  /// the image size: fy = (height / 2) / tan(fovy / 2), fx = fy (square pixels, MuJoCo sets the
  /// horizontal field of view from the aspect ratio), principal point at the image centre ((width -
  /// 1) / 2, (height - 1) / 2) since pixel (u, v) samples the ray through its centre. Xtion (fovy
  /// 45 deg, 640x480): fx = fy = 579.4 px, horizontal field of view 57.8 deg.
  hal::CameraIntrinsics Intrinsics() const { return intrinsics_; }

  /// The camera's id in the model.
  int camera_id() const { return camera_id_; }

  /// Renders the full image. `depth` (may be null) receives z along the optical axis in metres, row
  /// 0 at the image top, 0 where nothing was hit (beyond MuJoCo's far plane or nearer than its near
  /// plane); `color` (may be null) the registered RGB image. Stamps are left to the caller. Returns
  /// false and sets `*error` on an OpenGL error.
  /// Cost: without color, lights and textures are skipped (depth does not depend on them): about
  /// half the CPU time of a frame with color (bench/render_bench.cpp). A virtual scan that needs
  /// only some rows: RenderDepthBand with RowsSeeingHeightBand (sim/render/row_band.hpp).
  bool Render(mjData* data, hal::DepthFrame* depth, hal::ColorFrame* color, std::string* error);

  /// Renders only rows [row_begin, row_end) of the full image (0 <= row_begin < row_end <= height)
  /// into `depth`: a width x (row_end - row_begin) image whose intrinsics are the full image's with
  /// cy shifted by -row_begin, so it is an ordinary pinhole depth image for depth-to-scan code.
  bool RenderDepthBand(mjData* data, int row_begin, int row_end, hal::DepthFrame* depth,
                       std::string* error);

  /// MuJoCo's clipping planes for this model, metres: vis.map.znear * stat.extent and
  /// vis.map.zfar * stat.extent. Depth outside (near, far) cannot be measured.
  double near_m() const { return near_m_; }
  double far_m() const { return far_m_; }

 private:
  OffscreenRenderer() = default;
  /// Renders rows [row_begin, row_end) into the bottom-left of the off-screen buffer and reads
  /// them.
  bool RenderRows(mjData* data, int row_begin, int row_end, bool want_color, std::string* error);
  bool MakeCurrent(std::string* error);
  /// Create's step: MuJoCo's render context on the current OSMesa context, its off-screen buffer
  /// of the image's size selected.
  bool MakeRenderContext(std::string* error);

  struct Gl;  // OSMesa handles, kept out of this header
  std::unique_ptr<Gl> gl_;
  const mjModel* model_ = nullptr;
  int camera_id_ = -1;
  Options options_;
  hal::CameraIntrinsics intrinsics_;
  double near_m_ = 0.0;
  double far_m_ = 0.0;
  mjvScene scene_;
  mjvCamera camera_;
  mjvOption vis_options_;
  mjrContext context_;
  bool scene_made_ = false;
  bool context_made_ = false;
  std::vector<float> raw_depth_;        // bottom-up, OpenGL depth buffer values in [0, 1]
  std::vector<unsigned char> raw_rgb_;  // bottom-up
};

}  // namespace testbed::sim
