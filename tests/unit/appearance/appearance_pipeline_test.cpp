// AppearancePipeline's steps after the learner (appearance_pipeline.hpp):
// the cost image with the horizon prior, the far-field trust check against
// the frame's own labels, placement and the lethal flag, with learners whose
// predictions are known (a constant cost) on the flat-ground frame; and that
// a real learner gives the same output twice for the same frames.

#include <gtest/gtest.h>

#include <cstring>
#include <memory>

#include "services/appearance/core/appearance_pipeline.hpp"
#include "tests/unit/appearance/flat_ground_frame.hpp"

namespace farsight::appearance {
namespace {

// Predicts one cost for every pixel; counts what it learnt.
class ConstantLearner final : public AppearanceLearner {
 public:
  explicit ConstantLearner(std::uint8_t cost, int* learnt = nullptr) : cost_(cost), learnt_(learnt) {}
  std::string_view name() const override { return "constant"; }
  void learn(const AppearanceFrame&) override {
    if (learnt_) ++*learnt_;
  }
  cv::Mat predict(const AppearanceFrame& frame) override {
    return cv::Mat(frame.image_bgr.size(), CV_8U, cv::Scalar(cost_));
  }
  void reset() override {}

 private:
  std::uint8_t cost_;
  int* learnt_;
};

// The flat-ground frame with every near ground pixel labelled traversable (cost 25).
AppearanceFrame labelledFlatGround() {
  StereoFrameInput in = test::flatGround();
  for (int ix = -100; ix <= 100; ++ix) {
    for (int iy = -60; iy <= 60; ++iy) {
      SupervisionCell c;
      c.index = grid::cellOf(10.0 + 0.5 * ix, -4.0 + 0.5 * iy, in.cell_resolution_m);
      c.cost = 25;
      in.cells.push_back(c);
    }
  }
  in.cells.erase(in.cells.begin(), in.cells.begin() + 2);  // the two cost-200 cells of flatGround()
  auto frame = assembleStereoFrame(in, 12.0);
  EXPECT_TRUE(frame.ok()) << frame.error().message;
  return std::move(*frame);
}

AppearancePipeline pipelineWith(std::uint8_t cost, AppearancePipelineConfig config = {}, int* learnt = nullptr) {
  config.near_min_pixels = 50;  // the test frame is small
  config.placement.cell_size_m = 0.5;
  auto p = AppearancePipeline::create(config, std::make_unique<ConstantLearner>(cost, learnt));
  EXPECT_TRUE(p.ok()) << p.error().message;
  return std::move(*p);
}

TEST(AppearancePipeline, TrustedFramesPlaceCellsCappedBelowLethal) {
  const AppearanceFrame frame = labelledFlatGround();
  int learnt = 0;
  AppearancePipeline pipeline = pipelineWith(25, {}, &learnt);
  auto r = pipeline.process("left", frame);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(learnt, 1);
  EXPECT_TRUE(r->far_field_trusted);
  EXPECT_FALSE(r->trust_changed);
  EXPECT_GT(r->near_check.traversable, 50);
  ASSERT_FALSE(r->cells.empty());
  for (const PlacedCell& c : r->cells) {
    EXPECT_EQ(c.cost, 25);
    EXPECT_FALSE(c.lethal);
  }
  // The cost image: the learner's cost below the horizon, 255 above it (the horizon prior).
  EXPECT_EQ(r->cost_image.at<std::uint8_t>(test::kHeight - 1, 5), 25);
  EXPECT_EQ(r->cost_image.at<std::uint8_t>(0, 5), kAboveHorizonCost);
  EXPECT_EQ(r->learner_cost.at<std::uint8_t>(0, 5), 25);
}

TEST(AppearancePipeline, AFarFieldThatCallsItsOwnTraversableLabelsHighIsWithheld) {
  const AppearanceFrame frame = labelledFlatGround();
  AppearancePipeline pipeline = pipelineWith(200);
  auto first = pipeline.process("left", frame);
  ASSERT_TRUE(first.ok());
  EXPECT_FALSE(first->far_field_trusted);
  EXPECT_TRUE(first->trust_changed);
  EXPECT_TRUE(first->cells.empty());
  EXPECT_EQ(first->cost_image.at<std::uint8_t>(test::kHeight - 1, 5), 200);  // the image is still published
  auto second = pipeline.process("left", frame);
  ASSERT_TRUE(second.ok());
  EXPECT_FALSE(second->trust_changed);
  // Trust is per head: another head's first frame is a change of its own.
  auto other = pipeline.process("right", frame);
  ASSERT_TRUE(other.ok());
  EXPECT_TRUE(other->trust_changed);
  EXPECT_EQ(pipeline.framesWithheld(), 3U);
  EXPECT_EQ(pipeline.framesPublished(), 0U);

  // With the check off (100 %), the same frame is placed.
  AppearancePipelineConfig never;
  never.max_near_false_alarm_pct = 100.0;
  AppearancePipeline trusting = pipelineWith(200, never);
  auto placed = trusting.process("left", frame);
  ASSERT_TRUE(placed.ok());
  EXPECT_TRUE(placed->far_field_trusted);
  EXPECT_FALSE(placed->cells.empty());
}

TEST(AppearancePipeline, LethalFromCostAndFromGeometrysThreshold) {
  const AppearanceFrame frame = labelledFlatGround();
  AppearancePipelineConfig config;
  config.max_near_false_alarm_pct = 100.0;
  AppearancePipeline at_255 = pipelineWith(255, config);
  auto lethal = at_255.process("left", frame);
  ASSERT_TRUE(lethal.ok());
  ASSERT_FALSE(lethal->cells.empty());
  for (const PlacedCell& c : lethal->cells) EXPECT_TRUE(c.lethal && c.cost == 255);

  AppearancePipeline at_220 = pipelineWith(220, config);
  auto below = at_220.process("left", frame);
  ASSERT_TRUE(below.ok());
  for (const PlacedCell& c : below->cells) EXPECT_FALSE(c.lethal);
  EXPECT_TRUE(at_220.setLethalThreshold(200.0));
  EXPECT_FALSE(at_220.setLethalThreshold(0.0));
  EXPECT_FALSE(at_220.setLethalThreshold(300.0));
  EXPECT_DOUBLE_EQ(at_220.lethalThreshold(), 200.0);
  auto now_lethal = at_220.process("left", frame);
  ASSERT_TRUE(now_lethal.ok());
  for (const PlacedCell& c : now_lethal->cells) EXPECT_TRUE(c.lethal && c.cost == 220);

  config.lethal_from_cost = 0;  // never lethal: 255 tops out at 254
  AppearancePipeline never = pipelineWith(255, config);
  auto capped = never.process("left", frame);
  ASSERT_TRUE(capped.ok());
  for (const PlacedCell& c : capped->cells) EXPECT_TRUE(!c.lethal && c.cost == 254);
}

TEST(AppearancePipeline, ARealLearnerGivesTheSameOutputTwice) {
  AppearancePipelineConfig config;
  config.learner = "j-kmeans";
  config.near_min_pixels = 50;
  const auto run = [&] {
    auto p = AppearancePipeline::create(config, config::ConfigReader());
    EXPECT_TRUE(p.ok()) << p.error().message;
    std::vector<AppearanceResult> out;
    AppearanceFrame frame = labelledFlatGround();
    for (int i = 0; i < 3; ++i) {
      frame.stamp_s = i;
      auto r = p->process("left", frame);
      EXPECT_TRUE(r.ok()) << r.error().message;
      out.push_back(std::move(*r));
    }
    return out;
  };
  const auto a = run(), b = run();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].cost_image.size(), b[i].cost_image.size());
    EXPECT_EQ(std::memcmp(a[i].cost_image.data, b[i].cost_image.data, a[i].cost_image.total()), 0) << i;
    ASSERT_EQ(a[i].cells.size(), b[i].cells.size());
  }
}

