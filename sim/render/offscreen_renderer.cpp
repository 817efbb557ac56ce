#include "sim/render/offscreen_renderer.hpp"

#include <GL/osmesa.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>

#include "sim/render/frustum_cull.hpp"

// LeakSanitizer (TESTBED_SANITIZE=address): Mesa's OSMesa keeps a few hundred bytes per context in
// its own tables after OSMesaDestroyContext (allocated in OSMesaMakeCurrent). They are not ours to
// free; this hook, read by LeakSanitizer at start-up and unused otherwise, keeps them out of the
// report of every program that uses the renderer.
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }

namespace testbed::sim {

struct OffscreenRenderer::Gl {
  OSMesaContext context = nullptr;
  std::vector<unsigned char> window;  // OSMesa's own colour buffer (MuJoCo draws into its FBO)
  int width = 0;
  int height = 0;
};

namespace {

// MuJoCo's largest off-screen buffer we accept; llvmpipe's renderbuffer limit is far above it.
constexpr int kMaxImageSide = 8192;

bool Fail(std::string* error, const std::string& message) {
  if (error) *error = message;
  return false;
}

// The id of camera `name` in `model`, or -1 with an error naming the cameras there are.
int FindCamera(const mjModel* model, const std::string& name, std::string* error) {
  const int camera_id = mj_name2id(model, mjOBJ_CAMERA, name.c_str());
  if (camera_id < 0) {
    std::string known;
    for (int i = 0; i < model->ncam; ++i) {
      const char* n = mj_id2name(model, mjOBJ_CAMERA, i);
      known += std::string(known.empty() ? "" : ", ") + (n ? n : "(unnamed)");
    }
    Fail(error, "offscreen renderer: the model has no camera named '" + name +
                    "' (cameras: " + (known.empty() ? "none" : known) + ")");
  }
  return camera_id;
}

}  // namespace

std::unique_ptr<OffscreenRenderer> OffscreenRenderer::Create(const mjModel* model,
                                                             const std::string& camera_name,
                                                             const Options& options,
                                                             std::string* error) {
  if (!model) {
    Fail(error, "offscreen renderer: no model");
    return nullptr;
  }
  if (options.width <= 0 || options.height <= 0 || options.width > kMaxImageSide ||
      options.height > kMaxImageSide) {
    Fail(error, "offscreen renderer: image size " + std::to_string(options.width) + "x" +
                    std::to_string(options.height) + " is not in 1.." +
                    std::to_string(kMaxImageSide) + " pixels a side");
    return nullptr;
  }
  const int camera_id = FindCamera(model, camera_name, error);
  if (camera_id < 0) return nullptr;

  std::unique_ptr<OffscreenRenderer> r(new OffscreenRenderer());
  r->model_ = model;
  r->camera_id_ = camera_id;
  r->options_ = options;
  r->gl_ = std::make_unique<Gl>();
  r->gl_->width = options.width;
  r->gl_->height = options.height;
  r->gl_->window.resize(static_cast<std::size_t>(options.width) * options.height * 4);
  // RGBA colour, 24-bit depth, 8-bit stencil, no accumulation buffer.
  r->gl_->context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!r->gl_->context) {
    Fail(error,
         "offscreen renderer: OSMesa could not create an OpenGL context (is Mesa's libOSMesa "
         "with the llvmpipe driver installed?)");
    return nullptr;
  }
  if (!r->MakeCurrent(error)) return nullptr;

  if (!r->MakeRenderContext(error)) return nullptr;

  mjv_defaultScene(&r->scene_);
  // Every model geom plus room for what mjv_updateScene adds by default: tendon segments (drawn by
  // default, up to one per wrap point) and a few decor geoms.
  mjv_makeScene(model, &r->scene_, model->ngeom + model->nwrap + 100);
  r->scene_made_ = true;
  mjv_defaultOption(&r->vis_options_);
  mjv_defaultCamera(&r->camera_);
  r->camera_.type = mjCAMERA_FIXED;
  r->camera_.fixedcamid = camera_id;

  r->near_m_ = static_cast<double>(model->vis.map.znear) * model->stat.extent;
  r->far_m_ = static_cast<double>(model->vis.map.zfar) * model->stat.extent;

  const double fovy_rad = model->cam_fovy[camera_id] * M_PI / 180.0;
  hal::CameraIntrinsics& k = r->intrinsics_;
  k.width = options.width;
  k.height = options.height;
  k.fy = 0.5 * options.height / std::tan(0.5 * fovy_rad);
  k.fx = k.fy;
  k.cx = 0.5 * (options.width - 1);
  k.cy = 0.5 * (options.height - 1);

