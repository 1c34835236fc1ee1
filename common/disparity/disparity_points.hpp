#pragma once
// Disparity -> depth -> 3-D point, for a rectified stereo pair (the left
// camera's optical frame: x right, y down, z forward). The one place this
// rule lives: the stereo core's point clouds (services/stereo/core/point_cloud)
// and the appearance core's per-pixel points (frame_assembly) both call it,
// so a pixel gets the same point wherever it is back-projected.
// Stateless; thread safe.

#include <cmath>

#include <opencv2/core.hpp>

#include "common/core/result.hpp"

namespace farsight::disparity {

// Depth along the optical axis [m] of a disparity [px]: z = f b / (d + doffs),
// where d + doffs must exceed min_disparity_px (and be finite) for a point to
// exist. `T` is float or double: callers keep their own precision.
template <typename T>
inline bool depthFromDisparity(T disparity_px, T doffs_px, T min_disparity_px, T focal_baseline_px_m, T& depth_m) {
  const T d = disparity_px + doffs_px;
  if (!(d > min_disparity_px) || !std::isfinite(d)) return false;  // NaN, inf and too small all skip
  depth_m = focal_baseline_px_m / d;
  return true;
}

// The inverse: the disparity [px] at which a point at depth_m appears,
// f b / z - doffs (e.g. the search range that reaches a nearest depth).
inline double disparityAtDepth(double focal_px, double baseline_m, double depth_m, double doffs_px = 0.0) {
  return focal_px * baseline_m / depth_m - doffs_px;
}

// A rectified left camera and its pair's baseline [px, m].
struct DisparityCamera {
  double fx_px = 0.0, fy_px = 0.0, cx_px = 0.0, cy_px = 0.0;
  double baseline_m = 0.0;
  double doffs_px = 0.0;          // cx_right - cx_left (Middlebury "doffs"); 0 for parallel rigs
  double min_disparity_px = 0.0;  // d + doffs at or below this gives no point
  // f in z = f b / d when the disparity says its own (ROS DisparityImage.f);
  // 0: fx_px.
  double depth_focal_px = 0.0;

  Status validate() const;  // finite; fx, fy, baseline > 0; min_disparity_px, depth_focal_px >= 0; names the field
};

// CV_32FC1 disparity [px] (non-finite or too small = none) -> CV_32FC3
// points in the optical frame [m], NaN where there is none (computed in
// double, stored as float). Errors: an empty or non-CV_32FC1 image, an
// invalid camera.
Result<cv::Mat> disparityToOpticalPoints(const cv::Mat& disparity_px, const DisparityCamera& camera);

}  // namespace farsight::disparity
