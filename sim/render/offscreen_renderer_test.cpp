#include "sim/render/offscreen_renderer.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/render/render_test_util.hpp"

namespace testbed::sim {
namespace {

using testing::DataPtr;
using testing::LoadTestModel;
using testing::ModelPtr;
using testing::RayCastDepth;

class RendererTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    model_ = LoadTestModel("box_room.xml", &error);
    ASSERT_TRUE(model_) << error;
    data_.reset(mj_makeData(model_.get()));
    mj_forward(model_.get(), data_.get());
  }

  std::unique_ptr<OffscreenRenderer> MakeRenderer(int width, int height) {
    OffscreenRenderer::Options options;
    options.width = width;
    options.height = height;
    std::string error;
    auto renderer = OffscreenRenderer::Create(model_.get(), "xtion", options, &error);
    EXPECT_TRUE(renderer) << error;
    return renderer;
  }

  // Compares every pixel whose 3x3 neighbourhood hits one geom in the ray cast (so the pixel is not
  // on a silhouette, where one sample decides between two surfaces) with the ray-cast depth.
  // Returns the number of pixels compared and the largest absolute error.
  void CompareWithRayCast(const OffscreenRenderer& renderer, const hal::DepthFrame& frame,
                          int row_offset, int* compared, double* max_error) {
    const hal::CameraIntrinsics& k = frame.intrinsics;
    std::vector<int> geom(static_cast<std::size_t>(k.width) * k.height);
    std::vector<double> truth(geom.size());
    for (int v = 0; v < k.height; ++v) {
      for (int u = 0; u < k.width; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * k.width + u;
        truth[i] = RayCastDepth(model_.get(), data_.get(), renderer.camera_id(), k, u, v, &geom[i]);
      }
    }
    *compared = 0;
    *max_error = 0.0;
    for (int v = 1; v + 1 < k.height; ++v) {
      for (int u = 1; u + 1 < k.width; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * k.width + u;
        bool interior = geom[i] >= 0;
        for (int dv = -1; dv <= 1; ++dv) {
          for (int du = -1; du <= 1; ++du) interior &= geom[i + dv * k.width + du] == geom[i];
        }
        if (!interior) continue;
        ++*compared;
        const double err = std::abs(frame.depth_m[i] - truth[i]);
        if (err > *max_error) *max_error = err;
        ASSERT_LT(err, 1e-3) << "pixel (" << u << ", " << v + row_offset << ") geom "
                             << mj_id2name(model_.get(), mjOBJ_GEOM, geom[i]);
      }
    }
  }

  ModelPtr model_;
  DataPtr data_;
};

TEST_F(RendererTest, IntrinsicsFollowFovyAndImageSize) {
  auto renderer = MakeRenderer(640, 480);
  ASSERT_TRUE(renderer);
  const hal::CameraIntrinsics k = renderer->Intrinsics();
  EXPECT_EQ(k.width, 640);
  EXPECT_EQ(k.height, 480);
  const double fy = 240.0 / std::tan(22.5 * M_PI / 180.0);  // fovy = 45 deg in box_room.xml
  EXPECT_NEAR(k.fy, fy, 1e-9);
  EXPECT_NEAR(k.fx, fy, 1e-9);
  EXPECT_DOUBLE_EQ(k.cx, 319.5);
  EXPECT_DOUBLE_EQ(k.cy, 239.5);
  // The Xtion's horizontal field of view, 58 deg nominal, follows from the 4:3 aspect ratio.
  const double hfov_deg = 2.0 * std::atan(320.0 / k.fx) * 180.0 / M_PI;
  EXPECT_NEAR(hfov_deg, 57.8, 0.05);
  // MuJoCo's clipping planes: vis.map.znear/zfar times stat.extent (5 m in box_room.xml).
  EXPECT_NEAR(renderer->near_m(), 0.05, 1e-6);
  EXPECT_NEAR(renderer->far_m(), 250.0, 1e-4);

  auto small = MakeRenderer(320, 240);
  ASSERT_TRUE(small);
  EXPECT_NEAR(small->Intrinsics().fx, fy / 2.0, 1e-9);
  EXPECT_DOUBLE_EQ(small->Intrinsics().cx, 159.5);
}

