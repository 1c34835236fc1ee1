#include "services/stereo/core/stereo_head.hpp"

#include <chrono>

namespace farsight::stereo {

StereoHead::StereoHead(const StereoCoreConfig& config, StereoPipeline pipeline,
                       std::unique_ptr<GroundPlaneEstimator> plane)
    : config_(config),
      pipeline_(std::move(pipeline)),
      ground_plane_(std::move(plane)),
      clouds_(std::make_unique<StereoPointClouds>()) {}

Result<StereoHead> StereoHead::create(const StereoCoreConfig& config) {
  if (auto st = config.validate(); !st) return st.error();
  auto pipeline = StereoPipeline::create(config.disparity);
  if (!pipeline) return pipeline.error();
  auto plane = GroundPlaneEstimator::create(config.ground_plane);
  if (!plane) return plane.error();
  return StereoHead(config, std::move(*pipeline), std::move(*plane));
}

Result<StereoFrameResult> StereoHead::process(const cv::Mat& left, const cv::Mat& right,
                                              const StereoCalibration& calibration,
                                              const Eigen::Isometry3f& T_base_camera, double stamp_s) {
  using Clock = std::chrono::steady_clock;
  StereoFrameResult result;
  auto disparity = pipeline_.compute(left, right, calibration);
  if (!disparity) return disparity.error();
  result.disparity = std::move(*disparity);

  auto t0 = Clock::now();
  const cv::Mat mask = config_.point_cloud_measured_only ? result.disparity.measured_mask : cv::Mat();
  if (auto st = disparityToPointClouds(result.disparity.disparity_px, left, calibration, T_base_camera,
                                       config_.point_cloud, *clouds_, mask);
      !st) {
    return st.error();
  }
  result.clouds = clouds_.get();
  result.cloud_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();

  t0 = Clock::now();
  result.ground_plane = ground_plane_->estimate(clouds_->in_range_base.points_base, stamp_s);
  result.ground_plane_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  return result;
}

}  // namespace farsight::stereo
