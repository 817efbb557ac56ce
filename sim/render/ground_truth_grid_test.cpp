#include "sim/render/ground_truth_grid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "sim/render/offscreen_renderer.hpp"
#include "sim/render/render_test_util.hpp"

namespace testbed::sim {
namespace {

// grid_scene.xml on a fixed 5 cm grid over [-2, 2] x [-2, 2]: cell (i, j) spans
// x in [-2 + 0.05 i, -2 + 0.05 (i + 1)], y likewise with j. Every shape's cells are derived by
// hand.
class GroundTruthGridTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    model_ = testing::LoadTestModel("grid_scene.xml", &error);
    ASSERT_TRUE(model_) << error;
    data_.reset(mj_makeData(model_.get()));
    mj_forward(model_.get(), data_.get());
    options_.exclude_bodies = {"robot"};
    options_.auto_extent = false;
    options_.origin_x = options_.origin_y = -2.0;
    options_.width = options_.height = 80;
  }

  using CellSet = std::function<bool(int i, int j)>;

  // Cells around the grid corner (ci, cj) whose nearest point to it is closer than `reach` in units
  // of cells, by the metric `norm` of the cell offset (a, b) = (distance in cells to the corner).
  static CellSet AroundCorner(int ci, int cj, const std::function<bool(int a, int b)>& inside) {
    return [=](int i, int j) {
      const int a = i >= ci ? i - ci : ci - 1 - i;  // whole cells between the corner and this one
      const int b = j >= cj ? j - cj : cj - 1 - j;
      return inside(a, b);
    };
  }

  void ExpectCells(const GroundTruthGrid& out, const std::vector<CellSet>& shapes) {
    const slam::ProbabilityGrid& g = out.grid;
    ASSERT_EQ(g.width, 80);
    ASSERT_EQ(g.height, 80);
    ASSERT_EQ(g.probability.size(), 6400u);
    for (int j = 0; j < g.height; ++j) {
      for (int i = 0; i < g.width; ++i) {
        bool expected = false;
        for (const CellSet& s : shapes) expected |= s(i, j);
        EXPECT_EQ(g.probability[j * g.width + i], expected ? 1.0f : 0.0f)
            << "cell (" << i << ", " << j << ") at x " << -2 + 0.05 * i << ", y " << -2 + 0.05 * j;
      }
    }
  }

  testing::ModelPtr model_;
  testing::DataPtr data_;
  GroundTruthGridOptions options_;
};

// wall: x in [1.0, 1.2] (cells 60..63), y in [-1, 1] (cells 20..59): its faces lie on cell borders.
bool Wall(int i, int j) { return i >= 60 && i < 64 && j >= 20 && j < 60; }
// leg: vertical cylinder r 3 cm on the corner (-1, 0.5) = (20, 50): the 4 cells touching the
// corner.
bool Leg(int i, int j) { return (i == 19 || i == 20) && (j == 49 || j == 50); }
// table top: x, y in [-1.3, -0.7] x [0.2, 0.8] (cells 14..25, 44..55), z in [0.72, 0.76].
bool TableTop(int i, int j) { return i >= 14 && i < 26 && j >= 44 && j < 56; }
// log: cylinder r 9 cm lying along x, x in [-1.3, -0.7] (cells 14..25), y in [-1.09, -0.91] (cells
// 18..21, the borders at -1.1 and -0.9 are 1 cm away so the polygon's 0.5 % overstatement is moot).
bool Log(int i, int j) { return i >= 14 && i < 26 && j >= 18 && j < 22; }

TEST_F(GroundTruthGridTest, SimpleSceneCellByCell) {
  GroundTruthGrid out;
  std::string error;
  ASSERT_TRUE(RasterizeGroundTruthGrid(model_.get(), data_.get(), options_, &out, &error)) << error;
  // lamp: sphere r 0.2 at height 1.3 on the corner (0, 1) = (40, 60); the band ends at 1.2, 0.1
  // below its centre, where the cut's radius is sqrt(0.2^2 - 0.1^2) = 0.1732 m = 3.46 cells: a cell
  // a, b whole cells away from the corner is cut when a^2 + b^2 < 3.46^2 = 12.
  const CellSet lamp = AroundCorner(40, 60, [](int a, int b) { return a * a + b * b < 12; });
  // diamond: 0.2 m square turned 45 deg on the corner (0, -1) = (40, 20): |x| + |y| < 0.1414 m =
  // 2.83 cells, so a cell is cut when a + b <= 2.
  const CellSet diamond = AroundCorner(40, 20, [](int a, int b) { return a + b <= 2; });
  // post: vertical capsule r 5 cm on the corner (1.5, -1.5) = (70, 10): only the 4 touching cells
  // (the next ones are exactly 5 cm away, which is not inside).
  const CellSet post = AroundCorner(70, 10, [](int a, int b) { return a == 0 && b == 0; });
  // Not there: the plane, the group-3 box at (-1.5, 1.5) and the robot's box at (1.5, 1.5).
  ExpectCells(out, {Wall, Leg, TableTop, Log, lamp, diamond, post});
  EXPECT_EQ(out.rasterised_geoms, 7);
  EXPECT_TRUE(out.skipped_geoms.empty());
}

