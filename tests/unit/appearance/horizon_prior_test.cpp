// The horizon prior on a level camera 1.3 m above flat ground (fx = fy =
// 100 px, cy = 10.5): rows above 10.5 look up, rows below look down; a
// margin above the horizon; then a camera rolled by 10 degrees, whose
// horizon is a sloping line.

#include <cmath>

#include <gtest/gtest.h>

#include "services/appearance/core/horizon_prior.hpp"

namespace farsight::appearance {
namespace {

const HorizonPriorConfig kAtTheHorizon{true, 0.0};  // every rising ray

AppearanceFrame levelFrame() {
  AppearanceFrame f;
  f.image_bgr = cv::Mat(21, 8, CV_8UC3, cv::Scalar::all(90));
  f.camera = PinholeCamera{100.0, 100.0, 3.5, 10.5, 8, 21};
  f.ground.normal = -Eigen::Vector3d::UnitY();
  f.ground.offset_m = 1.3;
  f.ground.valid = true;
  return f;
}

TEST(HorizonPrior, MarksEveryRisingRayAndNoFallingOne) {
  const AppearanceFrame f = levelFrame();
  cv::Mat cost(f.image_bgr.size(), CV_8UC1, cv::Scalar(40));
  EXPECT_EQ(markAboveHorizon(f, cost, kAtTheHorizon), 11 * 8);  // rows 0-10 rise
  for (int r = 0; r < cost.rows; ++r) {
    EXPECT_EQ(cost.at<std::uint8_t>(r, 0), r <= 10 ? kAboveHorizonCost : 40) << "row " << r;
  }
  // A pixel with a point keeps no exception: it too sees something higher than the camera.
  AppearanceFrame ranged = levelFrame();
  ranged.points_camera = cv::Mat(f.image_bgr.size(), CV_32FC3, cv::Scalar(0.0f, -1.0f, 20.0f));
  cv::Mat cost2(f.image_bgr.size(), CV_8UC1, cv::Scalar(40));
  EXPECT_EQ(markAboveHorizon(ranged, cost2, kAtTheHorizon), 11 * 8);
}

TEST(HorizonPrior, AMarginSparesTheRaysJustAboveTheHorizon) {
  // Row r rises by atan((10.5 - r) / 100): row 9 by 0.86 deg, row 8 by 1.43 deg (column 3.5; the
  // columns either side rise a little less for the longer ray, still above 1 deg from row 8 up).
  const AppearanceFrame f = levelFrame();
  cv::Mat cost(f.image_bgr.size(), CV_8UC1, cv::Scalar(40));
  EXPECT_EQ(markAboveHorizon(f, cost, HorizonPriorConfig{true, 1.0}), 9 * 8);  // rows 0-8
  EXPECT_EQ(cost.at<std::uint8_t>(8, 0), kAboveHorizonCost);
  EXPECT_EQ(cost.at<std::uint8_t>(9, 0), 40);
  // The default is that one degree.
  EXPECT_EQ(HorizonPriorConfig{}.min_elevation_deg, 1.0);
  cv::Mat off(f.image_bgr.size(), CV_8UC1, cv::Scalar(40));
  EXPECT_EQ(markAboveHorizon(f, off, HorizonPriorConfig{false, 0.0}), 0);
}

TEST(HorizonPrior, BadConfigIsNamed) {
  auto bad = HorizonPriorConfig{true, -1.0}.validate();
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("min_elevation_deg"), std::string::npos);
  auto reader = config::ConfigReader::fromString("{enabled: false, min_elevation_deg: 120}");
  ASSERT_TRUE(reader.ok());
  HorizonPriorConfig c;
  c.read(*reader);
  EXPECT_FALSE(c.enabled);
  EXPECT_FALSE(reader->finish().ok());  // 120 deg is out of range
}

TEST(HorizonPrior, FollowsARolledHorizon) {
  AppearanceFrame f = levelFrame();
  const double roll = 10.0 * M_PI / 180.0;
  f.ground.normal = Eigen::Vector3d(std::sin(roll), -std::cos(roll), 0.0);
  cv::Mat cost(f.image_bgr.size(), CV_8UC1, cv::Scalar(40));
  markAboveHorizon(f, cost, kAtTheHorizon);
  for (int r = 0; r < cost.rows; ++r) {
    for (int c = 0; c < cost.cols; ++c) {
      const Eigen::Vector3d ray((c - 3.5) / 100.0, (r - 10.5) / 100.0, 1.0);
      EXPECT_EQ(cost.at<std::uint8_t>(r, c) == kAboveHorizonCost, f.ground.normal.dot(ray) > 0.0) << r << "," << c;
    }
  }
  // Rolled so, the horizon's row is 10.5 + tan(roll) (c - 3.5): lower in the image to the right.
  EXPECT_GT(cv::countNonZero(cost.col(7) == kAboveHorizonCost), cv::countNonZero(cost.col(0) == kAboveHorizonCost));
}

TEST(HorizonPrior, LeavesAFrameWithoutPlaneOrOfAnotherSizeAlone) {
  AppearanceFrame no_plane = levelFrame();
  no_plane.ground.valid = false;
  cv::Mat cost(no_plane.image_bgr.size(), CV_8UC1, cv::Scalar(40));
  EXPECT_EQ(markAboveHorizon(no_plane, cost), 0);
  EXPECT_EQ(cv::countNonZero(cost != 40), 0);
  cv::Mat small(3, 3, CV_8UC1, cv::Scalar(40));
  EXPECT_EQ(markAboveHorizon(levelFrame(), small), 0);
  cv::Mat wide(levelFrame().image_bgr.size(), CV_16UC1, cv::Scalar(40));
  EXPECT_EQ(markAboveHorizon(levelFrame(), wide), 0);
}

TEST(HorizonPrior, IsAddedToAPredictionOfSomethingAndNotToOneOfNothing) {
  const AppearanceFrame f = levelFrame();
  const cv::Mat learned(f.image_bgr.size(), CV_8UC1, cv::Scalar(30));
  const cv::Mat with = withHorizonPrior(f, learned, kAtTheHorizon);
  EXPECT_EQ(with.at<std::uint8_t>(0, 0), kAboveHorizonCost);
  EXPECT_EQ(with.at<std::uint8_t>(20, 0), 30);
  EXPECT_EQ(learned.at<std::uint8_t>(0, 0), 30);  // a copy: the learner's own costs stay (placement takes them)
  // Not learned yet: still no prediction anywhere, above the horizon too.
  const cv::Mat nothing(f.image_bgr.size(), CV_8UC1, cv::Scalar(kNoPrediction));
  EXPECT_EQ(cv::countNonZero(withHorizonPrior(f, nothing, kAtTheHorizon)), 0);
  EXPECT_EQ(cv::countNonZero(withHorizonPrior(f, learned, HorizonPriorConfig{false, 0.0}) != learned), 0);
}

}  // namespace
}  // namespace farsight::appearance
