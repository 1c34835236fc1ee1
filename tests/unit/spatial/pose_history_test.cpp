#include "common/spatial/pose_history.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace farsight::spatial {
namespace {

Eigen::Isometry3d pose(double x, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, 0, 0);
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

TEST(PoseHistoryTest, InterpolatesBetweenSamples) {
  PoseHistory h(10.0, 0.25);
  ASSERT_TRUE(h.add(1.0, pose(0.0, 0.0)));
  ASSERT_TRUE(h.add(1.2, pose(1.0, 0.4)));
  auto T = h.at(1.05);
  ASSERT_TRUE(T.has_value());
  EXPECT_NEAR(T->translation().x(), 0.25, 1e-9);
  EXPECT_NEAR(Eigen::AngleAxisd(T->linear()).angle(), 0.1, 1e-9);
  EXPECT_NEAR(h.at(1.2)->translation().x(), 1.0, 1e-12);  // exactly at a sample
}

TEST(PoseHistoryTest, RefusesStampsItDoesNotCover) {
  PoseHistory h(10.0, 0.25);
  EXPECT_FALSE(h.at(1.0).has_value());  // empty
  h.add(1.0, pose(0.0, 0.0));
  h.add(2.0, pose(1.0, 0.0));            // a 1 s gap: too wide to interpolate across
  EXPECT_FALSE(h.at(0.5).has_value());   // before the first
  EXPECT_FALSE(h.at(1.5).has_value());   // inside the gap
  EXPECT_TRUE(h.at(2.1).has_value());    // just after the newest: held
  EXPECT_FALSE(h.at(2.5).has_value());   // too long after
}

TEST(PoseHistoryTest, IgnoresOutOfOrderAndNonFinitePoses) {
  PoseHistory h(1.0, 0.25);
  EXPECT_TRUE(h.add(5.0, pose(0.0, 0.0)));
  EXPECT_FALSE(h.add(4.0, pose(9.0, 0.0)));
  Eigen::Isometry3d bad = pose(0.0, 0.0);
  bad.translation().x() = std::nan("");
  EXPECT_FALSE(h.add(5.1, bad));
  EXPECT_TRUE(h.add(7.0, pose(1.0, 0.0)));  // drops what is older than keep_s
  EXPECT_FALSE(h.at(5.0).has_value());
}

}  // namespace
}  // namespace farsight::spatial