TEST_F(RendererTest, DepthOfKnownBoxWithinOneMillimetre) {
  auto renderer = MakeRenderer(640, 480);
  ASSERT_TRUE(renderer);
  hal::DepthFrame frame;
  std::string error;
  ASSERT_TRUE(renderer->Render(data_.get(), &frame, nullptr, &error)) << error;
  ASSERT_EQ(frame.depth_m.size(), 640u * 480u);
  // The red box's front face is the plane x = 2.0 m, the camera at x = 0.1 m looks along +x, so its
  // depth is 1.9 m wherever the box is seen. The box spans y in [0.1, 0.5] (image left of centre),
  // z in [0, 1] (camera at 0.45 m): pixel columns u = cx - fx * y / 1.9.
  const hal::CameraIntrinsics k = frame.intrinsics;
  const int u = static_cast<int>(std::lround(k.cx - k.fx * 0.3 / 1.9));
  const int v = static_cast<int>(std::lround(k.cy));
  EXPECT_NEAR(frame.depth_m[v * k.width + u], 1.9, 1e-3);
  // The box's left edge (y = 0.5 m) falls between columns; check the silhouette within one pixel.
  const double edge_u = k.cx - k.fx * 0.5 / 1.9;
  const int inside = static_cast<int>(std::ceil(edge_u + 1.0));
  const int outside = static_cast<int>(std::floor(edge_u - 1.0));
  EXPECT_NEAR(frame.depth_m[v * k.width + inside], 1.9, 1e-3);
  EXPECT_GT(frame.depth_m[v * k.width + outside], 2.5);  // the wall behind, at 2.9 m

  int compared = 0;
  double max_error = 0.0;
  CompareWithRayCast(*renderer, frame, 0, &compared, &max_error);
  EXPECT_GT(compared, 640 * 480 * 9 / 10);  // nearly every pixel sees floor, boxes or wall
  RecordProperty("max_abs_error_m", std::to_string(max_error));
}

TEST_F(RendererTest, SmallImageMatchesRayCast) {
  auto renderer = MakeRenderer(320, 240);
  ASSERT_TRUE(renderer);
  hal::DepthFrame frame;
  std::string error;
  ASSERT_TRUE(renderer->Render(data_.get(), &frame, nullptr, &error)) << error;
  int compared = 0;
  double max_error = 0.0;
  CompareWithRayCast(*renderer, frame, 0, &compared, &max_error);
  EXPECT_GT(compared, 320 * 240 * 9 / 10);
}

TEST_F(RendererTest, BandIsThoseRowsOfTheFullImage) {
  auto renderer = MakeRenderer(640, 480);
  ASSERT_TRUE(renderer);
  hal::DepthFrame full, band;
  std::string error;
  ASSERT_TRUE(renderer->Render(data_.get(), &full, nullptr, &error)) << error;
  ASSERT_TRUE(renderer->RenderDepthBand(data_.get(), 200, 290, &band, &error)) << error;
  ASSERT_EQ(band.intrinsics.height, 90);
  ASSERT_EQ(band.depth_m.size(), 640u * 90u);
  EXPECT_DOUBLE_EQ(band.intrinsics.cy, 239.5 - 200);
  EXPECT_DOUBLE_EQ(band.intrinsics.fx, full.intrinsics.fx);
  // Its own intrinsics describe it as a pinhole image: it matches the ray cast by itself...
  int compared = 0;
  double max_error = 0.0;
  CompareWithRayCast(*renderer, band, 200, &compared, &max_error);
  EXPECT_GT(compared, 640 * 90 * 9 / 10);
  // ...and the full image's rows, except where a silhouette sample could fall either way.
  int differing = 0;
  for (int v = 0; v < 90; ++v) {
    for (int u = 0; u < 640; ++u) {
      const double a = band.depth_m[v * 640 + u], b = full.depth_m[(v + 200) * 640 + u];
      if (std::abs(a - b) > 1e-3) ++differing;
    }
  }
  EXPECT_LT(differing, 640 * 90 / 100);
}

