#include "sim/render/frustum_cull.hpp"

#include <cmath>

namespace testbed::sim {

int CullOutsideFrustum(const mjModel* model, const CullFrustum& f, mjvScene* scene) {
  // Mono rendering draws from the average of the two eyes (camera[0] and [1] are offset by the
  // camera's inter-pupillary distance), so cull from there too.
  const mjvGLCamera cam = mjv_averageCamera(&scene->camera[0], &scene->camera[1]);
  const double fw[3] = {cam.forward[0], cam.forward[1], cam.forward[2]};
  const double up[3] = {cam.up[0], cam.up[1], cam.up[2]};
  const double right[3] = {fw[1] * up[2] - fw[2] * up[1], fw[2] * up[0] - fw[0] * up[2],
                           fw[0] * up[1] - fw[1] * up[0]};
  // Side planes through the eye, as (a, b) with the inside a * lateral - b * depth <= 0,
  // normalised.
  const double n = f.near;
  const double side_norm = std::hypot(n, f.half_width);
  const double top_norm = std::hypot(n, f.top), bottom_norm = std::hypot(n, f.bottom);
  int kept = 0, removed = 0;
  for (int i = 0; i < scene->ngeom; ++i) {
    const mjvGeom& g = scene->geoms[i];
    bool outside = false;
    if (g.objtype == mjOBJ_GEOM && g.objid >= 0 && g.type != mjGEOM_PLANE) {
      const double r = model->geom_rbound[g.objid];
      const double d[3] = {g.pos[0] - cam.pos[0], g.pos[1] - cam.pos[1], g.pos[2] - cam.pos[2]};
      const double z = d[0] * fw[0] + d[1] * fw[1] + d[2] * fw[2];
      const double x = d[0] * right[0] + d[1] * right[1] + d[2] * right[2];
      const double y = d[0] * up[0] + d[1] * up[1] + d[2] * up[2];
      outside = r > 0.0 &&
                (z + r < f.near || z - r > f.far || (x * n - z * f.half_width) / side_norm > r ||
                 (-x * n - z * f.half_width) / side_norm > r ||
                 (y * n - z * f.top) / top_norm > r || (z * f.bottom - y * n) / bottom_norm > r);
    }
    if (outside) {
      ++removed;
    } else {
      if (kept != i) scene->geoms[kept] = g;
      ++kept;
    }
  }
  scene->ngeom = kept;
  return removed;
}

}  // namespace testbed::sim
