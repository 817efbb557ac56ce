// A run's `report.png`: the estimated map with the true walls and the three paths over it, and
// below it the position and heading errors of the estimate and of the odometry over time. Needs
// OpenCV, so it is built with the simulation only.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "slam/pose2.hpp"
#include "slam/rbpf.hpp"
#include "slam/sensor_data.hpp"

namespace testbed::cli {

/// What the report shows. With ground truth everything is drawn in the truth frame: the estimate
/// and the odometry are mapped there by their own alignments (TrajectoryErrors::alignment of each
/// against the ground truth). Without, only the map and the estimated path are drawn, in the SLAM
/// frame, and the title says "no ground truth".
struct ReportImageInputs {
  slam::ProbabilityGrid estimate_map;  ///< SLAM frame; may be empty (0 x 0)
  bool has_ground_truth = false;       ///< the members down to `ground_truth` are used
  slam::ProbabilityGrid truth_map;     ///< truth frame, p >= 0.5 is a wall; may be empty
  /// Cells of `estimate_map` (row-major indices) mapped occupied but more than 2 cells from every
  /// true wall: what map precision within 2 cells counts against
  /// (slam::ToleranceAccuracy::unmatched_cells). Drawn cyan instead of the map's black.
  std::vector<std::int64_t> off_wall_cells;
  slam::Pose2 estimate_to_truth;                ///< maps SLAM-frame points into the truth frame
  slam::Pose2 odometry_to_truth;                ///< maps odometry-frame points into the truth frame
  std::vector<slam::StampedPose> estimate;      ///< SLAM frame
  std::vector<slam::StampedPose> odometry;      ///< odometry frame (not yet aligned)
  std::vector<slam::StampedPose> ground_truth;  ///< truth frame, sorted by stamp
  /// Loops the filter used (docs/LOOP_CLOSURE.md): a line from the estimate's pose at the older
  /// scan to its pose at the newer one; `false_loop` when the truth says the loop was wrong.
  struct Loop {
    std::int64_t from_stamp_ns = 0, to_stamp_ns = 0;
    bool false_loop = false;
  };
  std::vector<Loop> loops;
  /// Printed at the top, one per line, e.g. "sim-office seed 3, ATE 0.043 m (odometry 0.21 m)".
  std::vector<std::string> title_lines;
};

/// Where a rendered report put things, in pixels of the image (column right, row down).
struct ReportLayout {
  /// Map scale: min(16, 1600 / the drawn extent in cells of the finer grid) pixels per cell, so a
  /// map up to 1600 cells across gets at least 1 px per cell and the map is at most 1600 px wide.
  double pixels_per_metre = 0.0;
  double min_x = 0.0;  ///< m, drawing frame: the x of map_area's left edge
  double max_y = 0.0;  ///< m, drawing frame: the y of map_area's top edge (y grows upwards)
  cv::Rect map_area;   ///< the map panel
  /// The position error plot's axes box, empty without ground truth: t = 0 s at its left edge and
  /// plot_t_max_s at its right; 0 m at its bottom edge and plot_error_max_m at its top.
  cv::Rect plot_area;
  double plot_t_max_s = 0.0;      ///< s since the first ground-truth stamp
  double plot_error_max_m = 0.0;  ///< m
  /// The heading error plot's axes box, below the position error's (empty without ground truth):
  /// the same time axis; -heading_plot_max_deg at its bottom edge, +heading_plot_max_deg at its
  /// top, 0 in the middle.
  cv::Rect heading_plot_area;
  double heading_plot_max_deg = 0.0;  ///< degrees

  /// Fractional pixel (column, row) of a drawing-frame point in metres; pixel (c, r) covers
  /// [c, c + 1) x [r, r + 1).
  cv::Point2d MapPixel(double x, double y) const;
  /// Fractional pixel of a plot point: t in s, error in m.
  cv::Point2d PlotPixel(double t_s, double error_m) const;
  /// Fractional pixel of a heading plot point: t in s, error in degrees.
  cv::Point2d HeadingPlotPixel(double t_s, double error_deg) const;
};

struct ReportImage {
  cv::Mat image;  ///< CV_8UC3, BGR
  ReportLayout layout;
};

/// Draws the report. Colours: estimated map grey levels 255 (1 - p) (unknown and outside the map
/// mid grey 128), its off-wall cells cyan, true walls red blended at 60 % over it, true path green,
/// estimated path blue, odometry orange. The two plots show |T p - p_gt| and the heading error (T
/// p's heading minus the truth's, wrapped to [-180, 180) degrees) against time for the estimate and
/// the odometry, the ground truth interpolated at each pose's stamp (hal::InterpolatePose; a pose
/// outside the ground truth's time span, or between two ground-truth poses more than 1 s apart, is
/// left out), t in s since the first ground-truth stamp.
ReportImage RenderReportImage(const ReportImageInputs& in);

/// The PNG bytes of RenderReportImage(in); false with `*error` when encoding fails.
bool EncodeReportImage(const ReportImageInputs& in, std::string* png, std::string* error);

/// Renders and writes `path` atomically as PNG. Returns false with `*error` naming `path`.
bool WriteReportImage(const std::string& path, const ReportImageInputs& in, std::string* error);

}  // namespace testbed::cli
