// Obstacle labels within stereo's range error, on single points of a level
// camera 1.3 m above flat ground with the simulator heads' f b = 28.7 px m
// (fx 261 px, baseline 0.11 m), where each case's far and near depths follow
// from z = f b / (d -+ sigma) in closed form. Also the other wrapper that
// decides what an N learner is taught, StereoLabelsLearner (near_range_labeler.hpp).

#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "common/grid/cost.hpp"
#include "services/appearance/core/label_certainty.hpp"
#include "services/appearance/core/combined_learner.hpp"
#include "services/appearance/core/learner_factory.hpp"
#include "services/appearance/core/near_range_labeler.hpp"

namespace farsight::appearance {
namespace {

constexpr double kCameraHeightM = 1.3;
const LabelCertaintyConfig kOnePixel{1.0, 0.3};  // the closed-form cases below assume 1 px

// One pixel per point (a 1 x n image), each labelled `label`.
AppearanceFrame frameOf(const std::vector<Eigen::Vector3d>& points_camera, std::uint8_t label, double baseline_m = 0.11) {
  AppearanceFrame f;
  const int n = static_cast<int>(points_camera.size());
  f.image_bgr = cv::Mat(1, n, CV_8UC3, cv::Scalar::all(100));
  f.camera = PinholeCamera{261.0, 261.0, 0.0, 0.0, n, 1};
  f.ground.normal = -Eigen::Vector3d::UnitY();  // level camera: up is -y
  f.ground.offset_m = kCameraHeightM;
  f.ground.valid = true;
  f.stereo_baseline_m = baseline_m;
  f.points_camera = cv::Mat(1, n, CV_32FC3);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3f p = points_camera[static_cast<std::size_t>(i)].cast<float>();
    f.points_camera.at<cv::Vec3f>(0, i) = cv::Vec3f(p.x(), p.y(), p.z());
  }
  f.label_cost = cv::Mat(1, n, CV_8UC1, cv::Scalar(label));
  return f;
}

// The point at depth z whose height above the ground is h (on the optical axis' plane x = 0).
Eigen::Vector3d pointAt(double z, double h) { return {0.0, kCameraHeightM - h, z}; }

TEST(LabelCertainty, DropsGroundThatStereoPutHighAtTheNearRangesEdge) {
  // 0.58 m above the plane at 11.8 m (2.43 px): at d - 1 px the point is at
  // 20.0 m and 0.08 m high. The measured case: ground at 13-15 m seen at 10-12 m.
  AppearanceFrame f = frameOf({pointAt(11.8, 0.58)}, grid::kCostLethal);
  EXPECT_EQ(dropUncertainObstacleLabels(f, kOnePixel), 1);
  EXPECT_EQ(f.label_cost.at<std::uint8_t>(0, 0), 0);
  // A quarter pixel leaves it at 13.2 m and 0.50 m: certain enough.
  f = frameOf({pointAt(11.8, 0.58)}, grid::kCostLethal);
  EXPECT_EQ(dropUncertainObstacleLabels(f, LabelCertaintyConfig{0.25, 0.3}), 0);
  EXPECT_EQ(f.label_cost.at<std::uint8_t>(0, 0), grid::kCostLethal);
}

TEST(LabelCertainty, KeepsNearTallAndRisingObstacles) {
  // 0.5 m at 4 m (7.18 px): 4.65 m and 0.37 m at d - 1 px, 3.51 m and 0.60 m at d + 1 px.
  // 1.2 m at 11 m: its ray barely falls (0.1 m over 11 m). 2 m at 11 m: the
  // ray rises, so the far end is higher and the near end (7.95 m, 1.81 m) decides.
  AppearanceFrame f = frameOf({pointAt(4.0, 0.5), pointAt(11.0, 1.2), pointAt(11.0, 2.0)}, grid::kCostLethal);
  EXPECT_EQ(dropUncertainObstacleLabels(f, kOnePixel), 0);
  EXPECT_EQ(cv::countNonZero(f.label_cost), 3);
}

TEST(LabelCertainty, ACellsLabelOnAPixelThatDoesNotLookElevatedStays) {
  // The geometry's costs label every pixel of a lethal cell; the rule judges
  // only a pixel's own elevation, so the ground at a rock's foot (3 m away)
  // and at the edge (11.8 m) keeps its cell's label, while the misplaced
  // ground beside it (0.58 m high by its range error) loses it.
  AppearanceFrame f = frameOf({pointAt(3.0, 0.02), pointAt(11.8, 0.05), pointAt(11.8, 0.58)}, grid::kCostLethal);
  EXPECT_EQ(dropUncertainObstacleLabels(f, kOnePixel), 1);
  EXPECT_EQ(f.label_cost.at<std::uint8_t>(0, 0), grid::kCostLethal);
  EXPECT_EQ(f.label_cost.at<std::uint8_t>(0, 1), grid::kCostLethal);
  EXPECT_EQ(f.label_cost.at<std::uint8_t>(0, 2), 0);
}

TEST(LabelCertainty, AnIntervalReachingZeroDisparityEndsAtInfinity) {
  // 40 m is 0.72 px: d - 1 px < 0, the ray's far end is infinitely far. A
  // falling ray ends below any ground there, a rising one above any.
  AppearanceFrame f = frameOf({pointAt(40.0, 0.4), pointAt(40.0, 3.0)}, grid::kCostLethal);
  EXPECT_EQ(dropUncertainObstacleLabels(f, kOnePixel), 1);
  EXPECT_EQ(f.label_cost.at<std::uint8_t>(0, 0), 0);
  EXPECT_EQ(f.label_cost.at<std::uint8_t>(0, 1), grid::kCostLethal);
}

TEST(LabelCertainty, TraversableLabelsAndPointlessObstacleLabels) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // Traversable labels pass whatever their point; an obstacle label without a point cannot be placed.
  AppearanceFrame f = frameOf({pointAt(11.8, 0.58), Eigen::Vector3d(nan, nan, nan)}, grid::kCostLow);
  EXPECT_EQ(dropUncertainObstacleLabels(f, kOnePixel), 0);
  EXPECT_EQ(cv::countNonZero(f.label_cost), 2);
  f = frameOf({pointAt(4.0, 0.5), Eigen::Vector3d(nan, nan, nan)}, 200);
  EXPECT_EQ(dropUncertainObstacleLabels(f, kOnePixel), 1);
  EXPECT_EQ(f.label_cost.at<std::uint8_t>(0, 0), 200);
  EXPECT_EQ(f.label_cost.at<std::uint8_t>(0, 1), 0);
}

