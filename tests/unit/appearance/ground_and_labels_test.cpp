// Ground fit in the camera frame on synthetic points with a known plane, and
// the near-range height rule.

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "services/appearance/core/ground_fit.hpp"
#include "services/appearance/core/near_range_labeler.hpp"
#include "tests/unit/appearance/synthetic_scene.hpp"

namespace farsight::appearance {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

GroundPlaneFitter fitter() { return *GroundPlaneFitter::create(GroundFitConfig{}); }

// Points of a camera `height` above flat ground, pitched down by `pitch_deg`:
// ground everywhere below the horizon with 1 cm noise, a 1 m box at 6 m and
// 20 % uniform outliers.
cv::Mat pitchedScene(double height, double pitch_deg, CameraGroundPlane& truth, std::uint32_t seed) {
  const PinholeCamera cam = test::smallCamera();
  // The ground's up normal in the optical frame of a camera pitched down: rotate -y about x.
  const Eigen::Vector3d n = Eigen::AngleAxisd(pitch_deg * kDeg, Eigen::Vector3d::UnitX()) * -Eigen::Vector3d::UnitY();
  truth.normal = n;
  truth.offset_m = height;
  truth.valid = true;
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  cv::Mat pts(cam.height, cam.width, CV_32FC3, cv::Scalar::all(std::numeric_limits<float>::quiet_NaN()));
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      const Eigen::Vector3d ray((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);
      Eigen::Vector3d p;
      if (unit(rng) < 0.2) {
        p = ray * (1.0 + 15.0 * unit(rng));  // outlier anywhere along the ray
      } else {
        const double down = n.dot(ray);
        if (down >= -1e-3) continue;
        p = ray * (-height / down);
        if (u > 70 && u < 90 && p.z() > 6.0) p = ray * (6.0 / ray.z());  // the box face at z = 6
        p += n * noise(rng);
      }
      if (p.z() > 18.0) continue;
      pts.at<cv::Vec3f>(v, u) = cv::Vec3f(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
    }
  }
  return pts;
}

TEST(GroundFit, RecoversPitchedPlaneWithin1DegAnd2Cm) {
  for (double pitch : {0.0, 8.0, 15.0}) {
    CameraGroundPlane truth;
    const cv::Mat pts = pitchedScene(1.4, pitch, truth, 7);
    const GroundFit fit = fitter().fit(pts);
    ASSERT_TRUE(fit.plane.valid) << "pitch " << pitch;
    EXPECT_LT(std::acos(std::min(1.0, fit.plane.normal.dot(truth.normal))) / kDeg, 1.0) << "pitch " << pitch;
    EXPECT_NEAR(fit.plane.offset_m, truth.offset_m, 0.02) << "pitch " << pitch;
  }
}

TEST(GroundFit, SameSeedSamePlane) {
  CameraGroundPlane truth;
  const cv::Mat pts = pitchedScene(1.0, 5.0, truth, 3);
  const GroundFit a = fitter().fit(pts);
  const GroundFit b = fitter().fit(pts);
  EXPECT_EQ(a.plane.normal, b.plane.normal);
  EXPECT_EQ(a.plane.offset_m, b.plane.offset_m);
}

TEST(GroundFit, NoPointsOrOnlyAWallGiveNoPlane) {
  const PinholeCamera cam = test::smallCamera();
  cv::Mat none(cam.height, cam.width, CV_32FC3, cv::Scalar::all(std::numeric_limits<float>::quiet_NaN()));
  EXPECT_FALSE(fitter().fit(none).plane.valid);
  EXPECT_FALSE(fitter().fit(cv::Mat()).plane.valid);
  cv::Mat wall(cam.height, cam.width, CV_32FC3);  // a vertical wall 5 m ahead: tilt 90 deg
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      wall.at<cv::Vec3f>(v, u) = cv::Vec3f(static_cast<float>((u - cam.cx) / cam.fx * 5.0),
                                           static_cast<float>((v - cam.cy) / cam.fy * 5.0), 5.0f);
    }
  }
  EXPECT_FALSE(fitter().fit(wall).plane.valid);
}

TEST(Configs, InvalidValuesAreNamed) {
  GroundFitConfig fit;
  fit.max_tilt_deg = 95.0;
  auto f = GroundPlaneFitter::create(fit);
  ASSERT_FALSE(f.ok());
  EXPECT_NE(f.error().message.find("max_tilt_deg"), std::string::npos);
  NearRangeLabelerConfig label;
  label.near_range_m = -1.0;
  auto l = NearRangeLabeler::create(label);
  ASSERT_FALSE(l.ok());
  EXPECT_NE(l.error().message.find("near_range_m"), std::string::npos);
}

TEST(HeightRule, ObstacleAboveGroundWithinToleranceElseNone) {
  const HeightRule rule;
  EXPECT_EQ(rule.classify(0.31), HeightClass::kObstacle);
  EXPECT_EQ(rule.classify(0.3), HeightClass::kNone);
  EXPECT_EQ(rule.classify(0.1), HeightClass::kTraversable);
  EXPECT_EQ(rule.classify(-0.1), HeightClass::kTraversable);
  EXPECT_EQ(rule.classify(-0.2), HeightClass::kNone);
  EXPECT_EQ(rule.classify(std::nan("")), HeightClass::kNone);
}

TEST(NearRangeLabeler, LabelsByHeightInsideTheNearRangeOnly) {
  AppearanceFrame f;
  f.camera = test::smallCamera();
  f.image_bgr = cv::Mat(f.camera.height, f.camera.width, CV_8UC3, cv::Scalar::all(0));
  f.ground = test::levelGround(1.0);  // height = 1 - y
  f.points_camera = cv::Mat(f.camera.height, f.camera.width, CV_32FC3, cv::Scalar::all(std::nanf("")));
  f.points_camera.at<cv::Vec3f>(0, 0) = cv::Vec3f(0, 1.0f, 5);    // on the ground
  f.points_camera.at<cv::Vec3f>(0, 1) = cv::Vec3f(0, 0.5f, 5);    // 0.5 m up
  f.points_camera.at<cv::Vec3f>(0, 2) = cv::Vec3f(0, 0.8f, 5);    // 0.2 m: ambiguous
  f.points_camera.at<cv::Vec3f>(0, 3) = cv::Vec3f(0, 0.0f, 15);   // high but beyond the near range
  NearRangeLabelerConfig config;
  config.near_range_m = 12.0;
  const NearRangeLabeler labeler = *NearRangeLabeler::create(config);
  EXPECT_EQ(labeler.apply(f), 2);
  EXPECT_EQ(f.label_cost.at<std::uint8_t>(0, 0), grid::kCostLow);
  EXPECT_EQ(f.label_cost.at<std::uint8_t>(0, 1), grid::kCostLethal);
  EXPECT_EQ(f.label_cost.at<std::uint8_t>(0, 2), 0);
  EXPECT_EQ(f.label_cost.at<std::uint8_t>(0, 3), 0);
  f.ground.valid = false;
  EXPECT_EQ(labeler.apply(f), 0);  // no plane: no labels, no crash
  EXPECT_EQ(f.label_cost.size(), f.image_bgr.size());
}

}  // namespace
}  // namespace farsight::appearance