TEST_F(GroundTruthGridTest, BandLeavesOutWhatIsAboveIt) {
  options_.band_max_z = 0.5;  // below the table top (0.72) and the lamp (from 1.1)
  GroundTruthGrid out;
  std::string error;
  ASSERT_TRUE(RasterizeGroundTruthGrid(model_.get(), data_.get(), options_, &out, &error)) << error;
  const CellSet diamond = AroundCorner(40, 20, [](int a, int b) { return a + b <= 2; });
  const CellSet post = AroundCorner(70, 10, [](int a, int b) { return a == 0 && b == 0; });
  ExpectCells(out, {Wall, Leg, Log, diamond, post});
}

TEST_F(GroundTruthGridTest, AutoExtentIsTheGeomsBoundsPlusMarginOnResolutionMultiples) {
  options_.auto_extent = true;
  options_.margin_m = 0.52;  // bounds + margin fall inside cells, away from rounding ties
  GroundTruthGrid out;
  std::string error;
  ASSERT_TRUE(RasterizeGroundTruthGrid(model_.get(), data_.get(), options_, &out, &error)) << error;
  // Bounds: x from the table top / log (-1.3) to the post (1.55), y from the post (-1.55) to the
  // lamp (1.1732); plus 0.52 m, rounded outwards to 5 cm: x [-1.85, 2.1], y [-2.1, 1.7].
  EXPECT_NEAR(out.grid.origin_x, -1.85, 1e-9);
  EXPECT_NEAR(out.grid.origin_y, -2.1, 1e-9);
  EXPECT_EQ(out.grid.width, 79);
  EXPECT_EQ(out.grid.height, 76);
}

// The grid and the renderer agree: every surface point the camera sees in the height band lies on
// an occupied cell (box_room.xml: walls, boxes, balls; the floor is below the band).
TEST(GroundTruthGridVsRenderer, SeenSurfacePointsLieOnOccupiedCells) {
  std::string error;
  testing::ModelPtr model = testing::LoadTestModel("box_room.xml", &error);
  ASSERT_TRUE(model) << error;
  testing::DataPtr data(mj_makeData(model.get()));
  mj_forward(model.get(), data.get());
  auto renderer = OffscreenRenderer::Create(model.get(), "xtion", {}, &error);
  ASSERT_TRUE(renderer) << error;
  hal::DepthFrame frame;
  ASSERT_TRUE(renderer->Render(data.get(), &frame, nullptr, &error)) << error;
  GroundTruthGridOptions options;
  options.exclude_bodies = {"robot"};
  GroundTruthGrid out;
  ASSERT_TRUE(RasterizeGroundTruthGrid(model.get(), data.get(), options, &out, &error)) << error;
  const slam::ProbabilityGrid& g = out.grid;
  auto occupied = [&](double x, double y) {
    const int i = static_cast<int>(std::floor((x - g.origin_x) / g.resolution));
    const int j = static_cast<int>(std::floor((y - g.origin_y) / g.resolution));
    return i >= 0 && j >= 0 && i < g.width && j < g.height &&
           g.probability[j * g.width + i] == 1.0f;
  };
  const hal::CameraIntrinsics& k = frame.intrinsics;
  const double* pos = data->cam_xpos + 3 * renderer->camera_id();
  const double* rot = data->cam_xmat + 9 * renderer->camera_id();
  int checked = 0;
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const double z = frame.depth_m[v * k.width + u];
      if (z <= 0.0) continue;
      const double c[3] = {z * (u - k.cx) / k.fx, -z * (v - k.cy) / k.fy,
                           -z};  // MuJoCo camera frame
      double p[3];
      for (int r = 0; r < 3; ++r)
        p[r] = pos[r] + rot[3 * r] * c[0] + rot[3 * r + 1] * c[1] + rot[3 * r + 2] * c[2];
      if (p[2] < options.band_min_z + 0.01 || p[2] > options.band_max_z - 0.01) continue;
      ++checked;
      // A surface point may sit on a cell border: one of the cells within 2 mm is occupied.
      bool hit = false;
      for (double dx : {-0.002, 0.002}) {
        for (double dy : {-0.002, 0.002}) hit |= occupied(p[0] + dx, p[1] + dy);
      }
      ASSERT_TRUE(hit) << "pixel (" << u << ", " << v << ") at " << p[0] << ", " << p[1] << ", "
                       << p[2];
    }
  }
  EXPECT_GT(checked, 50000);
}

TEST_F(GroundTruthGridTest, BadOptionsAreErrors) {
  GroundTruthGrid out;
  std::string error;
  options_.exclude_bodies = {"base"};
  EXPECT_FALSE(RasterizeGroundTruthGrid(model_.get(), data_.get(), options_, &out, &error));
  EXPECT_NE(error.find("no body named 'base'"), std::string::npos) << error;
  options_.exclude_bodies = {};
  options_.band_min_z = 2.0;
  EXPECT_FALSE(RasterizeGroundTruthGrid(model_.get(), data_.get(), options_, &out, &error));
  EXPECT_NE(error.find("band_min_z"), std::string::npos) << error;
  options_.band_min_z = 3.0;
  options_.band_max_z = 4.0;
  options_.auto_extent = true;
  EXPECT_FALSE(RasterizeGroundTruthGrid(model_.get(), data_.get(), options_, &out, &error));
  EXPECT_NE(error.find("no geom cuts the height band"), std::string::npos) << error;
}

}  // namespace
}  // namespace testbed::sim
