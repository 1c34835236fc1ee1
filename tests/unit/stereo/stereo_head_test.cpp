// End to end on a rendered world: a textured flat ground seen by a LAGR-like
// head (1 m up, 15 deg down, 0.11 m baseline). The head must put the ground
// plane at z = 0 in base_link.

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "services/stereo/core/stereo_head.hpp"

namespace farsight::stereo {
namespace {

constexpr float kTextureResolutionM = 0.01f;

// Renders what a pinhole camera at T_base_camera sees of the plane z = 0
// textured with `texture` (1 cm per texel, origin at base (0, -8 m)); sky is flat grey.
cv::Mat renderGround(const cv::Mat& texture, const StereoCalibration& c, const Eigen::Isometry3f& T_base_camera,
                     cv::Size size) {
  cv::Mat image(size, CV_8UC3, cv::Scalar(200, 190, 180));
  const Eigen::Matrix3f R = T_base_camera.linear();
  const Eigen::Vector3f t = T_base_camera.translation();
  for (int v = 0; v < size.height; ++v) {
    for (int u = 0; u < size.width; ++u) {
      const Eigen::Vector3f ray = R * Eigen::Vector3f(static_cast<float>((u - c.cx_px) / c.fx_px),
                                                      static_cast<float>((v - c.cy_px) / c.fy_px), 1.0f);
      if (ray.z() > -1e-3f) continue;
      const Eigen::Vector3f p = t + (-t.z() / ray.z()) * ray;
      const float tx = p.x() / kTextureResolutionM;
      const float ty = (p.y() + 8.0f) / kTextureResolutionM;
      if (tx < 0 || ty < 0 || tx >= static_cast<float>(texture.cols - 1) || ty >= static_cast<float>(texture.rows - 1)) {
        continue;
      }
      cv::Mat patch;
      cv::getRectSubPix(texture, cv::Size(1, 1), cv::Point2f(tx, ty), patch);
      image.at<cv::Vec3b>(v, u) = patch.at<cv::Vec3b>(0, 0);
    }
  }
  return image;
}

TEST(StereoHeadTest, RenderedFlatGroundGivesPlaneAtZeroForBothMethods) {
  StereoCalibration calib;
  calib.fx_px = 300.0;
  calib.fy_px = 300.0;
  calib.cx_px = 160.0;
  calib.cy_px = 120.0;
  calib.baseline_m = 0.11;
  calib.max_disparity_px = 47;
  const float pitch = static_cast<float>(15.0 * std::numbers::pi / 180.0);
  const Eigen::Isometry3f T_base_left = headPoseFromRpy(Eigen::Vector3f(0.0f, 0.0f, 1.0f), 0.0f, pitch, 0.0f);
  const Eigen::Isometry3f T_base_right = T_base_left * Eigen::Translation3f(static_cast<float>(calib.baseline_m), 0, 0);

  cv::Mat texture(1600, 2000, CV_8UC3);
  cv::RNG rng(3);
  rng.fill(texture, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(texture, texture, cv::Size(0, 0), 2.5);
  cv::normalize(texture, texture, 0, 255, cv::NORM_MINMAX);
  const cv::Mat left = renderGround(texture, calib, T_base_left, cv::Size(320, 240));
  const cv::Mat right = renderGround(texture, calib, T_base_right, cv::Size(320, 240));

  for (GroundPlaneMethod method : {GroundPlaneMethod::kRansacWedge, GroundPlaneMethod::kHough}) {
    StereoCoreConfig config;
    config.ground_plane.method = method;
    config.point_cloud_measured_only = true;
    auto head = StereoHead::create(config);
    ASSERT_TRUE(head.ok()) << head.error().message;
    auto frame = head->process(left, right, calib, T_base_left, 5.0);
    ASSERT_TRUE(frame.ok()) << frame.error().message;
    ASSERT_NE(frame->clouds, nullptr);
    EXPECT_GT(frame->clouds->in_range_base.size(), 10000u);
    const GroundPlaneResult& g = frame->ground_plane;
    ASSERT_TRUE(g.valid) << "inliers " << g.inlier_count << " ratio " << g.inlier_ratio;
    EXPECT_LT(g.plane.tiltRad() * 180.0 / std::numbers::pi, 1.0);
    EXPECT_LT(std::abs(g.plane.offset_m), 0.03f);
    EXPECT_GT(g.inlier_ratio, 0.8);
    // Ground points of the near cloud lie on z = 0 (a few cm of stereo noise).
    int near_ground = 0;
    for (const auto& p : frame->clouds->in_range_base.points_base) near_ground += std::abs(p.z()) < 0.05f;
    EXPECT_GT(near_ground, static_cast<int>(frame->clouds->in_range_base.size() * 9 / 10));
  }
}

TEST(StereoHeadTest, RejectsBadConfigAndBadFrames) {
  StereoCoreConfig config;
  config.point_cloud.max_range_m = 0.0;
  auto bad = StereoHead::create(config);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("point_cloud.max_range_m"), std::string::npos);
  auto head = StereoHead::create({});
  ASSERT_TRUE(head.ok());
  StereoCalibration calib;
  calib.fx_px = calib.fy_px = 300.0;
  calib.baseline_m = 0.11;
  const cv::Mat a(240, 320, CV_8UC3, cv::Scalar::all(0));
  const cv::Mat b(240, 321, CV_8UC3, cv::Scalar::all(0));
  auto frame = head->process(a, b, calib, Eigen::Isometry3f::Identity(), 0.0);
  ASSERT_FALSE(frame.ok());
  EXPECT_NE(frame.error().message.find("differ in size"), std::string::npos);
}

}  // namespace
}  // namespace farsight::stereo
