// CombinedLearner: members learn every frame; a pixel's cost is the lowest
// (or mean) of the members that predict it, or the coarse members' verdict
// refined by the first member's near their boundaries; made from "a+b" by
// the factory.

#include <gtest/gtest.h>

#include "services/appearance/core/combined_learner.hpp"
#include "services/appearance/core/learner_factory.hpp"

namespace farsight::appearance {
namespace {

// A member that predicts a fixed image (one row, or any CV_8U image) and counts its calls.
class FixedLearner final : public AppearanceLearner {
 public:
  FixedLearner(std::string name, const std::vector<std::uint8_t>& row)
      : FixedLearner(std::move(name), cv::Mat(row, true).reshape(1, 1)) {}
  FixedLearner(std::string name, cv::Mat image) : name_(std::move(name)), image_(std::move(image)) {}
  std::string_view name() const override { return name_; }
  void learn(const AppearanceFrame&) override { ++learned; }
  cv::Mat predict(const AppearanceFrame&) override { return image_.clone(); }
  void reset() override { ++resets; }
  int learned = 0, resets = 0;

 private:
  std::string name_;
  cv::Mat image_;
};

std::vector<std::uint8_t> rowOf(const cv::Mat& m) { return std::vector<std::uint8_t>(m.begin<std::uint8_t>(), m.end<std::uint8_t>()); }

TEST(CombinedLearner, APixelIsHighOnlyWhereEveryMemberThatJudgesItSaysSo) {
  std::vector<std::unique_ptr<AppearanceLearner>> members;
  members.push_back(std::make_unique<FixedLearner>("a", std::vector<std::uint8_t>{200, 200, 0, 0}));
  members.push_back(std::make_unique<FixedLearner>("b", std::vector<std::uint8_t>{250, 30, 90, 0}));
  auto* a = static_cast<FixedLearner*>(members[0].get());
  CombinedLearner min(std::move(members), CombinedLearner::Rule::kMin);
  EXPECT_EQ(min.name(), "a+b");
  const AppearanceFrame frame;
  min.learn(frame);
  min.learn(frame);
  EXPECT_EQ(a->learned, 2);
  // Both high: high; one low: low; one member only: its cost; none: no prediction.
  EXPECT_EQ(rowOf(min.predict(frame)), (std::vector<std::uint8_t>{200, 30, 90, kNoPrediction}));
  min.reset();
  EXPECT_EQ(a->resets, 1);

  std::vector<std::unique_ptr<AppearanceLearner>> again;
  again.push_back(std::make_unique<FixedLearner>("a", std::vector<std::uint8_t>{200, 200, 0, 0}));
  again.push_back(std::make_unique<FixedLearner>("b", std::vector<std::uint8_t>{251, 30, 90, 0}));
  CombinedLearner mean(std::move(again), CombinedLearner::Rule::kMean);
  EXPECT_EQ(rowOf(mean.predict(frame)), (std::vector<std::uint8_t>{226, 115, 90, kNoPrediction}));
}

TEST(CombinedLearner, RefineKeepsTheFineMembersTraversablePixelsOnlyNearTheCoarseTraversableOnes) {
  std::vector<std::uint8_t> fine(40, 60), coarse(40, 200), other(40, 230);
  fine[5] = 220;
  fine[30] = 50;  // H's speckle inside an obstacle: not taken
  std::fill(coarse.begin(), coarse.begin() + 10, 40);
  coarse[39] = kNoPrediction;
  other[39] = kNoPrediction;
  coarse[11] = coarse[25] = kNoPrediction;  // holes in the coarse members' verdict
  other[11] = other[25] = kNoPrediction;
  fine[25] = 240;
  other[20] = 100;  // the coarse members combine by min: a second coarse boundary at 20
  fine[39] = 70;
  std::vector<std::unique_ptr<AppearanceLearner>> members;
  members.push_back(std::make_unique<FixedLearner>("fine", fine));
  members.push_back(std::make_unique<FixedLearner>("coarse", coarse));
  members.push_back(std::make_unique<FixedLearner>("other", other));
  CombinedLearner refine(std::move(members), CombinedLearner::Rule::kRefine, 0.05);  // 2 px of 40
  std::vector<std::uint8_t> expected(40, 200);
  std::fill(expected.begin(), expected.begin() + 12, 60);  // coarse low 0-9, and 2 px beyond
  expected[5] = 40;   // the fine member's obstacle does not overrule a coarse traversable pixel
  std::fill(expected.begin() + 18, expected.begin() + 23, 60);  // within 2 px of the coarse low pixel at 20
  // The coarse members are silent at 11, 25 and 39: the fine member's obstacle stands (25), its
  // traversable verdict only within 2 px of a coarse traversable pixel (11, in the fill above; not 39).
  expected[25] = 240;
  expected[39] = kNoPrediction;
  EXPECT_EQ(rowOf(refine.predict(AppearanceFrame{})), expected);
  std::vector<std::unique_ptr<AppearanceLearner>> pair;
  pair.push_back(std::make_unique<FixedLearner>("fine", fine));
  pair.push_back(std::make_unique<FixedLearner>("coarse", coarse));
  EXPECT_THROW(CombinedLearner(std::move(pair), CombinedLearner::Rule::kRefine, 0.0), std::invalid_argument);
}

TEST(CombinedLearner, RefineTakesTheFineMembersTraversablePixelsOnlyNearCoarseGroundJoiningTheRobots) {
  // Coarse: obstacles in rows 0-3 with a traversable island at (1, 7); traversable ground in row 4;
  // silent in row 5, so each column's lowest coarse prediction is in row 4. Fine: traversable everywhere.
  cv::Mat coarse(6, 10, CV_8UC1, cv::Scalar(200));
  coarse.row(4).setTo(40);
  coarse.row(5).setTo(kNoPrediction);
  coarse.at<std::uint8_t>(1, 7) = 40;
  const cv::Mat fine(6, 10, CV_8UC1, cv::Scalar(60));
  std::vector<std::unique_ptr<AppearanceLearner>> members;
  members.push_back(std::make_unique<FixedLearner>("fine", fine));
  members.push_back(std::make_unique<FixedLearner>("coarse", coarse));
  CombinedLearner refine(std::move(members), CombinedLearner::Rule::kRefine, 0.1);  // 1 px of 10
  cv::Mat expected(6, 10, CV_8UC1, cv::Scalar(200));
  expected.rowRange(3, 6).setTo(60);  // the ground, and 1 px either side of it (row 5: coarse silent)
  expected.at<std::uint8_t>(1, 7) = 40;  // the island keeps its coarse verdict, but lets no fine pixel through
  const cv::Mat got = refine.predict(AppearanceFrame{});
  EXPECT_EQ(cv::countNonZero(got != expected), 0) << got;

  // Members predicting an empty image refine to an empty image, not an OpenCV error.
  std::vector<std::unique_ptr<AppearanceLearner>> empty_members;
  empty_members.push_back(std::make_unique<FixedLearner>("fine", cv::Mat()));
  empty_members.push_back(std::make_unique<FixedLearner>("coarse", cv::Mat()));
  CombinedLearner empty_refine(std::move(empty_members), CombinedLearner::Rule::kRefine);
  EXPECT_TRUE(empty_refine.predict(AppearanceFrame{}).empty());
}

TEST(CombinedLearner, TheFactoryBuildsMembersFromTheirOwnSections) {
  auto config = config::ConfigReader::fromString(
      "j-kmeans+j-mog: {combine: mean, j-kmeans: {clusters: 3}, j-mog: {components: 2}}\n");
  ASSERT_TRUE(config.ok());
  auto made = makeAppearanceLearner("j-kmeans+j-mog", config->section("j-kmeans+j-mog"));
  ASSERT_TRUE(made.ok()) << made.error().message;
  const auto* combined = dynamic_cast<const CombinedLearner*>(made->get());
  ASSERT_NE(combined, nullptr);
  EXPECT_EQ(combined->name(), "j-kmeans+j-mog");
  EXPECT_EQ(combined->rule(), CombinedLearner::Rule::kMean);
  ASSERT_EQ(combined->members().size(), 2u);
  EXPECT_TRUE(config->finish().ok());

  // Errors name what is wrong: a bad member's key, an unknown or repeated member, an empty name.
  auto bad = config::ConfigReader::fromString("j-kmeans+j-mog: {j-mog: {components: 0}}\n");
  ASSERT_TRUE(bad.ok());
  auto bad_member = makeAppearanceLearner("j-kmeans+j-mog", bad->section("j-kmeans+j-mog"));
  ASSERT_FALSE(bad_member.ok());
  EXPECT_NE(bad_member.error().message.find("components"), std::string::npos);
  auto unknown = makeAppearanceLearner("j-kmeans+j-svm");
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.error().message.find("j-svm"), std::string::npos);
  auto twice = makeAppearanceLearner("j-mog+j-mog");
  ASSERT_FALSE(twice.ok());
  EXPECT_NE(twice.error().message.find("twice"), std::string::npos);
  auto empty = makeAppearanceLearner("j-mog+");
  ASSERT_FALSE(empty.ok());
  EXPECT_NE(empty.error().message.find("empty"), std::string::npos);
  auto rule = config::ConfigReader::fromString("j-kmeans+j-mog: {combine: max}\n");
  ASSERT_TRUE(rule.ok());
  (void)makeAppearanceLearner("j-kmeans+j-mog", rule->section("j-kmeans+j-mog"));
  EXPECT_FALSE(rule->finish().ok());  // `combine` names min, mean or refine
  auto radius = config::ConfigReader::fromString("j-kmeans+j-mog: {combine: refine, refine_radius_fraction: 0.3}\n");
  ASSERT_TRUE(radius.ok());
  auto wide = makeAppearanceLearner("j-kmeans+j-mog", radius->section("j-kmeans+j-mog"));
  ASSERT_FALSE(wide.ok());
  EXPECT_NE(wide.error().message.find("refine_radius_fraction"), std::string::npos);
  auto refine = config::ConfigReader::fromString("j-kmeans+j-mog: {combine: refine, refine_radius_fraction: 0.05}\n");
  ASSERT_TRUE(refine.ok());
  auto refined = makeAppearanceLearner("j-kmeans+j-mog", refine->section("j-kmeans+j-mog"));
  ASSERT_TRUE(refined.ok()) << refined.error().message;
  const auto& made_refine = dynamic_cast<const CombinedLearner&>(**refined);
  EXPECT_EQ(made_refine.rule(), CombinedLearner::Rule::kRefine);
  EXPECT_DOUBLE_EQ(made_refine.refineRadiusFraction(), 0.05);
  EXPECT_TRUE(refine->finish().ok());
}

}  // namespace
}  // namespace farsight::appearance
