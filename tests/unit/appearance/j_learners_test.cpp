// The J learners on a two-colour scene: the near rows' labels must carry to
// the unlabelled far rows; bad frames degrade to "no prediction"; the
// factory names what is wrong.

#include <cmath>

#include <gtest/gtest.h>

#include "services/appearance/core/chromaticity.hpp"
#include "services/appearance/core/learner_factory.hpp"
#include "services/appearance/core/near_range_labeler.hpp"
#include "tests/unit/appearance/synthetic_scene.hpp"

namespace farsight::appearance {
namespace {

constexpr int kObstacleCols = 56;  // 35 % of 160 columns: J's 65 % traversable share
constexpr int kLabelledRows = 40;

// Share of the unlabelled rows whose predicted class matches the colour, and
// the share with a prediction at all.
struct FarScore {
  double correct = 0.0;
  double predicted = 0.0;
};
FarScore scoreFarRows(const cv::Mat& cost) {
  int correct = 0, predicted = 0, total = 0;
  for (int r = 0; r < cost.rows - kLabelledRows; ++r) {
    for (int c = 0; c < cost.cols; ++c) {
      ++total;
      const std::uint8_t k = cost.at<std::uint8_t>(r, c);
      if (k == kNoPrediction) continue;
      ++predicted;
      if ((k >= kTraversableBelow) == (c < kObstacleCols)) ++correct;
    }
  }
  return {predicted > 0 ? static_cast<double>(correct) / predicted : 0.0, static_cast<double>(predicted) / total};
}

std::unique_ptr<AppearanceLearner> make(const std::string& name) {
  auto learner = makeAppearanceLearner(name);
  EXPECT_TRUE(learner.ok()) << (learner.ok() ? "" : learner.error().message);
  return std::move(*learner);
}

class JLearner : public ::testing::TestWithParam<std::string> {};

TEST_P(JLearner, LearnsATwoColourSceneFromTheNearRows) {
  auto learner = make(GetParam());
  const AppearanceFrame f = test::twoColourFrame(kObstacleCols, kLabelledRows, 11);
  EXPECT_EQ(cv::countNonZero(learner->predict(f)), 0);  // nothing learned yet
  learner->learn(f);
  // K-means thresholds at a fixed traversable share (65 %), which the random
  // sample of labels meets only to about a per cent: allow 3 % error.
  const FarScore s = scoreFarRows(learner->predict(f));
  EXPECT_GT(s.predicted, 0.99);
  EXPECT_GT(s.correct, 0.97);
  // A new frame (other noise) is judged by the same model.
  const FarScore next = scoreFarRows(learner->predict(test::twoColourFrame(kObstacleCols, 0, 12)));
  EXPECT_GT(next.correct, 0.97);
}

TEST_P(JLearner, SameSeedSameCosts) {
  auto a = make(GetParam());
  auto b = make(GetParam());
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    const AppearanceFrame f = test::twoColourFrame(kObstacleCols, kLabelledRows, seed);
    a->learn(f);
    b->learn(f);
  }
  const AppearanceFrame f = test::twoColourFrame(kObstacleCols, 0, 9);
  EXPECT_EQ(cv::countNonZero(a->predict(f) != b->predict(f)), 0);
}

TEST_P(JLearner, BadFramesGiveNoPredictionAndDoNotCrash) {
  auto learner = make(GetParam());
  // No ground plane.
  AppearanceFrame no_plane = test::twoColourFrame(kObstacleCols, kLabelledRows, 1);
  no_plane.ground.valid = false;
  learner->learn(no_plane);
  EXPECT_EQ(cv::countNonZero(learner->predict(no_plane)), 0);
  // One colour, every pixel labelled traversable.
  AppearanceFrame one = test::twoColourFrame(0, 120, 1, 0);
  learner->learn(one);
  EXPECT_EQ(cv::countNonZero(learner->predict(one)), 0);
  // NaN depth: the labeler labels nothing, so there is nothing to learn.
  AppearanceFrame nan = test::twoColourFrame(kObstacleCols, 0, 1);
  nan.points_camera = cv::Mat(nan.image_bgr.size(), CV_32FC3, cv::Scalar::all(std::nanf("")));
  NearRangeLabeler::create(NearRangeLabelerConfig{})->apply(nan);
  EXPECT_EQ(cv::countNonZero(nan.label_cost), 0);
  learner->learn(nan);
  EXPECT_EQ(cv::countNonZero(learner->predict(nan)), 0);
  // Labels of the wrong size, an empty frame.
  AppearanceFrame wrong = test::twoColourFrame(kObstacleCols, kLabelledRows, 1);
  wrong.label_cost = cv::Mat(3, 3, CV_8UC1, cv::Scalar(25));
  learner->learn(wrong);
  EXPECT_EQ(cv::countNonZero(learner->predict(wrong)), 0);
  learner->learn(AppearanceFrame{});
  EXPECT_TRUE(learner->predict(AppearanceFrame{}).empty());
}

TEST_P(JLearner, StateCarriesOverUnlabelledFramesAndResetForgets) {
  auto learner = make(GetParam());
  learner->learn(test::twoColourFrame(kObstacleCols, kLabelledRows, 1));
  const AppearanceFrame unlabelled = test::twoColourFrame(kObstacleCols, 0, 2);
  learner->learn(unlabelled);
  EXPECT_GT(scoreFarRows(learner->predict(unlabelled)).correct, 0.97);
  // Black pixels have no chromaticity: no prediction there.
  AppearanceFrame dark = unlabelled;
  dark.image_bgr(cv::Rect(0, 0, 10, 10)) = cv::Scalar::all(0);
  EXPECT_EQ(cv::countNonZero(learner->predict(dark)(cv::Rect(0, 0, 10, 10))), 0);
  learner->reset();
  EXPECT_EQ(cv::countNonZero(learner->predict(unlabelled)), 0);
}

INSTANTIATE_TEST_SUITE_P(All, JLearner, ::testing::Values("j-kmeans", "j-mog"));

TEST(KMeansLearner, InterpolatesClusterZWithJsGaussianWeights) {
  auto learner = KMeansLearner::create(KMeansLearnerConfig{});
  ASSERT_TRUE(learner.ok());
  (*learner)->learn(test::twoColourFrame(kObstacleCols, kLabelledRows, 4));
  const auto& centres = (*learner)->centres();
  const auto& z = (*learner)->clusterZ();
  ASSERT_EQ(centres.size(), 5u);
  const double sigma = (*learner)->sigma();
  const Chroma u(0.4, 0.33);
  double num = 0.0, den = 0.0;  // J §4.1: Z(u) = sum z_k exp(-r_k^2 / s^2) / sum exp(-r_k^2 / s^2)
  for (std::size_t k = 0; k < centres.size(); ++k) {
    const double w = std::exp(-(u - centres[k]).squaredNorm() / (sigma * sigma));
    num += z[k] * w;
    den += w;
  }
  EXPECT_NEAR((*learner)->interpolatedZ(u), num / den, 1e-9);
  // Clusters of green pixels have z ~ 1 (all labelled 255), of brown ~ 25 / 255.
  for (std::size_t k = 0; k < centres.size(); ++k) {
    const bool greenish = centres[k].y() > 0.45;
    EXPECT_NEAR(z[k], greenish ? 1.0 : 25.0 / 255.0, 0.05) << k;
  }
}

TEST(KMeansLearner, ThresholdLeavesTheConfiguredShareTraversable) {
  KMeansLearnerConfig config;
  config.traversable_share = 0.5;  // half the labelled data must be called traversable
  auto learner = KMeansLearner::create(config);
  ASSERT_TRUE(learner.ok());
  // 80 % brown: forcing 50 % traversable marks some brown pixels not traversable.
  const AppearanceFrame f = test::twoColourFrame(32, kLabelledRows, 5);
  (*learner)->learn(f);
  const cv::Mat near = (*learner)->predict(f)(cv::Rect(0, 120 - kLabelledRows, 160, kLabelledRows));
  const double share = static_cast<double>(cv::countNonZero(near < kTraversableBelow)) / near.total();
  EXPECT_NEAR(share, 0.5, 0.1);
}

TEST(MogLearner, NeedsBothClassesAndDecidesByTheLogLikelihoodRatio) {
  auto learner = MogLearner::create(MogLearnerConfig{});
  ASSERT_TRUE(learner.ok());
  (*learner)->learn(test::twoColourFrame(0, kLabelledRows, 1));  // brown only
  EXPECT_FALSE((*learner)->hasModel());
  EXPECT_NE((*learner)->lastSkipReason().find("both classes"), std::string::npos);
  (*learner)->learn(test::twoColourFrame(kObstacleCols, kLabelledRows, 2));
  ASSERT_TRUE((*learner)->hasModel());
  const Chroma brown(150.0 / 310.0, 100.0 / 310.0), green(60.0 / 250.0, 140.0 / 250.0);
  EXPECT_GT((*learner)->logLikelihoodRatio(brown), 0.0);
  EXPECT_LT((*learner)->logLikelihoodRatio(green), 0.0);
  EXPECT_EQ((*learner)->traversableMixture().components().size(), 5u);
  EXPECT_EQ((*learner)->obstacleMixture().components().size(), 5u);
}

TEST(Chromaticity, IsIntensityNormalisedRedAndGreen) {
  cv::Mat bgr(1, 3, CV_8UC3);
  bgr.at<cv::Vec3b>(0, 0) = cv::Vec3b(100, 100, 100);
  bgr.at<cv::Vec3b>(0, 1) = cv::Vec3b(0, 50, 150);  // B, G, R
  bgr.at<cv::Vec3b>(0, 2) = cv::Vec3b(0, 0, 0);
  const cv::Mat c = chromaticityImage(bgr, ChromaOptions{});
  EXPECT_NEAR(c.at<cv::Vec2f>(0, 0)[0], 1.0 / 3.0, 1e-6);
  EXPECT_NEAR(c.at<cv::Vec2f>(0, 1)[0], 0.75, 1e-6);
  EXPECT_NEAR(c.at<cv::Vec2f>(0, 1)[1], 0.25, 1e-6);
  EXPECT_TRUE(std::isnan(c.at<cv::Vec2f>(0, 2)[0]));
}

TEST(CostFromMargin, SplitsAt128) {
  EXPECT_GE(costFromMargin(1e-9, 1.0), 128);
  EXPECT_LE(costFromMargin(0.0, 1.0), 127);
  EXPECT_GE(costFromMargin(-100.0, 1.0), 1);
  EXPECT_EQ(costFromMargin(100.0, 1.0), 255);
}

TEST(Factory, UnknownNamesAndBadValuesAreNamed) {
  auto unknown = makeAppearanceLearner("j-svm");
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.error().message.find("j-svm"), std::string::npos);
  EXPECT_NE(unknown.error().message.find("j-kmeans"), std::string::npos);
  auto config = config::ConfigReader::fromString("j-mog: {components: 0}\nj-kmeans: {clusters: 3, seed: 4}\n");
  ASSERT_TRUE(config.ok());
  auto bad = makeAppearanceLearner("j-mog", config->section("j-mog"));
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("components"), std::string::npos);
  EXPECT_EQ(readKMeansLearnerConfig(config->section("j-kmeans")).clusters, 3);
  auto typo = config::ConfigReader::fromString("j-kmeans: {clusterz: 3}\n");
  ASSERT_TRUE(typo.ok());
  ASSERT_TRUE(makeAppearanceLearner("j-kmeans", typo->section("j-kmeans")).ok());
  EXPECT_FALSE(typo->finish().ok());  // the reader reports the unknown key
  for (const std::string& name : appearanceLearnerNames()) {
    auto made = makeAppearanceLearner(name);  // n-cnn, n-rbf: the shipped pyramid model
    ASSERT_TRUE(made.ok()) << name << ": " << made.error().message;
    EXPECT_EQ((*made)->name(), name);
  }
}

}  // namespace
}  // namespace farsight::appearance
