#include "tools/testbed/report_image.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <utility>
#include <vector>

#include "hal/atomic_file.hpp"
#include "hal/png_image.hpp"
#include "hal/pose_interpolation.hpp"

namespace testbed::cli {
namespace {

// BGR.
const cv::Scalar kBlack(0, 0, 0);
const cv::Scalar kWallRed(0, 0, 255);
const cv::Scalar kTruthGreen(0, 170, 0);
const cv::Scalar kEstimateBlue(230, 60, 0);
const cv::Scalar kOdometryOrange(0, 140, 255);
const cv::Scalar kGridGrey(215, 215, 215);
const cv::Scalar kLoopMagenta(200, 0, 200);
const cv::Scalar kOffWallCyan(230, 200, 0);

constexpr double kMaxMapPixels = 1600.0;
constexpr double kMaxPixelsPerCell = 16.0;
constexpr int kMinWidth = 640;  // room for the legend and the plot's labels
constexpr int kPad = 12;
constexpr int kLineHeight = 20;
constexpr int kLegendHeight = 26;
constexpr int kPlotStripHeight = 230;
constexpr int kPlotLeft = 70, kPlotRight = 24, kPlotTop = 28, kPlotBottom = 44;
constexpr double kWallAlpha = 0.6;
constexpr std::int64_t kMaxGroundTruthGapNs = 1000000000;
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kFontScale = 0.45;

struct Box {
  double min_x = std::numeric_limits<double>::infinity(), min_y = min_x;
  double max_x = -min_x, max_y = -min_x;
  void Add(double x, double y) {
    min_x = std::min(min_x, x), max_x = std::max(max_x, x);
    min_y = std::min(min_y, y), max_y = std::max(max_y, y);
  }
  bool empty() const { return !(min_x <= max_x); }
};

bool Empty(const slam::ProbabilityGrid& g) { return g.width <= 0 || g.height <= 0; }

void AddGrid(const slam::ProbabilityGrid& g, const slam::Pose2& to_frame, Box* box) {
  if (Empty(g)) return;
  const double w = g.width * g.resolution, h = g.height * g.resolution;
  const double corners[4][2] = {{0.0, 0.0}, {w, 0.0}, {0.0, h}, {w, h}};
  for (const auto& d : corners) {
    const slam::Pose2 p = slam::Compose(to_frame, {g.origin_x + d[0], g.origin_y + d[1], 0.0});
    box->Add(p.x, p.y);
  }
}

// Row-major index of the cell containing grid-frame point (x, y); -1 outside the grid.
std::int64_t CellIndex(const slam::ProbabilityGrid& g, double x, double y) {
  const double u = (x - g.origin_x) / g.resolution, v = (y - g.origin_y) / g.resolution;
  if (!(u >= 0.0 && u < g.width && v >= 0.0 && v < g.height)) return -1;
  return static_cast<std::int64_t>(v) * g.width + static_cast<std::int64_t>(u);
}

// Probability of the cell containing grid-frame point (x, y); -1 outside the grid.
float CellAt(const slam::ProbabilityGrid& g, double x, double y) {
  const std::int64_t i = CellIndex(g, x, y);
  return i < 0 ? -1.0f : g.probability[static_cast<std::size_t>(i)];
}

void DrawMap(const ReportImageInputs& in, const slam::Pose2& estimate_to_frame,
             const ReportLayout& L, cv::Mat* image) {
  const slam::Pose2 inv = slam::Inverse(estimate_to_frame);
  const double c = std::cos(inv.theta), s = std::sin(inv.theta);
  const bool walls = in.has_ground_truth && !Empty(in.truth_map);
  std::vector<std::uint8_t> off_wall;  // per estimate cell
  if (walls && !Empty(in.estimate_map)) {
    off_wall.assign(in.estimate_map.probability.size(), 0);
    for (const std::int64_t i : in.off_wall_cells) {
      if (i >= 0 && static_cast<std::size_t>(i) < off_wall.size()) off_wall[i] = 1;
    }
  }
  const cv::Rect& a = L.map_area;
  for (int row = a.y; row < a.y + a.height; ++row) {
    auto* px = image->ptr<cv::Vec3b>(row);
    const double y = L.max_y - (row - a.y + 0.5) / L.pixels_per_metre;
    for (int col = a.x; col < a.x + a.width; ++col) {
      const double x = L.min_x + (col - a.x + 0.5) / L.pixels_per_metre;
      const std::int64_t cell =
          Empty(in.estimate_map)
              ? -1
              : CellIndex(in.estimate_map, inv.x + c * x - s * y, inv.y + s * x + c * y);
      const float p = cell < 0 ? -1.0f : in.estimate_map.probability[cell];
      const double grey = p < 0.0f ? 128.0 : 255.0 * (1.0 - std::min(p, 1.0f));
      cv::Vec3d bgr(grey, grey, grey);
      if (cell >= 0 && !off_wall.empty() && off_wall[cell]) {
        bgr = cv::Vec3d(kOffWallCyan[0], kOffWallCyan[1], kOffWallCyan[2]);
      }
      if (walls && CellAt(in.truth_map, x, y) >= 0.5f) {
        bgr = (1.0 - kWallAlpha) * bgr +
              kWallAlpha * cv::Vec3d(kWallRed[0], kWallRed[1], kWallRed[2]);
      }
      px[col] = cv::Vec3b(cv::saturate_cast<uchar>(bgr[0]), cv::saturate_cast<uchar>(bgr[1]),
                          cv::saturate_cast<uchar>(bgr[2]));
    }
  }
}

cv::Point Floor(const cv::Point2d& p) { return {cvFloor(p.x), cvFloor(p.y)}; }

// The used loops as lines between the estimate's poses at their two stamps (thin: many overlap).
void DrawLoops(const ReportImageInputs& in, const slam::Pose2& to_frame, const ReportLayout& L,
               cv::Mat* image) {
  const auto pose_at = [&](std::int64_t stamp, slam::Pose2* pose) {
    for (const slam::StampedPose& p : in.estimate) {
      if (p.stamp_ns == stamp) {
        *pose = slam::Compose(to_frame, p.pose);
        return true;
      }
    }
    return false;
  };
  for (const ReportImageInputs::Loop& loop : in.loops) {
    slam::Pose2 a, b;
    if (!pose_at(loop.from_stamp_ns, &a) || !pose_at(loop.to_stamp_ns, &b)) continue;
    cv::line(*image, Floor(L.MapPixel(a.x, a.y)), Floor(L.MapPixel(b.x, b.y)),
             loop.false_loop ? kWallRed : kLoopMagenta, 1, cv::LINE_AA);
    cv::circle(*image, Floor(L.MapPixel(b.x, b.y)), 3, loop.false_loop ? kWallRed : kLoopMagenta, 1,
               cv::LINE_AA);
  }
}

void DrawPath(const std::vector<slam::StampedPose>& path, const slam::Pose2& to_frame,
              const cv::Scalar& colour, const ReportLayout& L, cv::Mat* image) {
  std::vector<cv::Point> points;
  for (const auto& p : path) {
    const slam::Pose2 q = slam::Compose(to_frame, p.pose);
    points.push_back(Floor(L.MapPixel(q.x, q.y)));
  }
  if (!points.empty()) cv::polylines(*image, points, false, colour, 2, cv::LINE_8);
}

void Text(cv::Mat* image, const std::string& text, cv::Point origin, const cv::Scalar& colour) {
  cv::putText(*image, text, origin, kFont, kFontScale, colour, 1, cv::LINE_AA);
}

std::string Number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

// The smallest 1, 2 or 5 x 10^n >= x (x > 0): a readable tick step.
double NiceStep(double x) {
  const double decade = std::pow(10.0, std::floor(std::log10(x)));
  for (const double m : {1.0, 2.0, 5.0}) {
    if (m * decade >= x * (1.0 - 1e-9)) return m * decade;
  }
  return 10.0 * decade;
}

// Each pose whose stamp the ground truth covers, against it: t in s since t0, |T p - p_gt| in m
// and the heading error, T p's minus the truth's, in degrees within [-180, 180).
struct PoseError {
  double t_s = 0.0, position_m = 0.0, heading_deg = 0.0;
};

std::vector<PoseError> PoseErrors(const std::vector<slam::StampedPose>& path,
                                  const slam::Pose2& to_truth,
                                  const std::vector<slam::StampedPose>& ground_truth,
                                  std::int64_t t0_ns) {
  std::vector<PoseError> errors;
  for (const auto& p : path) {
    slam::Pose2 truth;
    if (!hal::InterpolatePose(ground_truth, p.stamp_ns, kMaxGroundTruthGapNs, &truth)) continue;
    const slam::Pose2 q = slam::Compose(to_truth, p.pose);
    errors.push_back({1e-9 * static_cast<double>(p.stamp_ns - t0_ns),
                      std::hypot(q.x - truth.x, q.y - truth.y),
                      slam::NormalizeAngle(q.theta - truth.theta) * 180.0 / M_PI});
  }
  return errors;
}

// One plot's axes box: grid lines every t_step and y_step, labels, a frame and a title.
void DrawAxes(const cv::Rect& a, double t_max, double t_step, double y_min, double y_max,
              double y_step, const std::string& title,
              const std::function<cv::Point2d(double, double)>& pixel, cv::Mat* image) {
  for (double t = 0.0; t <= t_max + 1e-9; t += t_step) {
    const cv::Point p = Floor(pixel(t, y_min));
    cv::line(*image, {p.x, a.y}, p, kGridGrey, 1);
    Text(image, Number(t), {p.x - 8, a.y + a.height + 16}, kBlack);
  }
  for (double y = y_min; y <= y_max + 1e-9 * y_step; y += y_step) {
    const bool zero = std::abs(y) < 1e-9 * y_step;  // the sum of the steps, not exactly 0
    const cv::Point p = Floor(pixel(0.0, zero ? 0.0 : y));
    // A signed axis draws its zero line black.
    cv::line(*image, p, {a.x + a.width - 1, p.y}, zero && y_min < 0.0 ? kBlack : kGridGrey, 1);
    Text(image, Number(zero ? 0.0 : y), {a.x - 44, p.y + 5}, kBlack);
  }
  cv::rectangle(*image, a, kBlack, 1);
  Text(image, title, {a.x - 44, a.y - 10}, kBlack);
  Text(image, "time (s)", {a.x + a.width / 2 - 30, a.y + a.height + 36}, kBlack);
}

void DrawSeries(const std::vector<cv::Point2d>& series, const cv::Scalar& colour,
                const std::function<cv::Point2d(double, double)>& pixel, cv::Mat* image) {
  std::vector<cv::Point> points;
  for (const auto& p : series) points.push_back(Floor(pixel(p.x, p.y)));
  if (!points.empty()) cv::polylines(*image, points, false, colour, 2, cv::LINE_8);
}

// The two plots below the map: position error, and heading error (signed, symmetric axis).
void DrawPlots(const std::vector<PoseError>& estimate, const std::vector<PoseError>& odometry,
               ReportLayout* L, cv::Mat* image) {
  double t_max = 0.0, e_max = 0.0, h_max = 0.0;
  for (const auto* series : {&estimate, &odometry}) {
    for (const PoseError& p : *series) {
      t_max = std::max(t_max, p.t_s);
      e_max = std::max(e_max, p.position_m);
      h_max = std::max(h_max, std::abs(p.heading_deg));
    }
  }
  const double t_step = NiceStep(t_max > 0.0 ? t_max / 8.0 : 0.1);
  const double e_step = NiceStep(e_max > 0.0 ? e_max / 4.0 : 0.025);
  const double h_step = NiceStep(h_max > 0.0 ? h_max / 2.0 : 0.5);
  L->plot_t_max_s = std::max(1.0, std::ceil(t_max / t_step - 1e-9)) * t_step;
  L->plot_error_max_m = std::max(1.0, std::ceil(e_max / e_step - 1e-9)) * e_step;
  L->heading_plot_max_deg = std::max(1.0, std::ceil(h_max / h_step - 1e-9)) * h_step;
  const auto position = [L](double t, double e) { return L->PlotPixel(t, e); };
  const auto heading = [L](double t, double h) { return L->HeadingPlotPixel(t, h); };
  DrawAxes(L->plot_area, L->plot_t_max_s, t_step, 0.0, L->plot_error_max_m, e_step,
           "position error (m) |T p - p_gt|", position, image);
  DrawAxes(L->heading_plot_area, L->plot_t_max_s, t_step, -L->heading_plot_max_deg,
           L->heading_plot_max_deg, h_step, "heading error (deg), estimate minus truth", heading,
           image);
  if (estimate.empty() && odometry.empty()) {
    Text(image, "no pose stamped within the ground truth",
         {L->plot_area.x + 10, L->plot_area.y + 20}, kBlack);
  }
  for (const auto& [series, colour] :
       {std::pair{&odometry, kOdometryOrange}, std::pair{&estimate, kEstimateBlue}}) {
    std::vector<cv::Point2d> e, h;
    for (const PoseError& p : *series) {
      e.emplace_back(p.t_s, p.position_m);
      h.emplace_back(p.t_s, p.heading_deg);
    }
    DrawSeries(e, colour, position, image);
    DrawSeries(h, colour, heading, image);
  }
}

void DrawLegend(const ReportImageInputs& in, int top, cv::Mat* image) {
  struct Item {
    const char* label;
    cv::Scalar colour;
    bool patch;
  };
  std::vector<Item> items;
  if (in.has_ground_truth) items.push_back({"true walls", kWallRed, true});
  if (in.has_ground_truth && !in.off_wall_cells.empty()) {
    items.push_back({"mapped > 2 cells off them", kOffWallCyan, true});
  }
  if (in.has_ground_truth) items.push_back({"ground truth", kTruthGreen, false});
  items.push_back({"estimate", kEstimateBlue, false});
  if (in.has_ground_truth && !in.odometry.empty()) {
    items.push_back({"odometry", kOdometryOrange, false});
  }
  if (!in.loops.empty()) items.push_back({"loops used", kLoopMagenta, false});
  int x = kPad;
  const int y = top + kLegendHeight / 2;
  for (const Item& item : items) {
    if (item.patch) {
      cv::rectangle(*image, cv::Rect(x, y - 6, 20, 12), item.colour, cv::FILLED);
    } else {
      cv::line(*image, {x, y}, {x + 20, y}, item.colour, 2);
    }
    Text(image, item.label, {x + 26, y + 5}, kBlack);
    x += 36 + cv::getTextSize(item.label, kFont, kFontScale, 1, nullptr).width;
  }
  Text(image, "map: black occupied, white free, grey unknown", {x + 12, y + 5}, kBlack);
}

}  // namespace

cv::Point2d ReportLayout::MapPixel(double x, double y) const {
  return {map_area.x + (x - min_x) * pixels_per_metre, map_area.y + (max_y - y) * pixels_per_metre};
}

cv::Point2d ReportLayout::PlotPixel(double t_s, double error_m) const {
  return {plot_area.x + t_s / plot_t_max_s * plot_area.width,
          plot_area.y + plot_area.height - error_m / plot_error_max_m * plot_area.height};
}

cv::Point2d ReportLayout::HeadingPlotPixel(double t_s, double error_deg) const {
  const cv::Rect& a = heading_plot_area;
  return {a.x + t_s / plot_t_max_s * a.width,
          a.y + 0.5 * a.height * (1.0 - error_deg / heading_plot_max_deg)};
}

ReportImage RenderReportImage(const ReportImageInputs& in) {
  const bool gt = in.has_ground_truth;
  // Without ground truth the SLAM frame is the drawing frame.
  const slam::Pose2 estimate_to_frame = gt ? in.estimate_to_truth : slam::Pose2{};

  Box box;
  AddGrid(in.estimate_map, estimate_to_frame, &box);
  if (gt) AddGrid(in.truth_map, slam::Pose2{}, &box);
  const auto add_path = [&](const std::vector<slam::StampedPose>& path, const slam::Pose2& to) {
    for (const auto& p : path) {
      const slam::Pose2 q = slam::Compose(to, p.pose);
      box.Add(q.x, q.y);
    }
  };
  add_path(in.estimate, estimate_to_frame);
  if (gt) add_path(in.odometry, in.odometry_to_truth);
  if (gt) add_path(in.ground_truth, slam::Pose2{});
  if (box.empty()) box.Add(0.0, 0.0);

  double resolution = std::numeric_limits<double>::infinity();
  if (!Empty(in.estimate_map)) resolution = in.estimate_map.resolution;
  if (gt && !Empty(in.truth_map)) resolution = std::min(resolution, in.truth_map.resolution);
  if (!std::isfinite(resolution)) resolution = 0.05;
  // At least 1 m across, so that a lone point still gets a panel.
  const auto at_least_1m = [](double* lo, double* hi) {
    const double grow = std::max(0.0, 1.0 - (*hi - *lo)) / 2.0;
    *lo -= grow, *hi += grow;
  };
  at_least_1m(&box.min_x, &box.max_x);
  at_least_1m(&box.min_y, &box.max_y);
  const double cells = std::max(box.max_x - box.min_x, box.max_y - box.min_y) / resolution;

  ReportImage out;
  ReportLayout& L = out.layout;
  L.pixels_per_metre = std::min(kMaxPixelsPerCell, kMaxMapPixels / cells) / resolution;
  L.min_x = box.min_x;
  L.max_y = box.max_y;

  std::vector<std::string> title = in.title_lines;
  if (!gt) title.push_back("no ground truth: the map and the estimated path in the SLAM frame");
  const int map_w =
      std::max(1, static_cast<int>(std::ceil((box.max_x - box.min_x) * L.pixels_per_metre)));
  const int map_h =
      std::max(1, static_cast<int>(std::ceil((box.max_y - box.min_y) * L.pixels_per_metre)));
  const int width = std::max(map_w + 2 * kPad, kMinWidth);
  const int legend_top = kPad / 2 + kLineHeight * static_cast<int>(title.size());
  L.map_area = cv::Rect((width - map_w) / 2, legend_top + kLegendHeight, map_w, map_h);
  int height = L.map_area.y + map_h + kPad;
  if (gt) {
    for (cv::Rect* area : {&L.plot_area, &L.heading_plot_area}) {
      *area = cv::Rect(kPlotLeft, height + kPlotTop, width - kPlotLeft - kPlotRight,
                       kPlotStripHeight - kPlotTop - kPlotBottom);
      height += kPlotStripHeight;
    }
  }
  out.image = cv::Mat(height, width, CV_8UC3, cv::Scalar(255, 255, 255));

  for (std::size_t i = 0; i < title.size(); ++i) {
    Text(&out.image, title[i], {kPad, kPad / 2 + kLineHeight * static_cast<int>(i + 1) - 5},
         kBlack);
  }
  DrawLegend(in, legend_top, &out.image);
  DrawMap(in, estimate_to_frame, L, &out.image);
  if (gt) DrawPath(in.odometry, in.odometry_to_truth, kOdometryOrange, L, &out.image);
  if (gt) DrawPath(in.ground_truth, slam::Pose2{}, kTruthGreen, L, &out.image);
  DrawPath(in.estimate, estimate_to_frame, kEstimateBlue, L, &out.image);
  DrawLoops(in, estimate_to_frame, L, &out.image);
  if (gt) {
    const std::int64_t t0 = in.ground_truth.empty() ? 0 : in.ground_truth.front().stamp_ns;
    DrawPlots(PoseErrors(in.estimate, in.estimate_to_truth, in.ground_truth, t0),
              PoseErrors(in.odometry, in.odometry_to_truth, in.ground_truth, t0), &L, &out.image);
  }
  return out;
}

bool EncodeReportImage(const ReportImageInputs& in, std::string* png, std::string* error) {
  const cv::Mat bgr = RenderReportImage(in).image;
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  const std::vector<std::uint8_t> samples(rgb.data, rgb.data + rgb.total() * rgb.elemSize());
  return hal::EncodePng8(rgb.cols, rgb.rows, 3, samples, png, error);
}

bool WriteReportImage(const std::string& path, const ReportImageInputs& in, std::string* error) {
  std::string png;
  if (!EncodeReportImage(in, &png, error)) {
    *error = path + ": " + *error;
    return false;
  }
  return hal::WriteFileAtomically(path, png, error);
}

}  // namespace testbed::cli
