// The N learner end to end on closed-form scenes: near-range labels of a
// texture generalise to the same texture far away, labels propagate to
// earlier far views, bad input degrades to "no prediction".
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "common/config/config_reader.hpp"
#include "services/appearance/core/pyramid/pyramid_learner.hpp"
#include "tests/unit/appearance_pyramid/synthetic_scene.hpp"

namespace farsight::appearance::pyramid {
namespace {

using test::Rect2;
using test::renderScene;
using test::SceneCamera;
using test::SceneTruth;

std::unique_ptr<PyramidLearner> makeLearner(PyramidFeatureKind kind, PyramidLearnerConfig config = {}) {
  config.features = kind;
  Result<std::unique_ptr<PyramidLearner>> learner = makeError("unset");
  if (kind == PyramidFeatureKind::kCnn) {
    // Untrained (seeded Glorot) convolution features with zero default
    // weights: everything the classifier knows is learned online here.
    PyramidModel model;
    model.pyramid = config.pyramid;
    model.cnn = initialCnnWeights(CnnArchitecture{}, 3);
    model.cnn->output_weights.setZero();
    learner = PyramidLearner::create(config, model);
  } else {
    // No model unless the test names one: centres from the first frames, zero defaults.
    if (config.model_path.empty()) config.model_path = std::string(kNoPyramidModel);
    learner = PyramidLearner::create(config);
  }
  EXPECT_TRUE(learner.ok()) << (learner.ok() ? "" : learner.error().message);
  return std::move(*learner);
}

// Shares of far obstacle / far grass pixels (range in [lo, hi)) predicted as such.
struct FarScore {
  double obstacle_hit = 0.0, grass_hit = 0.0, coverage = 0.0;
};
FarScore score(const cv::Mat& cost, const SceneTruth& truth, double lo, double hi) {
  int obst = 0, obst_hit = 0, grass = 0, grass_hit = 0, covered = 0;
  for (int r = 0; r < cost.rows; ++r) {
    for (int c = 0; c < cost.cols; ++c) {
      const float range = truth.range_m.at<float>(r, c);
      const int cls = truth.cls.at<std::uint8_t>(r, c);
      if (cls == 0 || range < lo || range >= hi) continue;
      const std::uint8_t v = cost.at<std::uint8_t>(r, c);
      covered += v != kNoPrediction;
      if (cls == 2) {
        ++obst;
        obst_hit += v >= kTraversableBelow;
      } else {
        ++grass;
        grass_hit += v != kNoPrediction && v < kTraversableBelow;
      }
    }
  }
  FarScore s;
  s.obstacle_hit = obst ? static_cast<double>(obst_hit) / obst : 0.0;
  s.grass_hit = grass ? static_cast<double>(grass_hit) / grass : 0.0;
  s.coverage = (obst + grass) ? static_cast<double>(covered) / (obst + grass) : 0.0;
  return s;
}

class PyramidLearnerScene : public ::testing::TestWithParam<PyramidFeatureKind> {};

TEST_P(PyramidLearnerScene, NearLabelledTexturePredictsTheFarObstacle) {
  auto learner = makeLearner(GetParam());
  EXPECT_EQ(learner->name(), GetParam() == PyramidFeatureKind::kCnn ? "n-cnn" : "n-rbf");
  // One obstacle texture near (labelled by "stereo" within 10 m), the same far away.
  const std::vector<Rect2> obstacles{{4.0, 6.0, -1.5, 0.5}, {22.0, 26.0, 1.0, 5.0}};
  SceneCamera sc;
  cv::Mat cost;
  SceneTruth truth;
  for (int i = 0; i < 5; ++i) {
    sc.position_xy = Eigen::Vector2d(0.25 * i, 0.0);
    const AppearanceFrame f = renderScene(sc, obstacles, 10.0, 0.1 * i, &truth);
    if (i == 0 && GetParam() == PyramidFeatureKind::kRbf) {
      EXPECT_EQ(cv::countNonZero(learner->predict(f)), 0);  // nothing learned yet (a CNN model has defaults)
    }
    learner->learn(f);
    cost = learner->predict(f);
  }
  ASSERT_TRUE(learner->ready());
  ASSERT_EQ(cost.type(), CV_8UC1);
  ASSERT_EQ(cost.size(), cv::Size(320, 240));
  EXPECT_EQ(learner->stats().frames_learned, 5u);
  EXPECT_GT(learner->stats().labelled_windows, 100u);
  EXPECT_GT(learner->stats().buffer_obstacle, 20);
  const FarScore far = score(cost, truth, 15.0, 40.0);
  EXPECT_GT(far.obstacle_hit, 0.8);
  EXPECT_GT(far.grass_hit, 0.8);
  EXPECT_GT(far.coverage, 0.95);
  const FarScore near = score(cost, truth, 2.0, 10.0);
  EXPECT_GT(near.obstacle_hit, 0.8);
  EXPECT_GT(near.grass_hit, 0.8);
  // Sky above traversable ground is not predicted.
  EXPECT_EQ(cost.at<std::uint8_t>(0, 20), kNoPrediction);
}

INSTANTIATE_TEST_SUITE_P(Features, PyramidLearnerScene,
                         ::testing::Values(PyramidFeatureKind::kRbf, PyramidFeatureKind::kCnn),
                         [](const auto& param_info) {
                           return param_info.param == PyramidFeatureKind::kCnn ? "Cnn" : "Rbf";
                         });

TEST(PyramidLearner, LabelsPropagateToEarlierFarViews) {
  const std::vector<Rect2> obstacles{{19.0, 21.0, -2.0, 2.0}, {4.0, 5.0, 1.0, 3.0}};
  PyramidLearnerConfig with;
  PyramidLearnerConfig without;
  without.propagate_labels = false;
  auto a = makeLearner(PyramidFeatureKind::kRbf, with);
  auto b = makeLearner(PyramidFeatureKind::kRbf, without);
  SceneCamera sc;
  std::uint64_t propagated_while_far = 0;
  for (int i = 0; i <= 12; ++i) {
    sc.position_xy = Eigen::Vector2d(1.0 * i, 0.0);
    const AppearanceFrame f = renderScene(sc, obstacles, 8.0, 0.5 * i);
    a->learn(f);
    b->learn(f);
    if (i == 3) propagated_while_far = a->stats().propagated_samples;
  }
  // Approaching the far obstacle (within 8 m from x = 12), its views stored
  // from up to 20 m away are trained on with its label.
  EXPECT_GT(a->stats().propagated_samples, propagated_while_far + 50);
  EXPECT_GT(a->stats().stored_views, 1000u);
  EXPECT_EQ(b->stats().propagated_samples, 0u);
  EXPECT_GT(b->stats().stored_views, 1000u);
}

TEST(PyramidLearner, DeterministicAndResets) {
  const std::vector<Rect2> obstacles{{4.0, 6.0, -1.5, 0.5}, {22.0, 26.0, 1.0, 5.0}};
  auto a = makeLearner(PyramidFeatureKind::kRbf);
  auto b = makeLearner(PyramidFeatureKind::kRbf);
  SceneCamera sc;
  const AppearanceFrame f = renderScene(sc, obstacles, 10.0);
  a->learn(f);
  b->learn(f);
  const cv::Mat pa = a->predict(f), pb = b->predict(f);
  EXPECT_EQ(cv::countNonZero(pa != pb), 0);
  EXPECT_GT(cv::countNonZero(pa), 1000);
  a->reset();
  EXPECT_FALSE(a->ready());
  EXPECT_EQ(cv::countNonZero(a->predict(f)), 0);
  a->learn(f);
  EXPECT_EQ(cv::countNonZero(a->predict(f) != pb), 0);  // reset is a fresh start
}

TEST(PyramidLearner, LargeFramesAreDownscaledAndPaintedBackAtFullSize) {
  const std::vector<Rect2> obstacles{{4.0, 6.0, -1.5, 0.5}, {22.0, 26.0, 1.0, 5.0}};
  auto learner = makeLearner(PyramidFeatureKind::kRbf);
  SceneCamera sc;
  sc.width = 640;
  sc.height = 480;
  sc.f = 522.0;
  SceneTruth truth;
  const AppearanceFrame f = renderScene(sc, obstacles, 10.0, 0.0, &truth);
  learner->learn(f);
  const cv::Mat cost = learner->predict(f);
  ASSERT_EQ(cost.size(), cv::Size(640, 480));
  const Pyramid* pyramid = learner->lastPyramid();
  ASSERT_NE(pyramid, nullptr);
  ASSERT_FALSE(pyramid->bands.empty());
  const BandGeometry& band = pyramid->bands.back();
  EXPECT_EQ(band.width, static_cast<int>(std::ceil(320.0 * band.scale + 2.0 * band.pad_cols)));  // 320 px working frame
  const FarScore far = score(cost, truth, 15.0, 40.0);
  EXPECT_GT(far.obstacle_hit, 0.7);
  EXPECT_GT(far.grass_hit, 0.7);
}

TEST(PyramidLearner, BadInputGivesNoPredictionAndNoCrash) {
  const std::vector<Rect2> obstacles{{4.0, 6.0, -1.5, 0.5}};
  auto learner = makeLearner(PyramidFeatureKind::kRbf);
  SceneCamera sc;
  const AppearanceFrame good = renderScene(sc, obstacles, 10.0);
  learner->learn(good);
  ASSERT_GT(cv::countNonZero(learner->predict(good)), 0);
  const PyramidLearnerStats before = learner->stats();

  AppearanceFrame no_plane = good;
  no_plane.stamp_s = 1.0;
  no_plane.ground.valid = false;
  learner->learn(no_plane);
  EXPECT_EQ(cv::countNonZero(learner->predict(no_plane)), 0);

  AppearanceFrame nan_plane = good;
  nan_plane.stamp_s = 2.0;
  nan_plane.ground.normal.y() = std::nan("");
  learner->learn(nan_plane);
  EXPECT_EQ(cv::countNonZero(learner->predict(nan_plane)), 0);

  AppearanceFrame flat = good;
  flat.stamp_s = 3.0;
  flat.image_bgr = cv::Mat(240, 320, CV_8UC3, cv::Scalar(40, 120, 60));
  learner->learn(flat);
  EXPECT_EQ(cv::countNonZero(learner->predict(flat)), 0);

  AppearanceFrame grey = good;
  grey.stamp_s = 4.0;
  cv::cvtColor(good.image_bgr, grey.image_bgr, cv::COLOR_BGR2GRAY);
  learner->learn(grey);
  const cv::Mat grey_cost = learner->predict(grey);
  EXPECT_EQ(cv::countNonZero(grey_cost), 0);
  EXPECT_EQ(grey_cost.size(), cv::Size(320, 240));

  AppearanceFrame wrong_camera = good;
  wrong_camera.stamp_s = 5.0;
  wrong_camera.camera.width = 640;
  learner->learn(wrong_camera);
  EXPECT_EQ(cv::countNonZero(learner->predict(wrong_camera)), 0);

  AppearanceFrame empty;
  learner->learn(empty);
  EXPECT_TRUE(learner->predict(empty).empty());

  const PyramidLearnerStats after = learner->stats();
  EXPECT_EQ(after.frames_learned, before.frames_learned);
  EXPECT_EQ(after.frames_skipped_no_plane, before.frames_skipped_no_plane + 2);
  EXPECT_EQ(after.frames_skipped_one_colour, before.frames_skipped_one_colour + 1);
  EXPECT_EQ(after.frames_skipped_bad_image, before.frames_skipped_bad_image + 3);

  // NaN points and mis-sized supervision are ignored, not fatal.
  AppearanceFrame nan_points = good;
  nan_points.stamp_s = 6.0;
  nan_points.points_camera = cv::Mat(240, 320, CV_32FC3, cv::Scalar::all(std::nan("")));
  learner->learn(nan_points);
  EXPECT_GT(cv::countNonZero(learner->predict(nan_points)), 0);
  AppearanceFrame bad_labels = good;
  bad_labels.stamp_s = 7.0;
  bad_labels.label_cost = cv::Mat::zeros(10, 10, CV_8UC1);
  learner->learn(bad_labels);
  EXPECT_EQ(learner->stats().frames_bad_supervision, 1u);
  EXPECT_EQ(learner->stats().frames_learned, before.frames_learned + 2);
}

TEST(PyramidLearner, CreateErrorsNameTheProblem) {
  PyramidLearnerConfig c;
  c.features = PyramidFeatureKind::kCnn;
  c.model_path = std::string(kNoPyramidModel);
  auto no_model = PyramidLearner::create(c);
  ASSERT_FALSE(no_model.ok());
  EXPECT_NE(no_model.error().message.find("n.model_path"), std::string::npos);
  c.model_path = "/nonexistent/model.pb";
  EXPECT_FALSE(PyramidLearner::create(c).ok());
  PyramidLearnerConfig bad;
  bad.learning_rate = -1.0;
  auto b = PyramidLearner::create(bad);
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.error().message.find("n.learning_rate"), std::string::npos);
  PyramidModel model;
  model.cnn = initialCnnWeights(CnnArchitecture{}, 1);
  model.pyramid.band_height_m = 2.5;
  PyramidLearnerConfig cnn;
  cnn.features = PyramidFeatureKind::kCnn;
  auto by_name = makePyramidLearner("n-rbf", PyramidLearnerConfig{});
  ASSERT_TRUE(by_name.ok());
  EXPECT_EQ((*by_name)->name(), "n-rbf");
  PyramidLearnerConfig none;
  none.model_path = std::string(kNoPyramidModel);
  EXPECT_FALSE(makePyramidLearner("n-cnn", none).ok());  // no CNN weights
  EXPECT_FALSE(makePyramidLearner("h", PyramidLearnerConfig{}).ok());
  auto mismatch = PyramidLearner::create(cnn, model);
  ASSERT_FALSE(mismatch.ok());
  EXPECT_NE(mismatch.error().message.find("band_height_m"), std::string::npos);
}

TEST(PyramidLearner, LoadsTheShippedModelWhenNoneIsNamed) {
  auto shipped = loadPyramidModel(defaultPyramidModelPath());
  ASSERT_TRUE(shipped.ok()) << shipped.error().message;
  EXPECT_TRUE(shipped->cnn.has_value());
  EXPECT_TRUE(shipped->rbf.has_value());
  for (PyramidFeatureKind kind : {PyramidFeatureKind::kCnn, PyramidFeatureKind::kRbf}) {
    PyramidLearnerConfig c;
    c.features = kind;
    auto learner = PyramidLearner::create(c);
    ASSERT_TRUE(learner.ok()) << learner.error().message;
    // Trained default weights: costs from the first frame on.
    EXPECT_TRUE((*learner)->ready());
  }
  PyramidLearnerConfig online;
  online.features = PyramidFeatureKind::kRbf;
  online.model_path = std::string(kNoPyramidModel);
  auto learner = PyramidLearner::create(online);
  ASSERT_TRUE(learner.ok()) << learner.error().message;
  EXPECT_FALSE((*learner)->ready()) << "without a model n-rbf first learns its centres";
}

}  // namespace
}  // namespace farsight::appearance::pyramid

