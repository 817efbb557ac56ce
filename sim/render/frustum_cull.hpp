// View-frustum culling of an abstract MuJoCo scene before mjr_render. MuJoCo draws every geom of
// the scene; in software GL the vertex work of geoms outside the view is a large part of a frame
// (the restaurant has ~400 geoms and the camera sees a fraction, a band of rows far less).
#pragma once

#include <mujoco/mujoco.h>

namespace testbed::sim {

/// A symmetric-in-x perspective frustum in the frame of the scene's mono camera (the average of
/// `scene->camera[0]` and `[1]`, MuJoCo's GL cameras: `forward`, `up`, right = forward x up).
/// Extents are at the near plane, metres.
struct CullFrustum {
  double near = 0.0;        ///< > 0
  double far = 0.0;         ///< > near
  double half_width = 0.0;  ///< right extent at the near plane (left is -half_width)
  double top = 0.0;         ///< may be negative for a band below the optical axis
  double bottom = 0.0;      ///< < top
};

/// Removes from `scene` every model geom whose bounding sphere (mjModel::geom_rbound around its
/// centre) lies entirely outside `frustum`. Planes (unbounded), decor and non-geom objects stay.
/// Returns the number of geoms removed. Call after mjv_updateScene and before mjr_render, and only
/// when nothing outside the view can change the image (no shadows, no reflections).
int CullOutsideFrustum(const mjModel* model, const CullFrustum& frustum, mjvScene* scene);

}  // namespace testbed::sim
