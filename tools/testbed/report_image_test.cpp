#include "tools/testbed/report_image.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

namespace testbed::cli {
namespace {

// 20 x 10 cells of 0.1 m from (0, 0): the map spans [0, 2] x [0, 1] m.
slam::ProbabilityGrid Grid(float fill) {
  slam::ProbabilityGrid g;
  g.resolution = 0.1;
  g.width = 20;
  g.height = 10;
  g.probability.assign(200, fill);
  return g;
}

void Set(slam::ProbabilityGrid* g, int col, int row, float p) {
  g->probability[static_cast<std::size_t>(row) * g->width + col] = p;
}

// Estimate: free, one occupied cell (2, 4) centred (0.25, 0.45), an unknown cell (18, 8) centred
// (1.85, 0.85), column 15 occupied on rows 0-4. Truth: a wall on column 15 (x = 1.5-1.6 m).
// Paths over t = 0..10 s: truth (0.2 + 0.08 t, 0.75); estimate 0.5 m below it (error 0.5 m);
// odometry 0.2 + 0.02 t m above it in its frame, which odometry_to_truth moves 0.2 m down (error
// 0.02 t m). All inside the grids, so the drawn extent is [0, 2] x [0, 1] m. Headings: truth 0,
// estimate 0.05 rad (2.865 deg), odometry -0.02 rad (-1.146 deg).
ReportImageInputs Inputs() {
  ReportImageInputs in;
  in.estimate_map = Grid(0.0f);
  Set(&in.estimate_map, 2, 4, 1.0f);
  Set(&in.estimate_map, 18, 8, -1.0f);
  for (int r = 0; r <= 4; ++r) Set(&in.estimate_map, 15, r, 1.0f);
  in.has_ground_truth = true;
  in.truth_map = Grid(0.0f);
  for (int r = 0; r < 10; ++r) Set(&in.truth_map, 15, r, 1.0f);
  in.odometry_to_truth = {0.0, -0.2, 0.0};
  for (int t = 0; t <= 10; ++t) {
    const std::int64_t stamp = t * 1000000000LL;
    const double x = 0.2 + 0.08 * t;
    in.ground_truth.push_back({stamp, {x, 0.75, 0.0}});
    in.estimate.push_back({stamp, {x, 0.25, 0.05}});
    in.odometry.push_back({stamp, {x, 0.95 + 0.02 * t, -0.02}});
  }
  in.title_lines = {"synthetic, seed 1", "ATE 0.5 m (odometry 0.1 m)"};
  return in;
}

// Colour checks on a BGR pixel.
bool IsRed(const cv::Vec3b& p) { return p[2] > p[1] + 80 && p[2] > p[0] + 80; }
bool IsGreen(const cv::Vec3b& p) { return p[1] > p[2] + 80 && p[1] > p[0] + 80; }
bool IsBlue(const cv::Vec3b& p) { return p[0] > p[1] + 80 && p[0] > p[2] + 80; }
bool IsOrange(const cv::Vec3b& p) { return p[2] > 200 && p[1] > 100 && p[1] < 180 && p[0] < 60; }

// The pixel of drawing-frame point (x, y) m at `ppm` pixels per metre, y up, map_area's top-left
// corner at (min_x, max_y).
cv::Vec3b At(const ReportImage& r, double ppm, double min_x, double max_y, double x, double y) {
  const int col = r.layout.map_area.x + static_cast<int>(std::floor((x - min_x) * ppm));
  const int row = r.layout.map_area.y + static_cast<int>(std::floor((max_y - y) * ppm));
  return r.image.at<cv::Vec3b>(row, col);
}

TEST(ReportImage, DrawsMapWallsPathsAndErrorPlot) {
  const ReportImage r = RenderReportImage(Inputs());
  ASSERT_EQ(r.image.type(), CV_8UC3);
  // 20 cells across: min(16, 1600 / 20) = 16 px per 0.1 m cell = 160 px/m; 320 x 160 px.
  EXPECT_DOUBLE_EQ(r.layout.pixels_per_metre, 160.0);
  EXPECT_EQ(r.layout.map_area.width, 320);
  EXPECT_EQ(r.layout.map_area.height, 160);
  EXPECT_DOUBLE_EQ(r.layout.min_x, 0.0);
  EXPECT_DOUBLE_EQ(r.layout.max_y, 1.0);
  const auto at = [&](double x, double y) { return At(r, 160.0, 0.0, 1.0, x, y); };
  EXPECT_EQ(at(0.25, 0.45), cv::Vec3b(0, 0, 0));        // estimated occupied: black
  EXPECT_EQ(at(1.05, 0.55), cv::Vec3b(255, 255, 255));  // estimated free: white
  EXPECT_EQ(at(1.85, 0.85), cv::Vec3b(128, 128, 128));  // unknown: mid grey
  // True wall: red at 60 % over black (0, 0, 153) where estimated, over white where missed.
  EXPECT_EQ(at(1.55, 0.25), cv::Vec3b(0, 0, 153));
  EXPECT_EQ(at(1.55, 0.75), cv::Vec3b(102, 102, 255));
  EXPECT_TRUE(IsRed(at(1.55, 0.75)));
  EXPECT_TRUE(IsGreen(at(0.36, 0.75)));  // true path at t = 2 s
  EXPECT_TRUE(IsBlue(at(0.36, 0.25)));   // estimate at t = 2 s
  EXPECT_TRUE(IsOrange(at(0.6, 0.85)));  // odometry at t = 5 s, aligned (0.2 m lower)

  // The error plot strip below the map: t up to 10 s (steps of 2), error up to 0.6 m (steps of
  // 0.2, the first above 0.5).
  ASSERT_FALSE(r.layout.plot_area.empty());
  EXPECT_GT(r.layout.plot_area.y, r.layout.map_area.y + r.layout.map_area.height);
  EXPECT_LE(r.layout.plot_area.y + r.layout.plot_area.height, r.image.rows);
  EXPECT_DOUBLE_EQ(r.layout.plot_t_max_s, 10.0);
  EXPECT_NEAR(r.layout.plot_error_max_m, 0.6, 1e-12);
  const cv::Rect& a = r.layout.plot_area;
  const auto plot = [&](double t, double e) {
    const double col = a.x + t / 10.0 * a.width, row = a.y + a.height - e / 0.6 * a.height;
    return r.image.at<cv::Vec3b>(static_cast<int>(std::floor(row)),
                                 static_cast<int>(std::floor(col)));
  };
  EXPECT_TRUE(IsBlue(plot(5.0, 0.5)));    // estimate error, constant 0.5 m
  EXPECT_TRUE(IsOrange(plot(5.0, 0.1)));  // odometry error 0.02 t
  EXPECT_FALSE(IsBlue(plot(5.0, 0.3)));

  // The heading plot below it, symmetric about 0: 2.865 deg at most, steps of 2 (the first 1, 2
  // or 5 at or above half of it), so +-4 deg.
  const cv::Rect& h = r.layout.heading_plot_area;
  ASSERT_FALSE(h.empty());
  EXPECT_GE(h.y, a.y + a.height);
  EXPECT_LE(h.y + h.height, r.image.rows);
  EXPECT_DOUBLE_EQ(r.layout.heading_plot_max_deg, 4.0);
  const auto heading = [&](double t, double deg) {
    const cv::Point2d p = r.layout.HeadingPlotPixel(t, deg);
    EXPECT_NEAR(p.x, h.x + t / 10.0 * h.width, 1e-9);
    EXPECT_NEAR(p.y, h.y + h.height * (4.0 - deg) / 8.0, 1e-9);
    return r.image.at<cv::Vec3b>(static_cast<int>(std::floor(p.y)),
                                 static_cast<int>(std::floor(p.x)));
  };
  EXPECT_TRUE(IsBlue(heading(5.0, 2.865)));
  EXPECT_TRUE(IsOrange(heading(5.0, -1.146)));
  EXPECT_FALSE(IsBlue(heading(5.0, -2.865)));
}

TEST(ReportImage, DrawsTheOccupiedCellsOffTheWallsInCyan) {
  ReportImageInputs in = Inputs();
  // Cell (2, 4), 12 cells from the true wall, as map accuracy lists it; an index past the grid is
  // ignored.
  in.off_wall_cells = {4 * 20 + 2, 200, -1};
  const ReportImage r = RenderReportImage(in);
  const auto at = [&](double x, double y) { return At(r, 160.0, 0.0, 1.0, x, y); };
  EXPECT_EQ(at(0.25, 0.45), cv::Vec3b(230, 200, 0));
  EXPECT_EQ(at(0.21, 0.41), cv::Vec3b(230, 200, 0));    // the whole cell
  EXPECT_EQ(at(0.35, 0.45), cv::Vec3b(255, 255, 255));  // its free neighbour
  EXPECT_EQ(at(1.55, 0.25), cv::Vec3b(0, 0, 153));      // the wall mapped where it is
  // Without ground truth there are no true walls to be off.
  in.has_ground_truth = false;
  const ReportImage plain = RenderReportImage(in);
  EXPECT_EQ(
      At(plain, plain.layout.pixels_per_metre, plain.layout.min_x, plain.layout.max_y, 0.25, 0.45),
      cv::Vec3b(0, 0, 0));
}

TEST(ReportImage, RotatedAlignmentMovesTheEstimate) {
  // (1, 0, +90 deg) maps (x, y) to (1 - y, x): the occupied cell's centre (0.25, 0.45) goes to
  // (0.55, 0.25), the estimate map to [0, 1] x [0, 2], so the extent is [0, 2] x [0, 2].
  ReportImageInputs in = Inputs();
  in.estimate_to_truth = {1.0, 0.0, M_PI / 2};
  const ReportImage r = RenderReportImage(in);
  EXPECT_DOUBLE_EQ(r.layout.max_y, 2.0);
  const auto at = [&](double x, double y) { return At(r, 160.0, 0.0, 2.0, x, y); };
  EXPECT_EQ(at(0.55, 0.25), cv::Vec3b(0, 0, 0));
  // (0.25, 0.45) comes from estimate point (0.45, 0.75), a free cell.
  EXPECT_EQ(at(0.25, 0.45), cv::Vec3b(255, 255, 255));
  EXPECT_TRUE(IsBlue(at(0.75, 0.36)));  // estimate at t = 2 s: (0.36, 0.25) -> (0.75, 0.36)
}

TEST(ReportImage, WithoutGroundTruthDrawsTheSlamFrameAndNoPlot) {
  ReportImageInputs in = Inputs();
  in.has_ground_truth = false;
  in.estimate_to_truth = {5.0, 5.0, 1.0};  // ignored
  const ReportImage r = RenderReportImage(in);
  EXPECT_TRUE(r.layout.plot_area.empty());
  EXPECT_TRUE(r.layout.heading_plot_area.empty());
  EXPECT_LT(r.image.rows, r.layout.map_area.y + r.layout.map_area.height + 30);
  const auto at = [&](double x, double y) { return At(r, 160.0, 0.0, 1.0, x, y); };
  EXPECT_EQ(at(0.25, 0.45), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(at(1.55, 0.75), cv::Vec3b(255, 255, 255));  // no true walls
  EXPECT_TRUE(IsBlue(at(0.36, 0.25)));
  EXPECT_FALSE(IsGreen(at(0.36, 0.75)));
}

TEST(ReportImage, LargeMapIsShrunkTo1600Pixels) {
  // 3200 cells of 5 cm across: 1600 / 3200 = 0.5 px per cell = 10 px/m, 1600 px wide.
  ReportImageInputs in;
  in.estimate_map.resolution = 0.05;
  in.estimate_map.width = 3200;
  in.estimate_map.height = 40;
  in.estimate_map.probability.assign(3200 * 40, -1.0f);
  const ReportImage r = RenderReportImage(in);
  EXPECT_DOUBLE_EQ(r.layout.pixels_per_metre, 10.0);
  EXPECT_EQ(r.layout.map_area.width, 1600);
  EXPECT_LE(r.image.cols, 1600 + 2 * 12);
}

TEST(ReportImage, EmptyInputsStillRender) {
  const ReportImage r = RenderReportImage(ReportImageInputs{});
  EXPECT_FALSE(r.image.empty());
  ReportImageInputs in;
  in.has_ground_truth = true;
  EXPECT_FALSE(RenderReportImage(in).layout.plot_area.empty());
}

TEST(ReportImage, WritesAPngAtomically) {
  const std::string path =
      ::testing::TempDir() + "report_image_test_" + std::to_string(::getpid()) + ".png";
  std::string error;
  ASSERT_TRUE(WriteReportImage(path, Inputs(), &error)) << error;
  std::ifstream file(path, std::ios::binary);
  const std::vector<uchar> bytes((std::istreambuf_iterator<char>(file)),
                                 std::istreambuf_iterator<char>());
  const cv::Mat decoded = cv::imdecode(bytes, cv::IMREAD_COLOR);
  const cv::Mat rendered = RenderReportImage(Inputs()).image;
  ASSERT_FALSE(decoded.empty());
  EXPECT_EQ(cv::norm(decoded, rendered, cv::NORM_INF), 0.0);  // PNG is lossless
  std::remove(path.c_str());
}

TEST(ReportImage, UnwritablePathFailsNamingIt) {
  const std::string path = "/nonexistent-report-dir/run/report.png";
  std::string error;
  EXPECT_FALSE(WriteReportImage(path, Inputs(), &error));
  EXPECT_NE(error.find(path), std::string::npos) << error;
}

}  // namespace
}  // namespace testbed::cli
