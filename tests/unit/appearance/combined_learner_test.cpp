// CombinedLearner: members learn every frame; a pixel's cost is the lowest
// (or mean) of the members that predict it, or the coarse members' verdict
// refined by the first member's near their boundaries; made from "a+b" by
// the factory.

#include <gtest/gtest.h>

#include "services/appearance/core/combined_learner.hpp"
#include "services/appearance/core/learner_factory.hpp"

namespace farsight::appearance {
namespace {

// A member that predicts a fixed 1x4 row and counts its calls.
class FixedLearner final : public AppearanceLearner {
 public:
  FixedLearner(std::string name, std::vector<std::uint8_t> row) : name_(std::move(name)), row_(std::move(row)) {}
  std::string_view name() const override { return name_; }
  void learn(const AppearanceFrame&) override { ++learned; }
  cv::Mat predict(const AppearanceFrame&) override { return cv::Mat(row_, true).reshape(1, 1); }
  void reset() override { ++resets; }
  int learned = 0, resets = 0;

 private:
  std::string name_;
  std::vector<std::uint8_t> row_;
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
