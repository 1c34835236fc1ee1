#pragma once
// Disparity -> coloured 3-D points in base_link. The camera is the rectified
// left camera of the head (optical frame: x right, y down, z forward);
// T_base_camera maps optical-frame points into base_link (REP-103: x forward,
// y left, z up). Stateless; thread safe.

#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "common/core/result.hpp"
#include "services/stereo/core/stereo_pipeline.hpp"

namespace farsight::stereo {

struct Rgb8 {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;
};

// Structure of arrays: points_base[i], colours[i] and pixel_index[i] (row * width
// + col in the disparity image) describe the same point.
struct ColoredPointCloud {
  std::vector<Eigen::Vector3f> points_base;  // [m] in base_link
  std::vector<Rgb8> colours;
  std::vector<std::uint32_t> pixel_index;

  std::size_t size() const { return points_base.size(); }
  bool empty() const { return points_base.empty(); }
  void clear();
  void reserve(std::size_t n);
};

struct PointCloudConfig {
  // Range-limited cloud keeps points whose distance from the base_link origin
  // (the control point) is at most this [m]; H uses stereo up to ~10-12 m.
  double max_range_m = 12.0;
  // Disparities (after doffs) at or below this give no point: depth would be
  // unbounded or too noisy to use [px].
  double min_disparity_px = 0.5;
  bool build_full = true;  // also fill StereoPointClouds::full_base
  int stride_px = 1;       // use every stride-th row and column (>= 1)

  Status validate() const;
};

struct StereoPointClouds {
  ColoredPointCloud full_base;      // every valid disparity (when build_full)
  ColoredPointCloud in_range_base;  // range-limited by max_range_m
};

// disparity_px: CV_32FC1 as produced by StereoPipeline (non-finite = none).
// colour_image: the left image (CV_8UC3 BGR, CV_8UC4 BGRA or CV_8UC1), same size.
// use_mask: optional CV_8UC1 of the same size; pixels where it is 0 give no
// point (e.g. DisparityImage::measured_mask to leave hole-filled values out).
// Errors: empty / mismatched / wrongly typed images, invalid calibration or
// config, a non-finite transform.
Result<StereoPointClouds> disparityToPointClouds(const cv::Mat& disparity_px, const cv::Mat& colour_image,
                                                 const StereoCalibration& calibration,
                                                 const Eigen::Isometry3f& T_base_camera,
                                                 const PointCloudConfig& config = {},
                                                 const cv::Mat& use_mask = cv::Mat());

// The same into `out`, reusing its buffers: the form to call per frame.
Status disparityToPointClouds(const cv::Mat& disparity_px, const cv::Mat& colour_image,
                              const StereoCalibration& calibration, const Eigen::Isometry3f& T_base_camera,
                              const PointCloudConfig& config, StereoPointClouds& out,
                              const cv::Mat& use_mask = cv::Mat());

// A head pose from position [m] and roll/pitch/yaw [rad] of the camera body
// (x forward, y left, z up) in base_link, composed with the fixed rotation from
// the optical frame to the camera body. E.g. the LAGR head tilted 15 deg down:
// pitch = +15 deg (positive pitch points x down under REP-103).
Eigen::Isometry3f headPoseFromRpy(const Eigen::Vector3f& position_base_m, float roll_rad, float pitch_rad,
                                  float yaw_rad);

}  // namespace farsight::stereo
