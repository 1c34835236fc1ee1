// Ground plane on synthetic clouds with a known plane, 30 % outliers and
// obstacles; both methods must recover it within 1 deg and 2 cm.

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "services/stereo/core/ground_plane.hpp"

namespace farsight::stereo {
namespace {

constexpr float kDeg = static_cast<float>(std::numbers::pi / 180.0);

struct SyntheticWorld {
  Plane truth;
  std::vector<Eigen::Vector3f> points_base;
};

// Ground z = h + x tan(pitch) + y tan(roll) seen ahead of the robot, plus
// uniform outliers (30 % of all points) and three box obstacles standing on it.
SyntheticWorld makeWorld(float pitch_deg, float roll_deg, float height_m, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> ux(0.8f, 11.0f), uy(-4.0f, 4.0f), uz(-1.0f, 2.0f), unit(0.0f, 1.0f);
  std::normal_distribution<float> noise(0.0f, 0.01f);
  const float sx = std::tan(pitch_deg * kDeg);
  const float sy = std::tan(roll_deg * kDeg);
  auto groundZ = [&](float x, float y) { return height_m + sx * x + sy * y; };
  SyntheticWorld w;
  Eigen::Vector3f n(-sx, -sy, 1.0f);
  const float norm = n.norm();
  w.truth = Plane{n / norm, -height_m / norm};
  const int n_ground = 6000;
  const int n_obstacle = 1000;
  const int n_outlier = 3000;  // 30 % of 10000
  for (int i = 0; i < n_ground; ++i) {
    const float x = ux(rng), y = uy(rng);
    w.points_base.emplace_back(x, y, groundZ(x, y) + noise(rng));
  }
  const Eigen::Vector3f boxes[3] = {{3.0f, 1.0f, 0.6f}, {5.0f, -1.5f, 1.0f}, {7.5f, 0.5f, 0.4f}};  // x, y, height
  for (int i = 0; i < n_obstacle; ++i) {
    const auto& b = boxes[i % 3];
    // Front face of a 0.8 m wide box.
    const float y = b.y() + (unit(rng) - 0.5f) * 0.8f;
    const float x = b.x() + noise(rng);
    w.points_base.emplace_back(x, y, groundZ(x, y) + unit(rng) * b.z());
  }
  for (int i = 0; i < n_outlier; ++i) w.points_base.emplace_back(ux(rng), uy(rng), uz(rng));
  std::shuffle(w.points_base.begin(), w.points_base.end(), rng);
  return w;
}

class GroundPlaneMethodTest : public ::testing::TestWithParam<GroundPlaneMethod> {};

TEST_P(GroundPlaneMethodTest, RecoversKnownPlaneWithOutliersAndObstacles) {
  struct Case {
    float pitch_deg, roll_deg, height_m;
  };
  for (const Case c : {Case{0.0f, 0.0f, 0.0f}, Case{4.0f, -3.0f, 0.03f}, Case{-6.0f, 2.5f, -0.05f}}) {
    const SyntheticWorld world = makeWorld(c.pitch_deg, c.roll_deg, c.height_m, 7);
    GroundPlaneConfig config;
    config.method = GetParam();
    auto estimator = GroundPlaneEstimator::create(config);
    ASSERT_TRUE(estimator.ok()) << estimator.error().message;
    const GroundPlaneResult r = (*estimator)->estimate(world.points_base, 1.0);
    ASSERT_TRUE(r.valid) << "pitch " << c.pitch_deg << " roll " << c.roll_deg;
    const float angle_deg = std::acos(std::clamp(r.plane.normal_base.dot(world.truth.normal_base), -1.0f, 1.0f)) / kDeg;
    EXPECT_LT(angle_deg, 1.0f) << "pitch " << c.pitch_deg << " roll " << c.roll_deg;
    EXPECT_LT(std::abs(r.plane.offset_m - world.truth.offset_m), 0.02f) << "pitch " << c.pitch_deg;
    EXPECT_GT(r.plane.normal_base.z(), 0.0f);
    EXPECT_NEAR(r.plane.normal_base.norm(), 1.0f, 1e-5f);
    EXPECT_GT(r.inlier_count, 5000);
    EXPECT_GT(r.inlier_ratio, 0.5);
    EXPECT_LT(r.inlier_ratio, 0.8);
  }
}

TEST_P(GroundPlaneMethodTest, TooFewPointsIsInvalidAndLastGoodPlaneAges) {
  GroundPlaneConfig config;
  config.method = GetParam();
  auto estimator = GroundPlaneEstimator::create(config);
  ASSERT_TRUE(estimator.ok());
  const SyntheticWorld world = makeWorld(2.0f, 1.0f, 0.0f, 3);
  const GroundPlaneResult good = (*estimator)->estimate(world.points_base, 10.0);
  ASSERT_TRUE(good.valid);
  ASSERT_TRUE(good.last_good_plane.has_value());
  EXPECT_EQ(good.last_good_age_frames, 0);

  std::vector<Eigen::Vector3f> sparse(world.points_base.begin(), world.points_base.begin() + 50);
  const GroundPlaneResult bad = (*estimator)->estimate(sparse, 10.5);
  EXPECT_FALSE(bad.valid);
  ASSERT_TRUE(bad.last_good_plane.has_value());
  EXPECT_NEAR(bad.last_good_age_s, 0.5, 1e-9);
  EXPECT_EQ(bad.last_good_age_frames, 1);
  EXPECT_FLOAT_EQ(bad.last_good_plane->offset_m, good.plane.offset_m);

  const GroundPlaneResult empty = (*estimator)->estimate({}, 11.0);
  EXPECT_FALSE(empty.valid);
  EXPECT_EQ(empty.last_good_age_frames, 2);
  (*estimator)->reset();
  EXPECT_FALSE((*estimator)->estimate({}, 12.0).last_good_plane.has_value());
}

TEST_P(GroundPlaneMethodTest, Deterministic) {
  const SyntheticWorld world = makeWorld(3.0f, -2.0f, 0.02f, 11);
  GroundPlaneConfig config;
  config.method = GetParam();
  auto a = GroundPlaneEstimator::create(config);
  auto b = GroundPlaneEstimator::create(config);
  ASSERT_TRUE(a.ok() && b.ok());
  const auto ra = (*a)->estimate(world.points_base, 0.0);
  const auto rb = (*b)->estimate(world.points_base, 0.0);
  EXPECT_EQ(ra.inlier_count, rb.inlier_count);
  EXPECT_EQ(ra.plane.offset_m, rb.plane.offset_m);
  // The same frame again gives the same plane whatever came before.
  (void)(*a)->estimate(makeWorld(1.0f, 1.0f, 0.0f, 99).points_base, 1.0);
  const auto again = (*a)->estimate(world.points_base, 2.0);
  EXPECT_EQ(again.inlier_count, ra.inlier_count);
  EXPECT_EQ(again.plane.offset_m, ra.plane.offset_m);
}

INSTANTIATE_TEST_SUITE_P(Methods, GroundPlaneMethodTest,
                         ::testing::Values(GroundPlaneMethod::kRansacWedge, GroundPlaneMethod::kHough),
                         [](const ::testing::TestParamInfo<GroundPlaneMethod>& param_info) {
                           return param_info.param == GroundPlaneMethod::kHough ? std::string("Hough")
                                                                                 : std::string("RansacWedge");
                         });

TEST(GroundPlaneConfigTest, ValidateNamesField) {
  GroundPlaneConfig config;
  config.wedge.half_angle_deg = 0.0;
  auto r = GroundPlaneEstimator::create(config);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("wedge.half_angle_deg"), std::string::npos);
  config = {};
  config.hough.height_step_m = -1.0;
  r = GroundPlaneEstimator::create(config);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("hough.height_step_m"), std::string::npos);
}

TEST(GroundPlaneLeastSquaresTest, ExactPlaneAndDegenerateInput) {
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 10; ++i) {
    for (int j = 0; j < 10; ++j) pts.emplace_back(static_cast<float>(i), static_cast<float>(j), 0.5f);
  }
  auto plane = fitPlaneLeastSquares(pts);
  ASSERT_TRUE(plane.has_value());
  EXPECT_NEAR(plane->normal_base.z(), 1.0f, 1e-6f);
  EXPECT_NEAR(plane->offset_m, -0.5f, 1e-5f);
  std::vector<Eigen::Vector3f> line;
  for (int i = 0; i < 10; ++i) line.emplace_back(static_cast<float>(i), 0.0f, 0.0f);
  EXPECT_FALSE(fitPlaneLeastSquares(line).has_value());
}

}  // namespace
}  // namespace farsight::stereo