  const int gl_error = mjr_getError();
  if (gl_error) {
    Fail(error, "offscreen renderer: OpenGL error " + std::to_string(gl_error) +
                    " while creating MuJoCo's render context");
    return nullptr;
  }
  return r;
}

bool OffscreenRenderer::MakeRenderContext(std::string* error) {
  const Options& options = options_;
  // MuJoCo sizes its off-screen framebuffer and tessellates builtin geoms from the model's <visual>
  // settings when the context is made. A shallow copy of the model struct (arrays shared, read
  // only) carries this renderer's choices: a buffer of exactly the image size, no multisampling (it
  // would average depth across edges), and at least `min_slices` slices for round geoms.
  mjModel settings = *model_;
  settings.vis.global.offwidth = options.width;
  settings.vis.global.offheight = options.height;
  settings.vis.quality.offsamples = 0;
  settings.vis.quality.numslices = std::max(settings.vis.quality.numslices, options.min_slices);
  if (options.box_quads > 0) settings.vis.quality.numquads = options.box_quads;
  mjr_defaultContext(&context_);
  mjr_makeContext(&settings, &context_, mjFONTSCALE_100);
  context_made_ = true;
  if (context_.offWidth < options.width || context_.offHeight < options.height) {
    Fail(error, "offscreen renderer: MuJoCo's off-screen buffer is " +
                    std::to_string(context_.offWidth) + "x" + std::to_string(context_.offHeight) +
                    ", smaller than the image " + std::to_string(options.width) + "x" +
                    std::to_string(options.height));
    return false;
  }
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  if (context_.currentBuffer != mjFB_OFFSCREEN) {
    Fail(error, "offscreen renderer: MuJoCo could not select its off-screen framebuffer");
    return false;
  }

  return true;
}

OffscreenRenderer::~OffscreenRenderer() {
  if (gl_ && gl_->context) {
    OSMesaMakeCurrent(gl_->context, gl_->window.data(), GL_UNSIGNED_BYTE, gl_->width, gl_->height);
    if (context_made_) mjr_freeContext(&context_);
    OSMesaDestroyContext(gl_->context);
  }
  if (scene_made_) mjv_freeScene(&scene_);
}

bool OffscreenRenderer::MakeCurrent(std::string* error) {
  if (!OSMesaMakeCurrent(gl_->context, gl_->window.data(), GL_UNSIGNED_BYTE, gl_->width,
                         gl_->height)) {
    return Fail(error, "offscreen renderer: OSMesaMakeCurrent failed");
  }
  return true;
}

bool OffscreenRenderer::RenderRows(mjData* data, int row_begin, int row_end, bool want_color,
                                   std::string* error) {
  assert(0 <= row_begin && row_begin < row_end && row_end <= intrinsics_.height);
  if (!MakeCurrent(error)) return false;
  mjv_updateScene(model_, data, &vis_options_, nullptr, &camera_, mjCAT_ALL, &scene_);
  if (scene_.ngeom >= scene_.maxgeom) {  // MuJoCo drops what does not fit, silently
    return Fail(error, "offscreen renderer: the scene has more than " +
                           std::to_string(scene_.maxgeom) + " geoms to draw (model geoms + decor)");
  }
  scene_.flags[mjRND_SHADOW] = want_color && options_.shadows;
  scene_.flags[mjRND_REFLECTION] = want_color && options_.reflections;
  scene_.flags[mjRND_SKYBOX] = want_color && options_.skybox;
  scene_.flags[mjRND_FOG] = 0;
  scene_.flags[mjRND_HAZE] = 0;
  if (!want_color) {
    // Depth does not depend on lighting or textures; without them llvmpipe's vertex and fragment
    // programs are much shorter.
    scene_.nlight = 0;
    for (int i = 0; i < scene_.ngeom; ++i) scene_.geoms[i].texid = -1;
  }

  // The frustum of rows [row_begin, row_end) on the near plane: row v spans the image-plane heights
  // (cy + 0.5 - v) / fy down to (cy - 0.5 - v) / fy (up positive). MuJoCo sets left/right from the
  // viewport's aspect ratio, which with square pixels keeps the full image's horizontal field of
  // view.
  const float near = static_cast<float>(near_m_);
  const float far = static_cast<float>(far_m_);
  const double cy = intrinsics_.cy, fy = intrinsics_.fy;
  for (mjvGLCamera& cam : scene_.camera) {
    cam.frustum_near = near;
    cam.frustum_far = far;
    cam.frustum_center = 0.0f;
    cam.frustum_top = static_cast<float>(near * (cy + 0.5 - row_begin) / fy);
    cam.frustum_bottom = static_cast<float>(near * (cy + 0.5 - row_end) / fy);
  }

  const int width = intrinsics_.width;
  const int rows = row_end - row_begin;
  if (options_.min_plane_grid_m > 0.0) {
    for (int i = 0; i < scene_.ngeom; ++i) {
      mjvGeom& g = scene_.geoms[i];
      if (g.type == mjGEOM_PLANE) {
        g.size[2] = std::max(g.size[2], static_cast<float>(options_.min_plane_grid_m));
      }
    }
  }
  if (options_.frustum_culling && !scene_.flags[mjRND_SHADOW] && !scene_.flags[mjRND_REFLECTION]) {
    CullFrustum frustum;
    frustum.near = near;
    frustum.far = far;
    frustum.half_width = near * (intrinsics_.cx + 0.5) / intrinsics_.fx;
    frustum.top = scene_.camera[0].frustum_top;
    frustum.bottom = scene_.camera[0].frustum_bottom;
    CullOutsideFrustum(model_, frustum, &scene_);
  }
  const mjrRect viewport = {0, 0, width, rows};
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  mjr_render(viewport, &scene_, &context_);
  raw_depth_.resize(static_cast<std::size_t>(width) * rows);
  if (want_color) raw_rgb_.resize(static_cast<std::size_t>(width) * rows * 3);
  mjr_readPixels(want_color ? raw_rgb_.data() : nullptr, raw_depth_.data(), viewport, &context_);
  const int gl_error = mjr_getError();
  if (gl_error) {
    return Fail(
        error, "offscreen renderer: OpenGL error " + std::to_string(gl_error) + " while rendering");
  }
  return true;
}

