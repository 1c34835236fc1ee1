// The H learners (colour-predicted geometry and the direct colour -> cost
// baseline, H §II.B) against closed-form bins, and the near-range geometry
// that feeds them offline (cells of a flat ground and a wall seen by a level
// camera), and the Table II mean absolute difference.

#include <cmath>
#include <limits>
#include <memory>

#include <gtest/gtest.h>

#include "services/appearance/core/evaluation.hpp"
#include "services/appearance/core/histogram_learner.hpp"
#include "tools/offline/near_range_geometry.hpp"
#include "services/geometry/core/cell_record.hpp"
#include "tests/unit/appearance/synthetic_scene.hpp"

namespace farsight::appearance {
namespace {

using offline::NearRangeGeometry;
using offline::NearRangeGeometryConfig;
using offline::NearRangeGeometryResult;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// A model whose cost is a sharp step in feature 0 at 0.5 (identity
// standardiser): ~25 below, ~255 above; the other features are ignored.
std::shared_ptr<const learn::MlpModel> stepModel() {
  auto m = std::make_shared<learn::MlpModel>();
  for (int i = 0; i < 8; ++i) m->input_names.push_back("f" + std::to_string(i));
  m->class_names = {"low", "intermediate", "high", "lethal"};
  m->standardizer = *learn::Standardizer::fromMoments(Eigen::VectorXd::Zero(8), Eigen::VectorXd::Ones(8));
  m->mlp = *learn::Mlp::create(8, 1, 4);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(learn::Mlp::weightCount(8, 1, 4));
  w(0) = 40.0;   // W1 (8 x 1): z = tanh(40 (x0 - 0.5))
  w(8) = -20.0;  // b1
  w(9) = -20.0;  // W2 (1 x 4): low falls with z, lethal rises; intermediate and high stay off
  w(12) = 20.0;
  w(14) = -30.0;  // b2: low 0, intermediate -30, high -30, lethal 0
  w(15) = -30.0;
  EXPECT_TRUE(m->mlp.setWeights(w).ok());
  m->class_costs = {25, 100, 150, 255};
  return m;
}

std::unique_ptr<HistogramLearner> makeH(HistogramLearner::Mode mode, double min_rate = 0.0, int min_samples = 3) {
  HistogramLearnerConfig c;
  c.min_rate = min_rate;
  c.min_samples = min_samples;
  auto made = HistogramLearner::create(c, mode, stepModel());
  EXPECT_TRUE(made.ok());
  return std::move(*made);
}

// One pixel of colour bgr; predict() of a 1x1 frame.
std::uint8_t predictColour(HistogramLearner& h, cv::Vec3b bgr) {
  AppearanceFrame f;
  f.image_bgr = cv::Mat(1, 1, CV_8UC3, cv::Scalar(bgr[0], bgr[1], bgr[2]));
  return h.predict(f).at<std::uint8_t>(0, 0);
}

TEST(HistogramLearner, BinsByNormalisedRedGreenAndIntensity) {
  auto h = makeH(HistogramLearner::Mode::kDirectCost);
  // Grey: r = g = 1/3 -> bin 21 of 64 each; intensity sum 300 of 765 -> 6 of 16.
  EXPECT_EQ(h->binOf(100, 100, 100), (6 * 64 + 21) * 64 + 21);
  // Pure red at full intensity: r = 1 -> clamped to bin 63, g = 0; sum 255 -> intensity bin 5.
  EXPECT_EQ(h->binOf(0, 0, 255), (5 * 64 + 0) * 64 + 63);
  EXPECT_EQ(h->binOf(0, 0, 0), -1);  // black has no chromaticity
  // Same chromaticity, other intensity: another bin.
  EXPECT_NE(h->binOf(50, 50, 50), h->binOf(200, 200, 200));
}

TEST(HistogramLearner, RunningMeanAndVarianceAreHEquations1To3) {
  auto h = makeH(HistogramLearner::Mode::kPredictedGeometry, /*min_rate=*/0.0, /*min_samples=*/1);
  const float xs[] = {0.1f, 0.2f, 0.6f, 0.9f};
  float f[8] = {};
  for (float x : xs) {
    f[0] = x;
    f[3] = 2.0f * x;
    ASSERT_TRUE(h->update(60, 100, 150, f, 25));
  }
  const auto m = h->binMoments(h->binOf(60, 100, 150));
  EXPECT_EQ(m.count, 4);
  EXPECT_NEAR(m.mean[0], 0.45, 1e-6);
  EXPECT_NEAR(m.mean[3], 0.9, 1e-6);
  // Population variance (H eq. 3: 1/N).
  const double var = (0.35 * 0.35 + 0.25 * 0.25 + 0.15 * 0.15 + 0.45 * 0.45) / 4.0;
  EXPECT_NEAR(m.stddev[0], std::sqrt(var), 1e-6);
  EXPECT_NEAR(m.stddev[3], 2.0 * std::sqrt(var), 1e-6);
  // A sample without features (NaN) is unusable for h.
  f[0] = kNaN;
  EXPECT_FALSE(h->update(60, 100, 150, f, 25));
  EXPECT_FALSE(h->update(0, 0, 0, xs, 25));  // black
}

TEST(HistogramLearner, PredictedGeometryKeepsTheStepThatDirectCostAverages) {
  // H §II.B: three obstacle measurements (feature above the MLP's threshold)
  // and one ground measurement of one colour. Direct: the mean cost,
  // (3 * 255 + 25) / 4 = 197.5. Predicted geometry: the mean feature 0.75 is
  // above the threshold, so the MLP says lethal.
  auto h = makeH(HistogramLearner::Mode::kPredictedGeometry);
  auto direct = makeH(HistogramLearner::Mode::kDirectCost);
  const cv::Vec3b colour{50, 140, 60};
  float obstacle[8] = {1.0f}, ground[8] = {0.0f};
  for (HistogramLearner* l : {h.get(), direct.get()}) {
    EXPECT_EQ(predictColour(*l, colour), kNoPrediction);
    for (int i = 0; i < 3; ++i) l->update(colour[0], colour[1], colour[2], obstacle, 255);
    l->update(colour[0], colour[1], colour[2], ground, 25);
  }
  EXPECT_EQ(predictColour(*direct, colour), 198);
  EXPECT_GE(predictColour(*h, colour), 254);
  // Other colours stay unpredicted.
  EXPECT_EQ(predictColour(*h, cv::Vec3b{200, 20, 20}), kNoPrediction);
  h->reset();
  EXPECT_EQ(predictColour(*h, colour), kNoPrediction);
}

TEST(HistogramLearner, UpdateRateFloorForgetsOldLight) {
  // min_rate 0.5: after the first sample the mean moves half way each time.
  auto direct = makeH(HistogramLearner::Mode::kDirectCost, /*min_rate=*/0.5, /*min_samples=*/1);
  for (int i = 0; i < 20; ++i) direct->update(60, 100, 150, nullptr, 25);
  for (int i = 0; i < 10; ++i) direct->update(60, 100, 150, nullptr, 255);
  EXPECT_GE(predictColour(*direct, cv::Vec3b{60, 100, 150}), 254);
}

TEST(HistogramLearner, LearnIgnoresFramesWithoutFeaturesOrLabels) {
  auto h = makeH(HistogramLearner::Mode::kPredictedGeometry, 0.0, 1);
  AppearanceFrame f = test::twoColourFrame(80, 40, 1);
  h->learn(f);  // no cell_features: h cannot learn
  EXPECT_EQ(h->populatedBins(), 0u);
  f.cell_features = cv::Mat(f.image_bgr.size(), CV_32FC(8), cv::Scalar::all(0.0));
  f.label_cost = cv::Mat();
  h->learn(f);
  EXPECT_EQ(h->populatedBins(), 0u);
  f.label_cost = cv::Mat(3, 3, CV_8U, cv::Scalar(25));  // wrong size
  h->learn(f);
  EXPECT_EQ(h->populatedBins(), 0u);
}

// A level camera 1 m above flat ground (160 x 120, f = 200 px: the ground is
// in view from 3.4 m) that sees a wall 0.6 m high and 1 m wide, 6 m ahead,
// centred (rows 73-92).
AppearanceFrame groundAndWall() {
  AppearanceFrame f;
  f.camera = test::smallCamera();
  f.ground = test::levelGround(1.0);
  f.image_bgr = cv::Mat(f.camera.height, f.camera.width, CV_8UC3, cv::Scalar(60, 100, 150));
  f.points_camera = cv::Mat(f.camera.height, f.camera.width, CV_32FC3, cv::Scalar::all(kNaN));
  for (int v = 0; v < f.camera.height; ++v) {
    for (int u = 0; u < f.camera.width; ++u) {
      const double dy = (v - f.camera.cy) / f.camera.fy, dx = (u - f.camera.cx) / f.camera.fx;
      if (dy <= 0.0) continue;  // sky
      const double wall_y = 6.0 * dy, wall_x = 6.0 * dx;
      if (wall_y >= 0.4 && wall_y <= 1.0 && std::abs(wall_x) <= 0.5) {
        f.points_camera.at<cv::Vec3f>(v, u) = cv::Vec3f(static_cast<float>(wall_x), static_cast<float>(wall_y), 6.0f);
        f.image_bgr.at<cv::Vec3b>(v, u) = cv::Vec3b(50, 140, 60);
        continue;
      }
      const double z = 1.0 / dy;
      f.points_camera.at<cv::Vec3f>(v, u) =
          cv::Vec3f(static_cast<float>(dx * z), 1.0f, static_cast<float>(z));
    }
  }
  return f;
}

NearRangeGeometry makeGeometry(double near_range_m) {
  NearRangeGeometryConfig c;
  c.near_range_m = near_range_m;
  auto g = NearRangeGeometry::create(c);  // the shipped geometry MLP
  EXPECT_TRUE(g.ok()) << (g.ok() ? "" : g.error().message);
  return std::move(*g);
}

const float* featuresAt(const NearRangeGeometryResult& r, int v, int u) {
  return r.cell_features.ptr<float>(v) + 8 * u;
}

TEST(NearRangeGeometry, CellsOfFlatGroundAndAWall) {
  NearRangeGeometry geometry = makeGeometry(12.0);
  const AppearanceFrame frame = groundAndWall();
  const NearRangeGeometryResult r = geometry.compute(frame);
  ASSERT_EQ(r.skip_reason, "");
  EXPECT_GT(r.cells, 20);
  // Ground 4 m ahead and 1.2 m to the left (v = 110, u = 20).
  const float* g = featuresAt(r, 110, 20);
  ASSERT_TRUE(std::isfinite(g[0]));
  EXPECT_LT(g[geometry::kHeightVariation], 1e-3f);
  EXPECT_EQ(g[geometry::kNgp], 0.0f);
  EXPECT_EQ(g[geometry::kMeanZ], 0.0f);
  EXPECT_LT(g[geometry::kSlope], 1.0f);
  // The wall's middle (v = 82, u = 80): its cell holds only wall points, 0-0.6 m high.
  const float* w = featuresAt(r, 82, 80);
  ASSERT_TRUE(std::isfinite(w[0]));
  EXPECT_NEAR(w[geometry::kHeightVariation], 0.6f, 0.05f);
  EXPECT_GT(w[geometry::kNgp], 50.0f);
  EXPECT_GT(w[geometry::kMeanZ], 0.2f);
  EXPECT_GT(w[geometry::kSlope], 60.0f);
  // Each pixel's cost is the model's cost of its cell's features.
  for (const auto& [v, u] : {std::pair{110, 20}, std::pair{82, 80}}) {
    Eigen::MatrixXf x(1, 8);
    for (int j = 0; j < 8; ++j) x(0, j) = featuresAt(r, v, u)[j];
    const auto cost = geometry.model().costs(x);
    ASSERT_TRUE(cost.ok());
    EXPECT_EQ(r.cost.at<std::uint8_t>(v, u), std::clamp(std::lround((*cost)(0)), 1L, 255L));
  }
  // The shipped MLP calls the wall not traversable and the flat ground traversable.
  EXPECT_GE(r.cost.at<std::uint8_t>(82, 80), kTraversableBelow);
  EXPECT_LT(r.cost.at<std::uint8_t>(110, 20), kTraversableBelow);
  // The sky has nothing.
  EXPECT_EQ(r.cost.at<std::uint8_t>(10, 10), 0);
  EXPECT_TRUE(std::isnan(featuresAt(r, 10, 10)[0]));
}

TEST(NearRangeGeometry, LongerFocalLengthsAreSubsampledToTheModelsPointDensity) {
  const AppearanceFrame frame = groundAndWall();  // f = 200 px
  NearRangeGeometryConfig c;
  c.reference_focal_px = 0.0;  // all points
  auto all = NearRangeGeometry::create(c);
  ASSERT_TRUE(all.ok());
  const NearRangeGeometryResult full = all->compute(frame);
  c.reference_focal_px = 100.0;  // a model trained at half this focal length: every 2nd pixel each way
  auto half = NearRangeGeometry::create(c);
  ASSERT_TRUE(half.ok());
  const NearRangeGeometryResult sampled = half->compute(frame);
  EXPECT_EQ(full.subsample, 1);
  EXPECT_EQ(sampled.subsample, 2);
  int even = 0;
  for (int v = 0; v < frame.points_camera.rows; v += 2) {
    for (int u = 0; u < frame.points_camera.cols; u += 2) {
      const cv::Vec3f p = frame.points_camera.at<cv::Vec3f>(v, u);
      even += std::isfinite(p[2]) && p[2] < 12.0f;
    }
  }
  EXPECT_EQ(sampled.near_points, even);
  EXPECT_LT(sampled.near_points, full.near_points / 3);
  // The wall's cell holds a quarter of the points; every near pixel still gets its cell's cost.
  const float* w_full = featuresAt(full, 82, 80);
  const float* w_sampled = featuresAt(sampled, 82, 80);
  EXPECT_NEAR(w_sampled[geometry::kHeightVariation], w_full[geometry::kHeightVariation], 0.05f);
  EXPECT_GT(sampled.cost.at<std::uint8_t>(82, 80), 0);
  EXPECT_GT(sampled.cost.at<std::uint8_t>(83, 81), 0);  // an odd pixel: not given to the geometry, still costed
  // Cells far off keep fewer than min_points_per_cell points now; most pixels keep a cost.
  EXPECT_GT(sampled.pixels, 0.6 * full.pixels) << sampled.pixels << " of " << full.pixels;
  EXPECT_GT(sampled.pixels, 2 * sampled.near_points);
  c.reference_focal_px = -1.0;
  EXPECT_FALSE(NearRangeGeometry::create(c).ok());
}

TEST(NearRangeGeometry, OnlyTheNearRangeAndOnlyWithAPlane) {
  NearRangeGeometry geometry = makeGeometry(5.0);
  AppearanceFrame frame = groundAndWall();
  NearRangeGeometryResult r = geometry.compute(frame);
  EXPECT_EQ(r.cost.at<std::uint8_t>(82, 80), 0);  // the wall is 6 m away
  EXPECT_GT(r.cost.at<std::uint8_t>(110, 20), 0);  // the ground at 4 m is not
  // NaN points are skipped; apply() puts the cells' supervision into the frame.
  frame.points_camera.at<cv::Vec3f>(110, 20) = cv::Vec3f(kNaN, 1.0f, kNaN);
  r = geometry.apply(frame);
  EXPECT_EQ(frame.label_cost.at<std::uint8_t>(110, 20), 0);
  EXPECT_GT(frame.label_cost.at<std::uint8_t>(111, 20), 0);
  EXPECT_EQ(frame.cell_features.type(), CV_32FC(8));
  EXPECT_EQ(cv::countNonZero(frame.label_cost), r.pixels);
  // Without a plane, or without points: no supervision, a reason, no error.
  frame.ground.valid = false;
  r = geometry.compute(frame);
  EXPECT_NE(r.skip_reason, "");
  EXPECT_EQ(cv::countNonZero(r.cost), 0);
  frame = groundAndWall();
  frame.points_camera = cv::Mat();
  r = geometry.compute(frame);
  EXPECT_NE(r.skip_reason, "");
  EXPECT_EQ(r.cost.size(), frame.image_bgr.size());
}

TEST(NearRangeGeometry, FeedsTheHLearnerEndToEnd) {
  // The wall is green, the ground brown: h learns green -> wall geometry -> not traversable.
  NearRangeGeometry geometry = makeGeometry(12.0);
  AppearanceFrame frame = groundAndWall();
  geometry.apply(frame);
  HistogramLearnerConfig c;
  auto h = HistogramLearner::create(c, HistogramLearner::Mode::kPredictedGeometry,
                                    std::shared_ptr<const learn::MlpModel>(&geometry.model(), [](const auto*) {}));
  ASSERT_TRUE(h.ok());
  (*h)->learn(frame);
  const cv::Mat cost = (*h)->predict(frame);
  EXPECT_GE(cost.at<std::uint8_t>(82, 80), kTraversableBelow);
  EXPECT_LT(cost.at<std::uint8_t>(110, 20), kTraversableBelow);
  // Colour alone decides: pixels without range (the sky, here of the ground's colour) get the ground's cost.
  EXPECT_EQ(cost.at<std::uint8_t>(10, 10), cost.at<std::uint8_t>(110, 20));
}

TEST(CostDifference, MeanAbsoluteDifferenceOverReferencePixels) {
  const cv::Mat reference = (cv::Mat_<std::uint8_t>(1, 5) << 25, 255, 0, 100, 150);
  const cv::Mat predicted = (cv::Mat_<std::uint8_t>(1, 5) << 35, 200, 99, 0, 150);
  CostDifference d;
  ASSERT_TRUE(addCostDifference(reference, predicted, {}, d).ok());
  EXPECT_EQ(d.samples, 3);  // no reference at 2, no prediction at 3
  EXPECT_DOUBLE_EQ(d.mean(), (10.0 + 55.0 + 0.0) / 3.0);
  const cv::Mat mask = (cv::Mat_<std::uint8_t>(1, 5) << 0, 1, 1, 1, 1);
  CostDifference masked;
  ASSERT_TRUE(addCostDifference(reference, predicted, mask, masked).ok());
  EXPECT_EQ(masked.samples, 2);
  EXPECT_FALSE(addCostDifference(reference, cv::Mat(1, 4, CV_8U), {}, d).ok());
  EXPECT_TRUE(std::isnan(CostDifference{}.mean()));
}

}  // namespace
}  // namespace farsight::appearance
