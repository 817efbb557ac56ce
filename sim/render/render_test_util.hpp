// Test helpers shared by the renderer's tests: load a test MJCF, ray-cast a pixel's depth.
#pragma once

#include <mujoco/mujoco.h>

#include <cstdlib>
#include <memory>
#include <string>

#include "hal/sensor_data.hpp"

namespace testbed::sim::testing {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

/// Path of a file under the source tree (tests run with TESTBED_SOURCE_DIR set by CTest).
inline std::string SourcePath(const std::string& relative) {
  const char* root = std::getenv("TESTBED_SOURCE_DIR");
  return std::string(root ? root : ".") + "/" + relative;
}

/// Loads sim/render/testdata/<name>; `*error` gets MuJoCo's message on failure.
inline ModelPtr LoadTestModel(const std::string& name, std::string* error) {
  char message[1000] = "";
  const std::string path = SourcePath("sim/render/testdata/" + name);
  ModelPtr model(mj_loadXML(path.c_str(), nullptr, message, sizeof(message)));
  if (!model) *error = path + ": " + message;
  return model;
}

/// z depth (metres along the optical axis) of pixel (u, v) by MuJoCo's exact ray cast, 0 if the ray
/// hits nothing; `geom` receives the geom hit (-1 none). MuJoCo cameras look along their -z axis
/// with +y up, so the pixel ray in camera coordinates is ((u - cx) / fx, -(v - cy) / fy, -1).
inline double RayCastDepth(const mjModel* m, const mjData* d, int camera_id,
                           const hal::CameraIntrinsics& k, double u, double v, int* geom) {
  const double* pos = d->cam_xpos + 3 * camera_id;
  const double* rot = d->cam_xmat + 9 * camera_id;  // row-major; columns are the camera axes
  const double local[3] = {(u - k.cx) / k.fx, -(v - k.cy) / k.fy, -1.0};
  mjtNum dir[3];
  for (int i = 0; i < 3; ++i) {
    dir[i] = rot[3 * i] * local[0] + rot[3 * i + 1] * local[1] + rot[3 * i + 2] * local[2];
  }
  const double norm = mju_norm3(dir);
  mju_scl3(dir, dir, 1.0 / norm);
  int id = -1;
  const double t = mj_ray(m, d, pos, dir, nullptr, 1, -1, &id);
  if (geom) *geom = id;
  if (t < 0.0) return 0.0;
  return t / norm;  // the unit ray's length t has z = t * (1 / norm) along the optical axis
}

}  // namespace testbed::sim::testing