namespace {

// Linearises OpenGL depth-buffer values (bottom-up rows) into z along the optical axis (top-down
// rows). A perspective projection with near n and far f stores d = (1/n - 1/z) / (1/n - 1/f), so z
// = n f / (f - d (f - n)). d = 1 is the far plane's clear value: nothing was hit, depth 0.
void LineariseDepth(const std::vector<float>& raw, int width, int rows, double near, double far,
                    float* out) {
  const double nf = near * far, span = far - near;
  for (int r = 0; r < rows; ++r) {
    const float* src = raw.data() + static_cast<std::size_t>(rows - 1 - r) * width;
    float* dst = out + static_cast<std::size_t>(r) * width;
    for (int u = 0; u < width; ++u) {
      const double d = src[u];
      dst[u] = d >= 1.0 ? 0.0f : static_cast<float>(nf / (far - d * span));
    }
  }
}

}  // namespace

bool OffscreenRenderer::Render(mjData* data, hal::DepthFrame* depth, hal::ColorFrame* color,
                               std::string* error) {
  const int width = intrinsics_.width, height = intrinsics_.height;
  if (!RenderRows(data, 0, height, color != nullptr, error)) return false;
  if (depth) {
    depth->intrinsics = intrinsics_;
    depth->depth_m.resize(static_cast<std::size_t>(width) * height);
    // The same float near/far the frustum used.
    LineariseDepth(raw_depth_, width, height, static_cast<float>(near_m_),
                   static_cast<float>(far_m_), depth->depth_m.data());
  }
  if (color) {
    color->width = width;
    color->height = height;
    color->rgb.resize(static_cast<std::size_t>(width) * height * 3);
    const std::size_t row_bytes = static_cast<std::size_t>(width) * 3;
    for (int r = 0; r < height; ++r) {
      std::memcpy(color->rgb.data() + r * row_bytes,
                  raw_rgb_.data() + static_cast<std::size_t>(height - 1 - r) * row_bytes,
                  row_bytes);
    }
  }
  return true;
}

bool OffscreenRenderer::RenderDepthBand(mjData* data, int row_begin, int row_end,
                                        hal::DepthFrame* depth, std::string* error) {
  if (!(0 <= row_begin && row_begin < row_end && row_end <= intrinsics_.height)) {
    return Fail(error, "offscreen renderer: row band [" + std::to_string(row_begin) + ", " +
                           std::to_string(row_end) + ") is not inside the image's " +
                           std::to_string(intrinsics_.height) + " rows");
  }
  if (!RenderRows(data, row_begin, row_end, false, error)) return false;
  const int rows = row_end - row_begin;
  depth->intrinsics = intrinsics_;
  depth->intrinsics.height = rows;
  depth->intrinsics.cy = intrinsics_.cy - row_begin;
  depth->depth_m.resize(static_cast<std::size_t>(intrinsics_.width) * rows);
  LineariseDepth(raw_depth_, intrinsics_.width, rows, static_cast<float>(near_m_),
                 static_cast<float>(far_m_), depth->depth_m.data());
  return true;
}

}  // namespace testbed::sim