TEST(LabelCertainty, NoOpWithoutStereoOrPlaneOrSigma) {
  AppearanceFrame lidar = frameOf({pointAt(11.8, 0.58)}, grid::kCostLethal, /*baseline_m=*/0.0);
  EXPECT_EQ(dropUncertainObstacleLabels(lidar, kOnePixel), 0);
  AppearanceFrame no_plane = frameOf({pointAt(11.8, 0.58)}, grid::kCostLethal);
  no_plane.ground.valid = false;
  EXPECT_EQ(dropUncertainObstacleLabels(no_plane, kOnePixel), 0);
  AppearanceFrame off = frameOf({pointAt(11.8, 0.58)}, grid::kCostLethal);
  EXPECT_EQ(dropUncertainObstacleLabels(off, LabelCertaintyConfig{0.0, 0.3}), 0);
  AppearanceFrame mismatched = frameOf({pointAt(11.8, 0.58)}, grid::kCostLethal);
  mismatched.label_cost = cv::Mat(2, 2, CV_8UC1, cv::Scalar(255));
  EXPECT_EQ(dropUncertainObstacleLabels(mismatched, kOnePixel), 0);
}

TEST(LabelCertainty, InvalidConfigIsNamed) {
  auto bad = LabelCertaintyConfig{-1.0, 0.3}.validate();
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("disparity_sigma_px"), std::string::npos);
  auto config = config::ConfigReader::fromString("n-rbf: {model_path: none, label_certainty: {obstacle_height_m: 0}}\n");
  ASSERT_TRUE(config.ok());
  auto made = makeAppearanceLearner("n-rbf", config->section("n-rbf"));
  ASSERT_FALSE(made.ok());
  EXPECT_NE(made.error().message.find("label_certainty.obstacle_height_m"), std::string::npos);
}

// Records the labels it was taught.
class RecordingLearner final : public AppearanceLearner {
 public:
  std::string_view name() const override { return "recording"; }
  void learn(const AppearanceFrame& frame) override { taught = frame.label_cost.clone(); }
  cv::Mat predict(const AppearanceFrame& frame) override { return cv::Mat(frame.image_bgr.size(), CV_8UC1, cv::Scalar(7)); }
  void reset() override { taught.release(); }
  cv::Mat taught;
};

