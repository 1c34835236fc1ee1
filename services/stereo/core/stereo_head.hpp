#pragma once
// One stereo head end to end: rectified pair -> disparity -> coloured clouds
// in base_link -> ground plane. This is the single call the DDS adapter's
// image-pair handler makes; it owns the per-head state (matcher caches,
// scratch buffers, the ground plane estimator's last good plane).
// Not thread safe: one instance per head and thread.

#include <memory>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "common/core/result.hpp"
#include "services/stereo/core/ground_plane.hpp"
#include "services/stereo/core/point_cloud.hpp"
#include "services/stereo/core/stereo_config.hpp"
#include "services/stereo/core/stereo_pipeline.hpp"

namespace farsight::stereo {

struct StereoFrameResult {
  DisparityImage disparity;  // disparity_px, measured_mask, stage timings
  const StereoPointClouds* clouds = nullptr;  // owned by the StereoHead, valid until the next process()
  GroundPlaneResult ground_plane;             // fitted to clouds->in_range_base
  double cloud_ms = 0.0;
  double ground_plane_ms = 0.0;
};

class StereoHead {
 public:
  // Errors: any invalid section of the config, naming the key.
  static Result<StereoHead> create(const StereoCoreConfig& config);

  // left/right: rectified pair (see StereoPipeline::compute); T_base_camera:
  // left optical frame -> base_link at the frame's time; stamp_s: frame time
  // [s], used for the last good plane's age. Errors: bad images or
  // calibration (the frame should be counted as rejected).
  Result<StereoFrameResult> process(const cv::Mat& left, const cv::Mat& right, const StereoCalibration& calibration,
                                    const Eigen::Isometry3f& T_base_camera, double stamp_s);

  const StereoCoreConfig& config() const { return config_; }

 private:
  StereoHead(const StereoCoreConfig& config, StereoPipeline pipeline, std::unique_ptr<GroundPlaneEstimator> plane);

  StereoCoreConfig config_;
  StereoPipeline pipeline_;
  std::unique_ptr<GroundPlaneEstimator> ground_plane_;
  std::unique_ptr<StereoPointClouds> clouds_;  // reused buffers (stable address for StereoFrameResult)
};

}  // namespace farsight::stereo
