// H eq. 5-8 confidence: closed-form values on and off the centre line.

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "services/geometry/core/confidence.hpp"

namespace farsight::geometry {
namespace {

// Optical frame (x right, y down, z forward) looking horizontally along odom heading yaw_rad.
Eigen::Isometry3f cameraLooking(float yaw_rad, const Eigen::Vector3f& origin) {
  Eigen::Matrix3f optical_to_body;
  optical_to_body << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  Eigen::Isometry3f T = Eigen::Isometry3f::Identity();
  T.linear() = Eigen::AngleAxisf(yaw_rad, Eigen::Vector3f::UnitZ()).toRotationMatrix() * optical_to_body;
  T.translation() = origin;
  return T;
}

TEST(StereoConfidence, RangeTermOfEquation6) {
  const ConfidenceConfig c;
  EXPECT_DOUBLE_EQ(stereoConfidence(0.0, 2.0, 2.0, c), 1.0);
  EXPECT_NEAR(stereoConfidence(0.0, 1.0, 1.0, c), 1.0 / 4.0, 1e-12);   // (3 - 1)^2
  EXPECT_NEAR(stereoConfidence(0.0, 0.5, 0.5, c), 1.0 / 6.25, 1e-12);  // (3 - 0.5)^2
  EXPECT_NEAR(stereoConfidence(0.0, 3.0, 3.0, c), 1.0 / 4.0, 1e-12);   // (3 - 1)^2
  EXPECT_NEAR(stereoConfidence(0.0, 6.0, 6.0, c), 1.0 / 25.0, 1e-12);  // (6 - 1)^2
}

TEST(StereoConfidence, LateralTermOfEquations7And8) {
  ConfidenceConfig c;
  c.fov_deg = 60.0;
  c.fov_start_m = 0.5;
  const double width = 2.0 * (2.0 - 0.5) * std::tan(30.0 * std::numbers::pi / 180.0);  // eq. 8 at r = 2
  EXPECT_NEAR(stereoConfidence(0.5 * width, 2.0, 2.0, c), std::exp(-0.25), 1e-12);     // at the field's edge
  EXPECT_NEAR(stereoConfidence(-width, 2.0, 2.0, c), std::exp(-1.0), 1e-12);
  EXPECT_EQ(stereoConfidence(0.0, 0.5, 0.5, c), 0.0);  // the field starts at p
  EXPECT_EQ(stereoConfidence(0.0, 0.2, 0.2, c), 0.0);
  EXPECT_EQ(stereoConfidence(NAN, 2.0, 2.0, c), 0.0);
}

TEST(CellConfidence, MeasuredFromTheProjectedOpticalAxis) {
  const ConfidenceConfig c;
  const auto along_x = cameraLooking(0.0f, {0.0f, 0.0f, 1.0f});
  EXPECT_NEAR(cellConfidence({2.0, 0.0}, along_x, c), 1.0, 1e-6);
  EXPECT_NEAR(cellConfidence({4.0, 0.0}, along_x, c), 1.0 / 9.0, 1e-6);
  EXPECT_EQ(cellConfidence({-2.0, 0.0}, along_x, c), 0.0);  // behind the camera
  const auto along_y = cameraLooking(static_cast<float>(std::numbers::pi / 2), {1.0f, 1.0f, 1.0f});
  EXPECT_NEAR(cellConfidence({1.0, 3.0}, along_y, c), 1.0, 1e-6);
  // 1 m to the side at 2 m forward: exp(-1 / F(2)^2), F(2) = 4 tan(31.5 deg).
  const double width = 4.0 * std::tan(31.5 * std::numbers::pi / 180.0);
  const double range = std::sqrt(5.0);
  EXPECT_NEAR(cellConfidence({0.0, 3.0}, along_y, c),
              std::exp(-1.0 / (width * width)) / std::pow(1.0 + range - 2.0, 2), 1e-6);
  // A camera tilted 15 deg down sees the same centre line.
  Eigen::Isometry3f tilted = along_x;
  tilted.linear() = Eigen::AngleAxisf(0.26f, Eigen::Vector3f::UnitY()).toRotationMatrix() * along_x.linear();
  EXPECT_NEAR(cellConfidence({2.0, 0.0}, tilted, c), 1.0, 1e-6);
}

}  // namespace
}  // namespace farsight::geometry
