// CombinedLearner: members learn every frame; a pixel's cost is the lowest
// (or mean) of the members that predict it; made from "a+b" by the factory.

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
  EXPECT_FALSE(rule->finish().ok());  // `combine` names min or mean
}

}  // namespace
}  // namespace farsight::appearance