namespace farsight::appearance::pyramid {
namespace {

TEST(PyramidLearnerConfig, ReadsYamlKeysAndNamesBadOnes) {
  auto reader = config::ConfigReader::fromString(
      "features: rbf\npyramid: {band_height_m: 1.25, scale_count: 30}\nrbf: {centre_count: 60}\n"
      "learning_rate: 0.01\npropagate_labels: false\n");
  ASSERT_TRUE(reader.ok());
  PyramidLearnerConfig c;
  readPyramidLearnerConfig(*reader, c);
  ASSERT_TRUE(reader->finish().ok()) << reader->finish().error().message;
  EXPECT_EQ(c.features, PyramidFeatureKind::kRbf);
  EXPECT_EQ(c.pyramid.band_height_m, 1.25);
  EXPECT_EQ(c.pyramid.scale_count, 30);
  EXPECT_EQ(c.rbf.centre_count, 60);
  EXPECT_EQ(c.learning_rate, 0.01);
  EXPECT_FALSE(c.propagate_labels);

  auto bad = config::ConfigReader::fromString("features: sift\nlearning_rat: 1\nweight_decay: -1\n");
  ASSERT_TRUE(bad.ok());
  PyramidLearnerConfig d;
  readPyramidLearnerConfig(*bad, d);
  const Status s = bad->finish();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("features"), std::string::npos);
  EXPECT_NE(s.error().message.find("learning_rat"), std::string::npos);
  EXPECT_NE(s.error().message.find("weight_decay"), std::string::npos);
}

}  // namespace
}  // namespace farsight::appearance::pyramid
