// Point clouds from synthetic disparities of known planes must land on the
// analytic positions.

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "services/stereo/core/point_cloud.hpp"

namespace farsight::stereo {
namespace {

StereoCalibration testCalibration() {
  StereoCalibration c;
  c.fx_px = 300.0;
  c.fy_px = 310.0;
  c.cx_px = 160.0;
  c.cy_px = 120.0;
  c.baseline_m = 0.11;
  c.doffs_px = 0.0;
  c.min_disparity_px = 0;
  c.max_disparity_px = 63;
  return c;
}

TEST(PointCloudTest, FrontoParallelPlaneIdentityPose) {
  const StereoCalibration calib = testCalibration();
  const double depth_m = 5.0;
  cv::Mat disparity(240, 320, CV_32FC1, cv::Scalar(calib.fx_px * calib.baseline_m / depth_m));
  disparity.at<float>(10, 20) = kInvalidDisparity;
  disparity.at<float>(11, 20) = std::numeric_limits<float>::quiet_NaN();
  cv::Mat colour(240, 320, CV_8UC3, cv::Scalar(10, 20, 30));  // B, G, R
  PointCloudConfig config;
  config.max_range_m = 100.0;
  auto clouds = disparityToPointClouds(disparity, colour, calib, Eigen::Isometry3f::Identity(), config);
  ASSERT_TRUE(clouds.ok()) << clouds.error().message;
  const ColoredPointCloud& cloud = clouds->full_base;
  ASSERT_EQ(cloud.size(), 320u * 240u - 2u);
  EXPECT_EQ(clouds->in_range_base.size(), cloud.size());
  for (std::size_t i = 0; i < cloud.size(); i += 97) {
    const int u = static_cast<int>(cloud.pixel_index[i] % 320);
    const int v = static_cast<int>(cloud.pixel_index[i] / 320);
    const Eigen::Vector3f& p = cloud.points_base[i];
    EXPECT_NEAR(p.z(), depth_m, 1e-4);
    EXPECT_NEAR(p.x(), (u - calib.cx_px) * depth_m / calib.fx_px, 1e-4);
    EXPECT_NEAR(p.y(), (v - calib.cy_px) * depth_m / calib.fy_px, 1e-4);
  }
  // A mask leaves pixels out.
  cv::Mat mask(240, 320, CV_8UC1, cv::Scalar(255));
  mask.rowRange(0, 120).setTo(0);
  auto masked = disparityToPointClouds(disparity, colour, calib, Eigen::Isometry3f::Identity(), config, mask);
  ASSERT_TRUE(masked.ok());
  EXPECT_EQ(masked->full_base.size(), 320u * 120u);
  EXPECT_FALSE(disparityToPointClouds(disparity, colour, calib, Eigen::Isometry3f::Identity(), config,
                                      cv::Mat(240, 320, CV_16UC1))
                   .ok());
  EXPECT_EQ(cloud.colours[0].r, 30);
  EXPECT_EQ(cloud.colours[0].g, 20);
  EXPECT_EQ(cloud.colours[0].b, 10);
}

// A head 1.0 m above flat ground, pitched 15 deg down: the disparity of every
// pixel whose ray meets the ground is computed analytically, and the cloud
// must put those pixels on z = 0 at the ray's intersection.
TEST(PointCloudTest, GroundPlaneThroughHeadPose) {
  StereoCalibration calib = testCalibration();
  calib.doffs_px = 1.5;
  const Eigen::Isometry3f T_base_camera =
      headPoseFromRpy(Eigen::Vector3f(0.2f, 0.05f, 1.0f), 0.0f, static_cast<float>(15.0 * std::numbers::pi / 180.0), 0.1f);
  cv::Mat disparity(240, 320, CV_32FC1, cv::Scalar(kInvalidDisparity));
  const Eigen::Matrix3f R = T_base_camera.linear();
  const Eigen::Vector3f t = T_base_camera.translation();
  cv::Mat expected(240, 320, CV_32FC3, cv::Scalar::all(0));
  int n_ground = 0;
  for (int v = 0; v < 240; ++v) {
    for (int u = 0; u < 320; ++u) {
      const Eigen::Vector3f ray_cam((u - calib.cx_px) / calib.fx_px, (v - calib.cy_px) / calib.fy_px, 1.0f);
      const Eigen::Vector3f ray_base = R * ray_cam;  // scaled so that depth z_cam = s
      if (ray_base.z() >= -1e-3f) continue;        // at or above the horizon
      const float s = -t.z() / ray_base.z();         // camera depth where the ray meets z = 0
      disparity.at<float>(v, u) = static_cast<float>(calib.fx_px * calib.baseline_m / s - calib.doffs_px);
      const Eigen::Vector3f p = t + s * ray_base;
      expected.at<cv::Vec3f>(v, u) = cv::Vec3f(p.x(), p.y(), p.z());
      ++n_ground;
    }
  }
  ASSERT_GT(n_ground, 1000);
  cv::Mat grey(240, 320, CV_8UC1, cv::Scalar(77));
  PointCloudConfig config;
  config.max_range_m = 6.0;
  config.min_disparity_px = 0.0;
  auto clouds = disparityToPointClouds(disparity, grey, calib, T_base_camera, config);
  ASSERT_TRUE(clouds.ok()) << clouds.error().message;
  ASSERT_EQ(static_cast<int>(clouds->full_base.size()), n_ground);
  for (std::size_t i = 0; i < clouds->full_base.size(); ++i) {
    const auto idx = clouds->full_base.pixel_index[i];
    const cv::Vec3f e = expected.at<cv::Vec3f>(static_cast<int>(idx / 320), static_cast<int>(idx % 320));
    const Eigen::Vector3f& p = clouds->full_base.points_base[i];
    const float tol = 1e-4f * std::max(1.0f, Eigen::Vector3f(e[0], e[1], e[2]).norm());
    ASSERT_NEAR(p.x(), e[0], tol);
    ASSERT_NEAR(p.y(), e[1], tol);
    ASSERT_NEAR(p.z(), 0.0f, tol);
  }
  EXPECT_EQ(clouds->full_base.colours[0].g, 77);
  // Range-limited cloud: exactly the points within 6 m of base_link's origin.
  std::size_t within = 0;
  for (const auto& p : clouds->full_base.points_base) within += p.norm() <= 6.0f;
  EXPECT_EQ(clouds->in_range_base.size(), within);
  EXPECT_LT(within, clouds->full_base.size());
  for (const auto& p : clouds->in_range_base.points_base) EXPECT_LE(p.norm(), 6.0f + 1e-4f);
}

TEST(PointCloudTest, HeadPoseAxes) {
  // Level head: optical z (forward) is base x, optical x (right) is base -y, optical y (down) is base -z.
  const Eigen::Isometry3f T = headPoseFromRpy(Eigen::Vector3f::Zero(), 0.0f, 0.0f, 0.0f);
  EXPECT_TRUE((T.linear() * Eigen::Vector3f::UnitZ()).isApprox(Eigen::Vector3f::UnitX()));
  EXPECT_TRUE((T.linear() * Eigen::Vector3f::UnitX()).isApprox(-Eigen::Vector3f::UnitY()));
  EXPECT_TRUE((T.linear() * Eigen::Vector3f::UnitY()).isApprox(-Eigen::Vector3f::UnitZ()));
  // Pitched down 15 deg: the optical axis points below the horizon.
  const Eigen::Isometry3f down = headPoseFromRpy(Eigen::Vector3f::Zero(), 0.0f, 0.26f, 0.0f);
  EXPECT_LT((down.linear() * Eigen::Vector3f::UnitZ()).z(), -0.2f);
}

TEST(PointCloudTest, RejectsBadInput) {
  const StereoCalibration calib = testCalibration();
  const cv::Mat disparity(10, 10, CV_32FC1, cv::Scalar(5.0));
  const cv::Mat colour(10, 10, CV_8UC3);
  const auto I = Eigen::Isometry3f::Identity();
  EXPECT_FALSE(disparityToPointClouds(cv::Mat(), colour, calib, I).ok());
  EXPECT_FALSE(disparityToPointClouds(cv::Mat(10, 10, CV_16SC1), colour, calib, I).ok());
  EXPECT_FALSE(disparityToPointClouds(disparity, cv::Mat(9, 10, CV_8UC3), calib, I).ok());
  EXPECT_FALSE(disparityToPointClouds(disparity, cv::Mat(10, 10, CV_32FC3), calib, I).ok());
  StereoCalibration bad = calib;
  bad.baseline_m = 0.0;
  auto r = disparityToPointClouds(disparity, colour, bad, I);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("baseline"), std::string::npos);
  PointCloudConfig config;
  config.stride_px = 0;
  r = disparityToPointClouds(disparity, colour, calib, I, config);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("stride_px"), std::string::npos);
  Eigen::Isometry3f nan_pose = I;
  nan_pose.translation().x() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(disparityToPointClouds(disparity, colour, calib, nan_pose).ok());
}

}  // namespace
}  // namespace farsight::stereo