TEST(AppearancePipeline, BadConfigAndFramesAreNamed) {
  AppearancePipelineConfig config;
  config.learner = "no-such-learner";
  auto unknown = AppearancePipeline::create(config, config::ConfigReader());
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.error().message.find("no-such-learner"), std::string::npos) << unknown.error().message;
  config = {};
  config.max_near_false_alarm_pct = 150.0;
  auto bad = AppearancePipeline::create(config, std::make_unique<ConstantLearner>(25));
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("max_near_false_alarm_pct"), std::string::npos);

  auto read = config::ConfigReader::fromString("near_range_m: 500\nplacement: {max_range_m: -1}\n");
  ASSERT_TRUE(read.ok());
  AppearancePipelineConfig from_yaml;
  from_yaml.read(*read);
  const Status finished = read->finish();
  ASSERT_FALSE(finished.ok());
  EXPECT_NE(finished.error().message.find("near_range_m"), std::string::npos) << finished.error().message;

  AppearancePipeline pipeline = pipelineWith(25);
  AppearanceFrame frame = labelledFlatGround();
  frame.label_cost = cv::Mat::zeros(3, 3, CV_8U);
  auto wrong = pipeline.process("left", frame);
  ASSERT_FALSE(wrong.ok());
  EXPECT_NE(wrong.error().message.find("label_cost"), std::string::npos);
}

}  // namespace
}  // namespace farsight::appearance
