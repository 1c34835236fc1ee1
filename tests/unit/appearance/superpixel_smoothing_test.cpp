// Superpixel smoothing on a 120x90 image of two colours, left half red and
// right half green (a straight edge at column 60): noisy costs become one cost
// per superpixel, which never crosses the edge; what is not predicted stays
// so; bad input comes back unchanged; and the factory wraps a learner whose
// section asks for it.

#include <cstdint>
#include <random>

#include <gtest/gtest.h>

#include "common/config/config_reader.hpp"
#include "services/appearance/core/combined_learner.hpp"
#include "services/appearance/core/learner_factory.hpp"
#include "services/appearance/core/superpixel_smoothing.hpp"

namespace farsight::appearance {
namespace {

constexpr int kWidth = 120, kHeight = 90, kEdge = 60;

SuperpixelSmoothingConfig enabled() {
  SuperpixelSmoothingConfig c;
  c.enabled = true;
  c.size_fraction = 0.1;  // 12 px regions
  return c;
}

cv::Mat twoColourImage() {
  cv::Mat image(kHeight, kWidth, CV_8UC3, cv::Scalar(40, 160, 60));                      // green (BGR)
  image(cv::Rect(0, 0, kEdge, kHeight)).setTo(cv::Scalar(50, 40, 200));                 // red left half
  return image;
}

// Left half about 200, right half about 40, each pixel +-35 (seeded).
cv::Mat noisyCosts() {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> noise(-35, 35);
  cv::Mat cost(kHeight, kWidth, CV_8UC1);
  for (int r = 0; r < kHeight; ++r) {
    for (int c = 0; c < kWidth; ++c) cost.at<std::uint8_t>(r, c) = static_cast<std::uint8_t>((c < kEdge ? 200 : 40) + noise(rng));
  }
  return cost;
}

TEST(SuperpixelSmoothing, AveragesTheNoiseAwayWithoutCrossingTheColourEdge) {
  const cv::Mat smoothed = smoothOverSuperpixels(twoColourImage(), noisyCosts(), enabled());
  ASSERT_EQ(smoothed.type(), CV_8UC1);
  ASSERT_EQ(smoothed.size(), cv::Size(kWidth, kHeight));
  for (int r = 0; r < kHeight; ++r) {
    for (int c = 0; c < kWidth; ++c) {
      const int k = smoothed.at<std::uint8_t>(r, c);
      // A region's mean of +-35 noise over >= 50 pixels stays within 15 of the half's cost.
      if (c < kEdge) {
        EXPECT_NEAR(k, 200, 15) << "(" << r << ", " << c << ")";
      } else {
        EXPECT_NEAR(k, 40, 15) << "(" << r << ", " << c << ")";
      }
    }
  }
  cv::Scalar mean_left, sd_left;
  cv::meanStdDev(smoothed(cv::Rect(0, 0, kEdge, kHeight)), mean_left, sd_left);
  EXPECT_LT(sd_left[0], 8.0);  // the input's is 20
}

TEST(SuperpixelSmoothing, PixelsOfARegionWithoutPredictionsStayUnpredicted) {
  cv::Mat cost(kHeight, kWidth, CV_8UC1, cv::Scalar(kNoPrediction));
  cost(cv::Rect(0, 0, kEdge, kHeight)).setTo(180);
  cost.at<std::uint8_t>(45, 30) = kNoPrediction;  // a hole in a predicted region takes the region's mean
  const cv::Mat smoothed = smoothOverSuperpixels(twoColourImage(), cost, enabled());
  EXPECT_EQ(smoothed.at<std::uint8_t>(45, 30), 180);
  EXPECT_EQ(cv::countNonZero(smoothed(cv::Rect(kEdge, 0, kWidth - kEdge, kHeight))), 0);
  EXPECT_EQ(cv::countNonZero(smoothed(cv::Rect(0, 0, kEdge, kHeight)) != 180), 0);

  const cv::Mat nothing(kHeight, kWidth, CV_8UC1, cv::Scalar(kNoPrediction));
  EXPECT_EQ(cv::countNonZero(smoothOverSuperpixels(twoColourImage(), nothing, enabled())), 0);
}

TEST(SuperpixelSmoothing, IsDeterministic) {
  const cv::Mat a = smoothOverSuperpixels(twoColourImage(), noisyCosts(), enabled());
  const cv::Mat b = smoothOverSuperpixels(twoColourImage(), noisyCosts(), enabled());
  EXPECT_EQ(cv::countNonZero(a != b), 0);
}

TEST(SuperpixelSmoothing, CostsOfAnotherSizeOrTypeOrAnEmptyImageComeBackUnchanged) {
  const cv::Mat costs = noisyCosts();
  const cv::Mat small = costs(cv::Rect(0, 0, 50, 50)).clone();
  EXPECT_EQ(cv::countNonZero(smoothOverSuperpixels(twoColourImage(), small, enabled()) != small), 0);
  cv::Mat as_float;
  costs.convertTo(as_float, CV_32F);
  EXPECT_EQ(smoothOverSuperpixels(twoColourImage(), as_float, enabled()).type(), CV_32F);
  EXPECT_EQ(cv::countNonZero(smoothOverSuperpixels(cv::Mat(), costs, enabled()) != costs), 0);
  cv::Mat grey;
  cv::extractChannel(twoColourImage(), grey, 0);
  EXPECT_EQ(cv::countNonZero(smoothOverSuperpixels(grey, costs, enabled()) != costs), 0);
  // One row or one column (where OpenCV's SLIC would crash); one pixel.
  for (const cv::Size size : {cv::Size(kWidth, 1), cv::Size(1, kHeight), cv::Size(1, 1)}) {
    const cv::Mat line_image = twoColourImage()(cv::Rect(cv::Point(0, 0), size)).clone();
    const cv::Mat line_cost = costs(cv::Rect(cv::Point(0, 0), size)).clone();
    EXPECT_EQ(cv::countNonZero(smoothOverSuperpixels(line_image, line_cost, enabled()) != line_cost), 0) << size;
  }
}

// Predicts the noisy costs; counts what it is asked.
class NoisyLearner final : public AppearanceLearner {
 public:
  std::string_view name() const override { return "noisy"; }
  void learn(const AppearanceFrame&) override { ++learned; }
  cv::Mat predict(const AppearanceFrame&) override { return noisyCosts(); }
  void reset() override { ++resets; }
  int learned = 0, resets = 0;
};

TEST(SuperpixelSmoothing, TheWrappedLearnersPredictionsAreSmoothedOverTheFramesImage) {
  auto inner = std::make_unique<NoisyLearner>();
  const NoisyLearner* seen = inner.get();
  SuperpixelSmoothedLearner learner(std::move(inner), enabled());
  AppearanceFrame frame;
  frame.image_bgr = twoColourImage();
  learner.learn(frame);
  learner.reset();
  EXPECT_EQ(seen->learned, 1);
  EXPECT_EQ(seen->resets, 1);
  EXPECT_EQ(learner.name(), "noisy");
  const cv::Mat expected = smoothOverSuperpixels(frame.image_bgr, noisyCosts(), enabled());
  EXPECT_EQ(cv::countNonZero(learner.predict(frame) != expected), 0);
}

TEST(SuperpixelSmoothing, ConfigNamesItsBadField) {
  SuperpixelSmoothingConfig c;
  c.size_fraction = 0.0;
  ASSERT_FALSE(c.validate());
  EXPECT_NE(c.validate().error().message.find("size_fraction"), std::string::npos);
  c = {};
  c.ruler = -1.0;
  EXPECT_NE(c.validate().error().message.find("ruler"), std::string::npos);
  c = {};
  c.iterations = 0;
  EXPECT_NE(c.validate().error().message.find("iterations"), std::string::npos);
  EXPECT_EQ(SuperpixelSmoothingConfig{}.regionSizePx(320), 10);
  EXPECT_EQ(SuperpixelSmoothingConfig{}.regionSizePx(40), 4);  // never below 4 px
}

TEST(SuperpixelSmoothing, TheFactoryWrapsALearnerWhoseSectionAsksForIt) {
  auto plain = makeAppearanceLearner("j-kmeans");
  ASSERT_TRUE(plain) << plain.error().message;
  EXPECT_EQ(dynamic_cast<SuperpixelSmoothedLearner*>(plain->get()), nullptr);  // off by default

  auto on_yaml = config::ConfigReader::fromString("superpixels: {enabled: true, size_fraction: 0.05}");
  ASSERT_TRUE(on_yaml);
  auto on = makeAppearanceLearner("j-kmeans", *on_yaml);
  ASSERT_TRUE(on) << on.error().message;
  EXPECT_NE(dynamic_cast<SuperpixelSmoothedLearner*>(on->get()), nullptr);
  EXPECT_EQ((*on)->name(), "j-kmeans");
  EXPECT_EQ(&unsmoothed(**on), &dynamic_cast<SuperpixelSmoothedLearner&>(**on).wrapped());
  EXPECT_EQ(&unsmoothed(**plain), plain->get());
  EXPECT_TRUE(on_yaml->finish());

  // A combination's section smooths the combined costs; a member's, that member's.
  auto pair_yaml = config::ConfigReader::fromString("superpixels: {enabled: true}\nj-mog: {superpixels: {enabled: true}}");
  ASSERT_TRUE(pair_yaml);
  auto pair = makeAppearanceLearner("j-kmeans+j-mog", *pair_yaml);
  ASSERT_TRUE(pair) << pair.error().message;
  const auto* combined = dynamic_cast<const CombinedLearner*>(&unsmoothed(**pair));
  ASSERT_NE(combined, nullptr);
  EXPECT_NE(dynamic_cast<const SuperpixelSmoothedLearner*>(pair->get()), nullptr);
  EXPECT_EQ(dynamic_cast<const SuperpixelSmoothedLearner*>(combined->members()[0].get()), nullptr);
  EXPECT_NE(dynamic_cast<const SuperpixelSmoothedLearner*>(combined->members()[1].get()), nullptr);
  EXPECT_TRUE(pair_yaml->finish());

  auto bad_yaml = config::ConfigReader::fromString("superpixels: {size_fraction: 2}");
  ASSERT_TRUE(bad_yaml);
  auto bad = makeAppearanceLearner("j-kmeans", *bad_yaml);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("superpixels.size_fraction"), std::string::npos) << bad.error().message;
}

}  // namespace
}  // namespace farsight::appearance