TEST_F(RendererTest, FrustumCullingAndCoarseTessellationDoNotChangeDepth) {
  // Culling drops only geoms that cannot cover a pixel; box and plane subdivision only split flat
  // faces. Either way the depth must be the same, the full image and a band (whose frustum is
  // short).
  OffscreenRenderer::Options plain;
  plain.frustum_culling = false;
  plain.box_quads = 4;
  plain.min_plane_grid_m = 0.0;
  std::string error;
  auto reference = OffscreenRenderer::Create(model_.get(), "xtion", plain, &error);
  ASSERT_TRUE(reference) << error;
  auto fast = MakeRenderer(640, 480);  // defaults: culling, 1 quad a box face, 1 m plane grid
  ASSERT_TRUE(fast);
  hal::DepthFrame a, b;
  for (const auto& band :
       {std::make_pair(0, 480), std::make_pair(100, 130), std::make_pair(300, 480)}) {
    ASSERT_TRUE(reference->RenderDepthBand(data_.get(), band.first, band.second, &a, &error))
        << error;
    ASSERT_TRUE(fast->RenderDepthBand(data_.get(), band.first, band.second, &b, &error)) << error;
    ASSERT_EQ(a.depth_m.size(), b.depth_m.size());
    int differing = 0;
    for (std::size_t i = 0; i < a.depth_m.size(); ++i) {
      differing += std::abs(a.depth_m[i] - b.depth_m[i]) > 1e-4 * std::max(1.0f, a.depth_m[i]);
    }
    // Split faces may move a silhouette sample by a rounding, no more: a few pixels at most.
    EXPECT_LE(differing, 5) << "rows [" << band.first << ", " << band.second << ")";
  }
}

TEST_F(RendererTest, ColorIsRegisteredToDepth) {
  auto renderer = MakeRenderer(320, 240);
  ASSERT_TRUE(renderer);
  hal::DepthFrame depth;
  hal::ColorFrame color;
  std::string error;
  ASSERT_TRUE(renderer->Render(data_.get(), &depth, &color, &error)) << error;
  ASSERT_EQ(color.width, 320);
  ASSERT_EQ(color.height, 240);
  ASSERT_EQ(color.rgb.size(), 320u * 240u * 3u);
  // Pixels whose depth is the red box's 1.9 m are red; pixels at the wall's 2.9 m are blue-ish.
  int red = 0, red_ok = 0, wall = 0, wall_ok = 0;
  for (std::size_t i = 0; i < depth.depth_m.size(); ++i) {
    const std::uint8_t* p = &color.rgb[3 * i];
    if (std::abs(depth.depth_m[i] - 1.9) < 1e-3) {
      ++red;
      red_ok += p[0] > 2 * p[1] && p[0] > 2 * p[2];
    } else if (std::abs(depth.depth_m[i] - 2.9) < 1e-3) {
      ++wall;
      wall_ok += p[2] > p[0];
    }
  }
  EXPECT_GT(red, 100);
  EXPECT_GT(wall, 100);
  EXPECT_EQ(red_ok, red);
  EXPECT_EQ(wall_ok, wall);
  // Depth-only renders skip lights and textures: the depth must not change.
  hal::DepthFrame depth_only;
  ASSERT_TRUE(renderer->Render(data_.get(), &depth_only, nullptr, &error)) << error;
  EXPECT_EQ(depth_only.depth_m, depth.depth_m);
}

TEST_F(RendererTest, BadCameraAndSizeAreClearErrors) {
  OffscreenRenderer::Options options;
  std::string error;
  EXPECT_FALSE(OffscreenRenderer::Create(model_.get(), "kinect", options, &error));
  EXPECT_NE(error.find("no camera named 'kinect'"), std::string::npos) << error;
  EXPECT_NE(error.find("xtion"), std::string::npos) << error;  // lists the cameras there are
  options.width = 0;
  EXPECT_FALSE(OffscreenRenderer::Create(model_.get(), "xtion", options, &error));
  EXPECT_NE(error.find("image size 0x480"), std::string::npos) << error;
  auto renderer = MakeRenderer(64, 48);
  ASSERT_TRUE(renderer);
  hal::DepthFrame band;
  EXPECT_FALSE(renderer->RenderDepthBand(data_.get(), 40, 49, &band, &error));
  EXPECT_NE(error.find("row band [40, 49)"), std::string::npos) << error;
}

}  // namespace
}  // namespace testbed::sim