TEST(CertainLabelsLearner, TeachesTheWrappedLearnerTheCertainLabelsOnly) {
  auto recording = std::make_unique<RecordingLearner>();
  RecordingLearner& inner = *recording;
  CertainLabelsLearner learner(std::move(recording), kOnePixel);
  EXPECT_EQ(learner.name(), "recording");
  const AppearanceFrame f = frameOf({pointAt(4.0, 0.5), pointAt(11.8, 0.58)}, grid::kCostLethal);
  learner.learn(f);
  ASSERT_FALSE(inner.taught.empty());
  EXPECT_EQ(inner.taught.at<std::uint8_t>(0, 0), grid::kCostLethal);
  EXPECT_EQ(inner.taught.at<std::uint8_t>(0, 1), 0);
  // The caller's frame keeps its labels (other learners may learn from it).
  EXPECT_EQ(cv::countNonZero(f.label_cost), 2);
  EXPECT_EQ(learner.predict(f).at<std::uint8_t>(0, 1), 7);
  learner.reset();
  EXPECT_TRUE(inner.taught.empty());
}

TEST(CertainLabelsLearner, TheFactoryWrapsTheNLearnersUnlessSigmaIsZero) {
  // `supervision: cells`: no StereoLabelsLearner around it (the default; next tests).
  auto config = config::ConfigReader::fromString(
      "n-rbf: {model_path: none, supervision: cells}\n"
      "n-rbf@plain: {model_path: none, supervision: cells, label_certainty: {disparity_sigma_px: 0}}\n"
      "h+n-rbf: {n-rbf: {model_path: none, supervision: cells, label_certainty: {disparity_sigma_px: 0.5}}}\n");
  ASSERT_TRUE(config.ok());
  auto wrapped = makeAppearanceLearner("n-rbf", config->section("n-rbf"));
  ASSERT_TRUE(wrapped.ok()) << wrapped.error().message;
  const auto* certain = dynamic_cast<const CertainLabelsLearner*>(wrapped->get());
  ASSERT_NE(certain, nullptr);
  EXPECT_EQ(certain->name(), "n-rbf");
  EXPECT_EQ(certain->config().disparity_sigma_px, LabelCertaintyConfig{}.disparity_sigma_px);
  auto plain = makeAppearanceLearner("n-rbf", config->section("n-rbf@plain"));
  ASSERT_TRUE(plain.ok()) << plain.error().message;
  EXPECT_EQ(dynamic_cast<const CertainLabelsLearner*>(plain->get()), nullptr);
  // In a combination only the N member gets the rule: h learns every cell.
  auto combined = makeAppearanceLearner("h+n-rbf", config->section("h+n-rbf"));
  ASSERT_TRUE(combined.ok()) << combined.error().message;
  const auto& members = dynamic_cast<const CombinedLearner&>(**combined).members();
  ASSERT_EQ(members.size(), 2u);
  EXPECT_EQ(dynamic_cast<const CertainLabelsLearner*>(members[0].get()), nullptr);
  const auto* member = dynamic_cast<const CertainLabelsLearner*>(members[1].get());
  ASSERT_NE(member, nullptr);
  EXPECT_EQ(member->config().disparity_sigma_px, 0.5);
  EXPECT_TRUE(config->finish().ok());
}

// N's supervision: the height rule on the frame's own points, not its label_cost.
TEST(StereoLabelsLearner, TeachesTheHeightRuleOfTheFramesPointsInsteadOfItsLabels) {
  auto recording = std::make_unique<RecordingLearner>();
  RecordingLearner& inner = *recording;
  auto labeler = NearRangeLabeler::create(NearRangeLabelerConfig{});  // 12 m, 0.3 m, 0.1 m
  ASSERT_TRUE(labeler.ok());
  StereoLabelsLearner learner(std::move(recording), *labeler);
  EXPECT_EQ(learner.name(), "recording");
  // Ground at 4 m, a 0.5 m bump at 6 m, 0.2 m (ambiguous) at 8 m, ground at
  // 14 m (beyond the near range); the frame's own labels say "traversable" everywhere.
  const AppearanceFrame f =
      frameOf({pointAt(4.0, 0.0), pointAt(6.0, 0.5), pointAt(8.0, 0.2), pointAt(14.0, 0.0)}, grid::kCostLow);
  learner.learn(f);
  ASSERT_FALSE(inner.taught.empty());
  EXPECT_EQ(inner.taught.at<std::uint8_t>(0, 0), grid::kCostLow);
  EXPECT_EQ(inner.taught.at<std::uint8_t>(0, 1), grid::kCostLethal);
  EXPECT_EQ(inner.taught.at<std::uint8_t>(0, 2), 0);
  EXPECT_EQ(inner.taught.at<std::uint8_t>(0, 3), 0);
  EXPECT_EQ(cv::countNonZero(f.label_cost == grid::kCostLow), 4);  // the caller's labels are untouched
  // No ground plane: no labels, whatever the frame's own say.
  AppearanceFrame planeless = f;
  planeless.ground.valid = false;
  learner.learn(planeless);
  EXPECT_EQ(cv::countNonZero(inner.taught), 0);
}

