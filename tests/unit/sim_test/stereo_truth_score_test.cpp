// StereoTruthScore on hand-made frames whose every figure is known.
#include "tools/farsight/stereo_truth_score.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "services/appearance/core/near_range_labeler.hpp"

namespace farsight::cli {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr double kFb = 30.0;  // f b [px m]: 10 m is 3 px of disparity

struct Frame {
  cv::Mat points = cv::Mat(1, 4, CV_32FC3, cv::Scalar(kNaN, kNaN, kNaN));
  cv::Mat labels = cv::Mat::zeros(1, 4, CV_8U);
  cv::Mat truth = cv::Mat::zeros(1, 4, CV_8U);
  cv::Mat depth = cv::Mat(1, 4, CV_32F, cv::Scalar(kNaN));

  void set(int c, appearance::HeightClass cls, float true_depth_m, float measured_depth_m, std::uint8_t label) {
    truth.at<std::uint8_t>(0, c) = static_cast<std::uint8_t>(cls);
    depth.at<float>(0, c) = true_depth_m;
    points.at<cv::Vec3f>(0, c) = cv::Vec3f(0.0F, 1.0F, measured_depth_m);
    labels.at<std::uint8_t>(0, c) = label;
  }
};

TEST(StereoTruthScore, CountsDensityDisparityErrorAndLabelsPerBand) {
  using appearance::HeightClass;
  StereoTruthScore score({{0.0, 12.0}, {12.0, 20.0}}, kFb);
  Frame f;
  // Ground at 10 m (3 px) measured at 12 m (2.5 px: -0.5 px, 20 % off), labelled traversable.
  f.set(0, HeightClass::kTraversable, 10.0F, 12.0F, 25);
  // Ground at 10 m measured at 7.5 m (4 px: +1 px), labelled an obstacle.
  f.set(1, HeightClass::kTraversable, 10.0F, 7.5F, 200);
  // An obstacle at 5 m (6 px) measured exactly, labelled traversable (missed).
  f.set(2, HeightClass::kObstacle, 5.0F, 5.0F, 25);
  // Ground at 15 m without a point or label: the far band's only pixel.
  f.set(3, HeightClass::kTraversable, 15.0F, kNaN, 0);
  ASSERT_TRUE(score.add(f.points, f.labels, f.truth, f.depth).ok());

  const auto& near = score.bands()[0];
  EXPECT_EQ(near.truth_px, 3);
  EXPECT_EQ(near.pointed_px, 3);
  EXPECT_DOUBLE_EQ(near.density(), 1.0);
  EXPECT_DOUBLE_EQ(near.rangeBad10(), 2.0 / 3.0);
  EXPECT_NEAR(near.medianErrorPx(), 0.0, StereoTruthScore::kBinPx);     // -0.5, 0, +1
  EXPECT_NEAR(near.medianAbsErrorPx(), 0.5, StereoTruthScore::kBinPx);  // 0, 0.5, 1
  EXPECT_DOUBLE_EQ(near.falseObstacle(), 0.5);
  EXPECT_DOUBLE_EQ(near.missedObstacle(), 1.0);

  const auto& far = score.bands()[1];
  EXPECT_EQ(far.truth_px, 1);
  EXPECT_DOUBLE_EQ(far.density(), 0.0);
  EXPECT_TRUE(std::isnan(far.medianErrorPx()));
  EXPECT_DOUBLE_EQ(far.falseObstacle(), -1.0);  // no labels there

  const std::string lines = stereoTruthKeyValues(score.bands());
  EXPECT_NE(lines.find("band=0-12 truth_px=3 density=1.000"), std::string::npos) << lines;
  EXPECT_NE(lines.find("ground_labels=2 false_obstacle=0.5000 obstacle_labels=1 missed_obstacle=1.0000"), std::string::npos)
      << lines;
}

TEST(StereoTruthScore, IgnoresUnlabelledTruthAndScoresPointsWithoutLabels) {
  StereoTruthScore score({{0.0, 20.0}}, kFb);
  Frame f;
  f.set(0, appearance::HeightClass::kNone, 10.0F, 10.0F, 0);         // sky / canopy: not scored
  f.set(1, appearance::HeightClass::kTraversable, 10.0F, 10.0F, 0);  // a point, no label
  ASSERT_TRUE(score.add(f.points, cv::Mat(), f.truth, f.depth).ok());
  EXPECT_EQ(score.bands()[0].truth_px, 1);
  EXPECT_EQ(score.bands()[0].ground_labelled_px, 0);
  EXPECT_NEAR(score.bands()[0].medianAbsErrorPx(), 0.0, StereoTruthScore::kBinPx);
}

TEST(StereoTruthScore, RejectsImagesOfAnotherSizeOrTypeNamingThem) {
  StereoTruthScore score({{0.0, 20.0}}, kFb);
  Frame f;
  const auto wrong_truth = score.add(f.points, f.labels, cv::Mat::zeros(2, 4, CV_8U), f.depth);
  ASSERT_FALSE(wrong_truth.ok());
  EXPECT_NE(wrong_truth.error().message.find("truth classes"), std::string::npos);
  const auto wrong_labels = score.add(f.points, cv::Mat::zeros(1, 4, CV_16U), f.truth, f.depth);
  ASSERT_FALSE(wrong_labels.ok());
  EXPECT_NE(wrong_labels.error().message.find("labels"), std::string::npos);
  const auto wrong_points = score.add(cv::Mat::zeros(1, 4, CV_32F), f.labels, f.truth, f.depth);
  ASSERT_FALSE(wrong_points.ok());
  EXPECT_NE(wrong_points.error().message.find("points"), std::string::npos);
  EXPECT_EQ(score.bands()[0].truth_px, 0);  // nothing half-counted
}

}  // namespace
}  // namespace farsight::cli
