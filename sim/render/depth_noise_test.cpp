#include "sim/render/depth_noise.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/render/offscreen_renderer.hpp"
#include "sim/render/render_test_util.hpp"

namespace testbed::sim {
namespace {

// Every effect off: each test switches on the one it checks.
DepthNoiseOptions NothingOn() {
  DepthNoiseOptions o;
  o.axial_noise = o.quantisation = o.range_limits = o.projector_shadow = o.edge_dropout =
      o.grazing_dropout = o.random_dropout = false;
  return o;
}

hal::DepthFrame Flat(int width, int height, float z) {
  hal::DepthFrame f;
  f.intrinsics = {width, height, 579.4, 579.4, 0.5 * (width - 1), 0.5 * (height - 1)};
  f.depth_m.assign(static_cast<std::size_t>(width) * height, z);
  return f;
}

// The noise-free rendered depth of box_room.xml (floor, wall, two boxes) at 640x480.
hal::DepthFrame RenderBoxRoom() {
  std::string error;
  testing::ModelPtr model = testing::LoadTestModel("box_room.xml", &error);
  EXPECT_TRUE(model) << error;
  testing::DataPtr data(mj_makeData(model.get()));
  mj_forward(model.get(), data.get());
  auto renderer = OffscreenRenderer::Create(model.get(), "xtion", {}, &error);
  EXPECT_TRUE(renderer) << error;
  hal::DepthFrame frame;
  EXPECT_TRUE(renderer->Render(data.get(), &frame, nullptr, &error)) << error;
  return frame;
}

TEST(DepthNoise, AxialNoiseOnRenderedSceneHasTheModelsSigma) {
  const hal::DepthFrame clean = RenderBoxRoom();
  hal::DepthFrame noisy = clean;
  DepthNoiseOptions o = NothingOn();
  o.axial_noise = true;
  std::mt19937_64 rng(7);
  ApplyDepthNoise(o, &rng, &noisy);
  // Normalised errors e / sigma_z(z) are N(0, 1) if the model is applied right. With n samples the
  // mean's standard error is 1 / sqrt(n) and the variance's sqrt(2 / n): 5-sigma bounds.
  double sum = 0.0, sum_sq = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < clean.depth_m.size(); ++i) {
    if (clean.depth_m[i] <= 0.0f) continue;
    const double e = (noisy.depth_m[i] - clean.depth_m[i]) / AxialSigma(o, clean.depth_m[i]);
    sum += e;
    sum_sq += e * e;
    ++n;
  }
  ASSERT_GT(n, 200000);
  const double mean = sum / n, var = sum_sq / n - mean * mean;
  EXPECT_LT(std::abs(mean), 5.0 / std::sqrt(n));
  EXPECT_LT(std::abs(var - 1.0), 5.0 * std::sqrt(2.0 / n));
}

TEST(DepthNoise, FullModelOnRenderedSceneStaysOnTheDisparityLatticeAndNearTruth) {
  const hal::DepthFrame clean = RenderBoxRoom();
  hal::DepthFrame noisy = clean;
  const DepthNoiseOptions o;  // everything on, defaults
  std::mt19937_64 rng(11);
  ApplyDepthNoise(o, &rng, &noisy);
  const double fb = o.focal_px * o.baseline_m;
  int valid = 0;
  for (std::size_t i = 0; i < clean.depth_m.size(); ++i) {
    const double z = noisy.depth_m[i], truth = clean.depth_m[i];
    if (z == 0.0) continue;
    ++valid;
    ASSERT_GE(z, o.min_range_m);
    ASSERT_LE(z, o.max_range_m);
    const double steps = fb / z * o.subpixel_steps;  // disparity in 1/8 px: an integer
    // float depth (relative error 6e-8) on ~2700 / z steps: far below 1e-3 of a step.
    ASSERT_NEAR(steps, std::round(steps), 1e-3);
    // Within 6 sigma of the axial noise plus one quantisation step (2e-9 per pixel to exceed 6
    // sigma).
    const double step = truth * truth / (o.subpixel_steps * fb);
    ASSERT_LT(std::abs(z - truth), 6.0 * AxialSigma(o, truth) + step) << "pixel " << i;
  }
  EXPECT_GT(valid, 100000);  // most of the floor, boxes and wall are in range
}

TEST(DepthNoise, QuantisationStepIsZSquaredOverEightFB) {
  DepthNoiseOptions o = NothingOn();
  o.quantisation = true;
  const double fb = o.focal_px * o.baseline_m;
  for (double z : {1.0, 2.0, 3.5}) {
    const double nominal_step = z * z / (8.0 * fb);  // 2.9 mm at 1 m, 36 mm at 3.5 m
    // Neighbouring disparities d and d + 1/8 give depths z_a = fb / d and z_b = fb / (d + 1/8), so
    // z_a - z_b = z_a z_b / (8 f b): the step is z^2 / (8 f b) to first order. An input t that
    // rounds to q lies within 1/16 px of q's disparity: |t - q| <= t q / (16 f b).
    double last = QuantiseDepth(o, z);
    int jumps = 0;
    for (double t = z; t < z + 5.0 * nominal_step; t += nominal_step / 50.0) {
      const double q = QuantiseDepth(o, t);
      EXPECT_LE(std::abs(q - t), t * q / (16.0 * fb) * (1.0 + 1e-9)) << "t " << t;
      if (q != last) {
        EXPECT_NEAR(q - last, q * last / (8.0 * fb), 1e-9 * q) << "t " << t;
        ++jumps;
        last = q;
      }
    }
    EXPECT_GE(jumps, 4);
  }
}

TEST(DepthNoise, RangeLimits) {
  DepthNoiseOptions o = NothingOn();
  o.range_limits = true;
  hal::DepthFrame f = Flat(3, 1, 0.0f);
  f.depth_m = {0.5f, 2.0f, 4.0f};
  std::mt19937_64 rng(1);
  ApplyDepthNoise(o, &rng, &f);
  EXPECT_EQ(f.depth_m[0], 0.0f);
  EXPECT_EQ(f.depth_m[1], 2.0f);
  EXPECT_EQ(f.depth_m[2], 0.0f);
  o.max_range_m = 5.0;  // what real units often reach
  f.depth_m = {0.5f, 2.0f, 4.0f};
  ApplyDepthNoise(o, &rng, &f);
  EXPECT_EQ(f.depth_m[2], 4.0f);
}

TEST(DepthNoise, ProjectorShadowLeftOfForegroundHasTheBaselinesWidth) {
  DepthNoiseOptions o = NothingOn();
  o.projector_shadow = true;
  hal::DepthFrame f = Flat(640, 4, 2.0f);
  for (int v = 0; v < 4; ++v) {
    for (int u = 300; u < 400; ++u) f.depth_m[v * 640 + u] = 1.0f;
  }
  std::mt19937_64 rng(1);
  ApplyDepthNoise(o, &rng, &f);
  // Shadow width fx b (1/z_near - 1/z_far) = 579.4 * 0.075 * 0.5 = 21.7 px, just left of column
  // 300.
  const double width = f.intrinsics.fx * o.baseline_m * (1.0 / 1.0 - 1.0 / 2.0);
  for (int v = 0; v < 4; ++v) {
    int lost = 0;
    for (int u = 0; u < 640; ++u) {
      if (f.depth_m[v * 640 + u] == 0.0f) {
        ++lost;
        EXPECT_LT(u, 300);
        EXPECT_GE(u, 300 - std::ceil(width));
      }
    }
    EXPECT_NEAR(lost, width, 1.0);
  }
}

TEST(DepthNoise, EdgesLoseThePixelsNextToAJump) {
  DepthNoiseOptions o = NothingOn();
  o.edge_dropout = true;
  o.edge_radius_px = 2;
  hal::DepthFrame f = Flat(20, 5, 2.0f);
  for (int v = 0; v < 5; ++v) {
    for (int u = 10; u < 20; ++u) f.depth_m[v * 20 + u] = 1.0f;
  }
  std::mt19937_64 rng(1);
  ApplyDepthNoise(o, &rng, &f);
  for (int v = 0; v < 5; ++v) {
    for (int u = 0; u < 20; ++u) {
      const bool near_jump = u >= 10 - o.edge_radius_px && u < 10 + o.edge_radius_px;
      EXPECT_EQ(f.depth_m[v * 20 + u] == 0.0f, near_jump) << u << ", " << v;
    }
  }
}

TEST(DepthNoise, GrazingIncidenceFromImageNormals) {
  DepthNoiseOptions o = NothingOn();
  o.grazing_dropout = true;
  // A plane through the point (0, 0, 2) of the optical axis, its normal turned by `tilt` about the
  // image's vertical axis: n = (sin tilt, 0, -cos tilt). Pixel (u, v) with ray r = ((u-cx)/fx,
  // (v-cy)/fy, 1) sees it at z = (n . (0, 0, 2)) / (n . r), at incidence acos(|n . r| / |r|).
  for (double tilt_deg : {60.0, 78.0, 82.0, 88.0}) {
    hal::DepthFrame f = Flat(64, 48, 0.0f);
    const hal::CameraIntrinsics& k = f.intrinsics;
    const double t = tilt_deg * M_PI / 180.0, n[3] = {std::sin(t), 0.0, -std::cos(t)};
    std::vector<double> incidence(f.depth_m.size());
    std::vector<char> in_view(f.depth_m.size());
    for (int v = 0; v < k.height; ++v) {
      for (int u = 0; u < k.width; ++u) {
        const double r[3] = {(u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0};
        const double nr = n[0] * r[0] + n[1] * r[1] + n[2] * r[2];
        const std::size_t i = static_cast<std::size_t>(v) * k.width + u;
        const double z = n[2] * 2.0 / nr;
        in_view[i] = z > 0.0 && z < 100.0;  // else the plane is behind the camera or too far
        f.depth_m[i] = in_view[i] ? static_cast<float>(z) : 0.0f;
        incidence[i] = std::acos(std::abs(nr) / std::sqrt(r[0] * r[0] + r[1] * r[1] + 1.0));
      }
    }
    std::mt19937_64 rng(1);
    ApplyDepthNoise(o, &rng, &f);
    int checked = 0;
    for (std::size_t i = 0; i < f.depth_m.size(); ++i) {
      const double deg = incidence[i] * 180.0 / M_PI;
      if (!in_view[i]) continue;
      if (std::abs(deg - o.max_incidence_deg) < 0.5)
        continue;  // float depth rounding near the limit
      ++checked;
      EXPECT_EQ(f.depth_m[i] == 0.0f, deg > o.max_incidence_deg)
          << "tilt " << tilt_deg << " pixel " << i << " incidence " << deg;
    }
    EXPECT_GT(checked, 64 * 48 / 3);
  }
}

TEST(DepthNoise, RandomDropoutRate) {
  DepthNoiseOptions o = NothingOn();
  o.random_dropout = true;
  o.dropout_probability = 0.01;
  hal::DepthFrame f = Flat(640, 480, 2.0f);
  std::mt19937_64 rng(5);
  ApplyDepthNoise(o, &rng, &f);
  int lost = 0;
  for (float z : f.depth_m) lost += z == 0.0f;
  const double n = f.depth_m.size(), p = o.dropout_probability;
  EXPECT_NEAR(lost / n, p, 5.0 * std::sqrt(p * (1.0 - p) / n));
}

TEST(DepthNoise, SameSeedSameImageBitForBit) {
  const DepthNoiseOptions o;
  hal::DepthFrame a = Flat(64, 48, 1.5f), b = a, c = a;
  std::mt19937_64 rng_a(42), rng_b(42), rng_c(43);
  ApplyDepthNoise(o, &rng_a, &a);
  ApplyDepthNoise(o, &rng_b, &b);
  ApplyDepthNoise(o, &rng_c, &c);
  EXPECT_EQ(a.depth_m, b.depth_m);
  EXPECT_NE(a.depth_m, c.depth_m);
  // A DepthNoise reused over frames (scratch images kept) gives what a fresh one gives.
  DepthNoise reused(o);
  hal::DepthFrame d = Flat(64, 48, 1.5f), e = Flat(32, 24, 2.0f);
  std::mt19937_64 rng_d(42);
  reused.Apply(&rng_d, &e);
  rng_d.seed(42);
  reused.Apply(&rng_d, &d);
  EXPECT_EQ(d.depth_m, a.depth_m);
}

TEST(DepthNoise, ValidationNamesTheBadField) {
  DepthNoiseOptions o;
  EXPECT_EQ(ValidateDepthNoiseOptions(o), "");
  o.min_range_m = 4.0;
  EXPECT_NE(ValidateDepthNoiseOptions(o).find("min_range_m (4) must be below max_range_m (3.5)"),
            std::string::npos);
  o = {};
  o.dropout_probability = 1.5;
  EXPECT_NE(ValidateDepthNoiseOptions(o).find("dropout_probability"), std::string::npos);
}

}  // namespace
}  // namespace testbed::sim