TEST(StereoLabelsLearner, TheFactoryWrapsEveryNLearnerUnlessItsSectionAsksForTheCells) {
  auto config = config::ConfigReader::fromString(
      "n-rbf: {model_path: none, stereo_labels: {near_range_m: 20}}\n"
      "n-rbf@cells: {model_path: none, supervision: cells}\n"
      "h+n-rbf: {n-rbf: {model_path: none}}\n");
  ASSERT_TRUE(config.ok());
  // The section's near range wins over the caller's (LearnerContext).
  auto stereo = makeAppearanceLearner("n-rbf", config->section("n-rbf"), LearnerContext{15.0});
  ASSERT_TRUE(stereo.ok()) << stereo.error().message;
  const auto* wrapped = dynamic_cast<const StereoLabelsLearner*>(stereo->get());
  ASSERT_NE(wrapped, nullptr);
  EXPECT_EQ(wrapped->name(), "n-rbf");
  EXPECT_EQ(wrapped->labeler().config().near_range_m, 20.0);
  auto cells = makeAppearanceLearner("n-rbf", config->section("n-rbf@cells"));
  ASSERT_TRUE(cells.ok()) << cells.error().message;
  EXPECT_EQ(dynamic_cast<const StereoLabelsLearner*>(cells->get()), nullptr);
  // A caller that asks for its frames' labels (eval --labels geometry) gets
  // them, unless the section asks for stereo labels.
  auto plain = config::ConfigReader::fromString("n-rbf: {model_path: none}\nn-rbf@stereo: {model_path: none, supervision: stereo}\n");
  ASSERT_TRUE(plain.ok());
  auto framed = makeAppearanceLearner("n-rbf", plain->section("n-rbf"), LearnerContext{12.0, true});
  ASSERT_TRUE(framed.ok()) << framed.error().message;
  EXPECT_EQ(dynamic_cast<const StereoLabelsLearner*>(framed->get()), nullptr);
  auto asked = makeAppearanceLearner("n-rbf", plain->section("n-rbf@stereo"), LearnerContext{12.0, true});
  ASSERT_TRUE(asked.ok()) << asked.error().message;
  EXPECT_NE(dynamic_cast<const StereoLabelsLearner*>(asked->get()), nullptr);
  EXPECT_TRUE(plain->finish().ok());
  // In a combination only the N member: h learns the cells' features. Its
  // labels end at the caller's near range.
  auto combined = makeAppearanceLearner("h+n-rbf", config->section("h+n-rbf"), LearnerContext{15.0});
  ASSERT_TRUE(combined.ok()) << combined.error().message;
  const auto& members = dynamic_cast<const CombinedLearner&>(**combined).members();
  EXPECT_EQ(dynamic_cast<const StereoLabelsLearner*>(members[0].get()), nullptr);
  const auto* member = dynamic_cast<const StereoLabelsLearner*>(members[1].get());
  ASSERT_NE(member, nullptr);
  EXPECT_EQ(member->labeler().config().near_range_m, 15.0);
  EXPECT_TRUE(config->finish().ok());

  // Bad values are named (the reader collects them; finish() reports).
  for (const auto& [yaml, key] : {std::pair{"n-rbf: {model_path: none, supervision: lidar}", "n-rbf.supervision"},
                                  std::pair{"n-rbf: {model_path: none, stereo_labels: {near_range_m: 0}}",
                                            "n-rbf.stereo_labels.near_range_m"}}) {
    auto bad = config::ConfigReader::fromString(yaml);
    ASSERT_TRUE(bad.ok());
    (void)makeAppearanceLearner("n-rbf", bad->section("n-rbf"));
    const Status finished = bad->finish();
    ASSERT_FALSE(finished.ok()) << yaml;
    EXPECT_NE(finished.error().message.find(key), std::string::npos) << finished.error().message;
  }
}

}  // namespace
}  // namespace farsight::appearance
