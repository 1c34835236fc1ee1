// Balanced error and coverage per band, by counting.

#include <cmath>
#include <sstream>

#include <gtest/gtest.h>

#include "services/appearance/core/evaluation.hpp"
#include "services/appearance/core/near_range_labeler.hpp"

namespace farsight::appearance {
namespace {

constexpr auto kT = static_cast<std::uint8_t>(HeightClass::kTraversable);
constexpr auto kO = static_cast<std::uint8_t>(HeightClass::kObstacle);

// One row: 10 traversable pixels (2 predicted obstacle, 1 unpredicted) and
// 30 obstacle pixels (3 predicted traversable), all at depth `depth`.
void fillRow(cv::Mat& truth, cv::Mat& depth, cv::Mat& pred, int row, float d) {
  for (int c = 0; c < 40; ++c) {
    depth.at<float>(row, c) = d;
    if (c < 10) {
      truth.at<std::uint8_t>(row, c) = kT;
      pred.at<std::uint8_t>(row, c) = c < 2 ? 200 : (c == 2 ? 0 : 25);
    } else {
      truth.at<std::uint8_t>(row, c) = kO;
      pred.at<std::uint8_t>(row, c) = c < 13 ? 100 : 128;
    }
  }
}

TEST(BandedScore, BalancedErrorIsTheMeanOfTheClassErrorRates) {
  cv::Mat truth(2, 40, CV_8UC1, cv::Scalar(0)), depth(2, 40, CV_32FC1), pred(2, 40, CV_8UC1);
  fillRow(truth, depth, pred, 0, 25.0f);
  fillRow(truth, depth, pred, 1, 50.0f);
  BandedScore score({{20, 30}, {30, 45}, {45, 70}});
  ASSERT_TRUE(score.add(truth, depth, pred).ok());
  const BandStats& near = score.bands()[0];
  EXPECT_EQ(near.traversable, 10);
  EXPECT_EQ(near.obstacle, 30);
  EXPECT_NEAR(near.traversableError(), 2.0 / 9.0, 1e-12);  // the unpredicted pixel is not an error
  EXPECT_NEAR(near.obstacleError(), 3.0 / 30.0, 1e-12);
  EXPECT_NEAR(near.balancedError(), 0.5 * (2.0 / 9.0 + 0.1), 1e-12);
  EXPECT_NEAR(near.coverage(), 39.0 / 40.0, 1e-12);
  EXPECT_EQ(score.bands()[1].traversable + score.bands()[1].obstacle, 0);
  EXPECT_TRUE(std::isnan(score.bands()[1].balancedError()));
  EXPECT_EQ(score.bands()[2].obstacle, 30);
  const BandStats all = score.combined(20, 70);
  EXPECT_EQ(all.obstacle, 60);
  EXPECT_NEAR(all.balancedError(), near.balancedError(), 1e-12);
}

TEST(BandedScore, OneClassEverywhereScoresFiftyPercent) {
  cv::Mat truth(1, 40, CV_8UC1), depth(1, 40, CV_32FC1, cv::Scalar(25.0f)), pred(1, 40, CV_8UC1, cv::Scalar(255));
  for (int c = 0; c < 40; ++c) truth.at<std::uint8_t>(0, c) = c < 4 ? kT : kO;  // 90 % obstacles
  BandedScore score({{20, 30}});
  ASSERT_TRUE(score.add(truth, depth, pred).ok());
  EXPECT_DOUBLE_EQ(score.bands()[0].balancedError(), 0.5);
  EXPECT_DOUBLE_EQ(score.bands()[0].coverage(), 1.0);
}

TEST(BandedScore, MismatchedInputsAreErrors) {
  BandedScore score({{0, 10}});
  EXPECT_FALSE(score.add(cv::Mat(2, 2, CV_8UC1), cv::Mat(2, 3, CV_32FC1), cv::Mat(2, 2, CV_8UC1)).ok());
  EXPECT_FALSE(score.add(cv::Mat(2, 2, CV_8UC1), cv::Mat(2, 2, CV_32FC1), cv::Mat(2, 2, CV_16UC1)).ok());
}

// The appearance service's far-field gate: a frame's predictions scored
// against its own near-range label costs (0 = unlabelled, >= 128 obstacle).
TEST(NearRangeAgreement, CountsEachClassOfLabelledPixels) {
  // 300 free labels (cost 30): 90 predicted high, 10 unpredicted; 50
  // obstacle labels (cost 255): 5 predicted low; one unlabelled pixel
  // predicted high counts nowhere.
  cv::Mat labels(1, 351, CV_8UC1, cv::Scalar(0)), pred(1, 351, CV_8UC1, cv::Scalar(200));
  for (int c = 0; c < 300; ++c) {
    labels.at<std::uint8_t>(0, c) = 30;
    pred.at<std::uint8_t>(0, c) = c < 90 ? 200 : (c < 100 ? 0 : 40);
  }
  for (int c = 300; c < 350; ++c) {
    labels.at<std::uint8_t>(0, c) = 255;
    pred.at<std::uint8_t>(0, c) = c < 305 ? 60 : 250;
  }
  auto near = scoreAgainstLabels(labels, pred);
  ASSERT_TRUE(near.ok()) << near.error().message;
  EXPECT_EQ(near->traversable, 300);
  EXPECT_EQ(near->traversable_predicted, 290);
  EXPECT_EQ(near->traversable_wrong, 90);
  EXPECT_EQ(near->obstacle, 50);
  EXPECT_EQ(near->obstacle_wrong, 5);
  EXPECT_EQ(near->obstacle_predicted, 50);
  EXPECT_NEAR(near->traversableError(), 90.0 / 290.0, 1e-12);
  EXPECT_NEAR(near->obstacleError(), 5.0 / 50.0, 1e-12);
}

TEST(NearRangeAgreement, AnUntrainedLearnerThatCallsEverythingHighIsFarOff) {
  cv::Mat labels(4, 100, CV_8UC1, cv::Scalar(25)), pred(4, 100, CV_8UC1, cv::Scalar(180));
  auto near = scoreAgainstLabels(labels, pred);
  ASSERT_TRUE(near.ok());
  EXPECT_DOUBLE_EQ(near->traversableError(), 1.0);
  EXPECT_FALSE(scoreAgainstLabels(labels, cv::Mat(4, 99, CV_8UC1)).ok());
  EXPECT_FALSE(scoreAgainstLabels(cv::Mat(4, 100, CV_16UC1), pred).ok());
}

TEST(Bands, ParseAndPrint) {
  auto bands = parseBands("20-30,30-45,45-70");
  ASSERT_TRUE(bands.ok());
  ASSERT_EQ(bands->size(), 3u);
  EXPECT_EQ((*bands)[1].name(), "30-45");
  EXPECT_FALSE(parseBands("20-10").ok());
  EXPECT_FALSE(parseBands("abc").ok());
  EXPECT_FALSE(parseBands("").ok());
  BandStats s{{12, 25}};
  s.traversable = s.traversable_predicted = 10;
  s.obstacle = s.obstacle_predicted = 10;
  s.traversable_wrong = 1;
  std::ostringstream out;
  printBandStats(out, "learner=x", s);
  EXPECT_EQ(out.str(),
            "learner=x band=12-25 balanced_error=0.0500 coverage=1.0000 traversable_error=0.1000 "
            "obstacle_error=0.0000 labelled=20 obstacle_share=0.5000\n");
}

}  // namespace
}  // namespace farsight::appearance
