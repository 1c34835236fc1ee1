// World geometry and ground truth against closed-form answers.
#include <gtest/gtest.h>

#include <cmath>

#include "services/sim/core/camera.hpp"
#include "services/sim/core/world.hpp"
#include "tests/unit/sim/test_worlds.hpp"

namespace farsight::sim {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

std::shared_ptr<const World> build(const Scenario& s) {
  auto w = World::build(s);
  EXPECT_TRUE(w.ok()) << (w.ok() ? "" : w.error().message);
  return *w;
}

class sim_flat_plane_tilt : public ::testing::TestWithParam<double> {};

TEST_P(sim_flat_plane_tilt, RayRangeIsAnalytic) {
  // A camera h above flat ground, ray tilted θ below the horizon: r = h / sin θ.
  const auto w = build(test::flatWorld());
  const double tilt = GetParam() * kDeg;
  for (const double h : {0.5, 1.0, 1.6}) {
    for (const double yaw : {0.0, 0.7, -2.0}) {
      const Eigen::Vector3d o(1.3, -0.4, h);
      const Eigen::Vector3d d(std::cos(tilt) * std::cos(yaw), std::cos(tilt) * std::sin(yaw), -std::sin(tilt));
      const RayHit hit = w->castRay(o, d, 400.0);
      ASSERT_EQ(hit.kind, RayHit::Kind::Terrain);
      EXPECT_NEAR(hit.t, h / std::sin(tilt), 1e-6 * h / std::sin(tilt)) << "h=" << h << " yaw=" << yaw;
      EXPECT_NEAR(hit.normal_map.z(), 1.0, 1e-9);
    }
  }
}
INSTANTIATE_TEST_SUITE_P(Tilts, sim_flat_plane_tilt, ::testing::Values(2.0, 5.0, 15.0, 30.0, 60.0, 89.0));

TEST(sim_world, CameraPrincipalRayAtMountTiltHitsAnalyticRange) {
  // The 15° head tilt at ~1 m: the principal ray meets the ground at h / sin 15°.
  const auto w = build(test::flatWorld());
  const auto heads = makeHeadModels(CameraRigConfig{});
  for (const CameraModel& cam : heads) {
    const Eigen::Vector3d o = cam.T_base_camera.translation();
    const Eigen::Vector3d d = cam.T_base_camera.linear() * cam.pixelRay(cam.cx, cam.cy);
    const RayHit hit = w->castRay(o, d, 400.0);
    ASSERT_EQ(hit.kind, RayHit::Kind::Terrain);
    EXPECT_NEAR(hit.t, o.z() / std::sin(15.0 * kDeg), 1e-5);
  }
}

TEST(sim_world, TiltedPlaneRangeIsAnalytic) {
  // Ground z = tan(α)·x; horizontal ray at height h from x=0 hits at x = h / tan α... i.e.
  // along +x the ground rises to meet it at t = h / tan(α).
  const double alpha = 10.0 * kDeg;
  const auto w = build(test::flatWorld(TerrainType::Soil, 10.0, 0.0));
  const RayHit hit = w->castRay(Eigen::Vector3d(0.0, 0.0, 1.0), Eigen::Vector3d::UnitX(), 400.0);
  ASSERT_EQ(hit.kind, RayHit::Kind::Terrain);
  EXPECT_NEAR(hit.t, 1.0 / std::tan(alpha), 1e-5);
  EXPECT_NEAR(w->groundHeight(3.0, 5.0), 3.0 * std::tan(alpha), 1e-5);
  EXPECT_NEAR(w->groundTruth(3.0, 5.0).slope_deg, 10.0, 1e-3);
}

TEST(sim_world, SkyRayMisses) {
  const auto w = build(test::flatWorld());
  const RayHit hit = w->castRay(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 0, 0.1).normalized(), 400.0);
  EXPECT_EQ(hit.kind, RayHit::Kind::Sky);
}

TEST(sim_world, PrimitiveIntersectionsAreAnalytic) {
  Primitive sphere;
  sphere.shape = Primitive::Shape::Ellipsoid;
  sphere.center_map = Eigen::Vector3d(5, 0, 1);
  sphere.half_m = Eigen::Vector3d(0.5, 0.5, 0.5);
  sphere.updateBounds();
  double t;
  Eigen::Vector3d n;
  ASSERT_TRUE(sphere.intersect(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d::UnitX(), 0.0, 100.0, t, n));
  EXPECT_NEAR(t, 4.5, 1e-12);
  EXPECT_NEAR(n.x(), -1.0, 1e-12);
  Primitive cyl = sphere;
  cyl.shape = Primitive::Shape::Cylinder;  // axis z, r 0.5, half length 0.5
  ASSERT_TRUE(cyl.intersect(Eigen::Vector3d(5, 0, 5), -Eigen::Vector3d::UnitZ(), 0.0, 100.0, t, n));
  EXPECT_NEAR(t, 3.5, 1e-12);  // top cap at z = 1.5
  EXPECT_NEAR(n.z(), 1.0, 1e-12);
  Primitive box = sphere;
  box.shape = Primitive::Shape::Box;
  ASSERT_TRUE(box.intersect(Eigen::Vector3d(5, -3, 1.2), Eigen::Vector3d::UnitY(), 0.0, 100.0, t, n));
  EXPECT_NEAR(t, 2.5, 1e-12);
  EXPECT_TRUE(box.contains(Eigen::Vector3d(5.4, 0.4, 1.4)));
  EXPECT_FALSE(sphere.contains(Eigen::Vector3d(5.4, 0.4, 1.4)));
}

// Tall grass is a field of blades: rays end on blades at many depths inside
// the canopy and, looking down steeply, on the ground between them; never
// above the canopy, and the same ray always ends in the same place.
TEST(sim_world, TallGrassIsPenetrable) {
  Scenario s = test::flatWorld(TerrainType::Grass);
  Region grass;
  grass.terrain = TerrainType::TallGrass;
  grass.grass_height_m = 0.9;
  grass.shape.kind = Shape::Kind::Rect;
  grass.shape.center_map = {20.0, 0.0};
  grass.shape.size_m = {12.0, 12.0};
  s.regions = {grass};
  const auto w = build(s);
  int hits = 0, deep = 0, on_ground = 0;
  double sum_depth = 0.0, sum_depth2 = 0.0;
  for (int k = 0; k < 800; ++k) {
    // From 1.2 m up at x = 10 towards grass 2-6 m into the field; then,
    // steeply, from 1.5 m up just outside it to 0.5-1.3 m into it. 1 cm apart sideways.
    const bool steep = k >= 400;
    const int m = k % 400;
    const Eigen::Vector3d o(steep ? 13.8 : 10.0, -2.0 + 0.01 * m, steep ? 1.5 : 1.2);
    const Eigen::Vector3d target(steep ? 14.5 + 0.002 * m : 16.0 + 0.01 * m, -2.0 + 0.01 * m, 0.0);
    const Eigen::Vector3d d = (target - o).normalized();
    const RayHit hit = w->castRay(o, d, 100.0);
    ASSERT_EQ(hit.kind, RayHit::Kind::Terrain);
    const RayHit again = w->castRay(o, d, 100.0);
    ASSERT_EQ(hit.t, again.t);
    const Eigen::Vector3d& p = hit.point_map;
    const double ground = w->groundHeight(p.x(), p.y());
    ASSERT_LE(p.z(), w->surfaceHeight(p.x(), p.y()) + 1e-6) << "ray " << k;
    ASSERT_GE(p.z(), ground - 1e-6) << "ray " << k;
    ++hits;
    const double canopy = w->surfaceHeight(p.x(), p.y()) - ground;
    if (canopy > 0.3 && p.z() - ground < 0.5 * canopy) ++deep;
    if (p.z() - ground < 0.01) ++on_ground;
    // How far past the canopy's first surface the ray went, along the ray.
    const double depth = hit.t - (o.z() - w->surfaceHeight(p.x(), p.y())) / -d.z();
    sum_depth += depth;
    sum_depth2 += depth * depth;
  }
  const double mean = sum_depth / hits;
  const double spread = std::sqrt(std::max(0.0, sum_depth2 / hits - mean * mean));
  EXPECT_GT(deep, hits / 20) << "some rays reach the lower half of the canopy";
  EXPECT_GT(on_ground, 0) << "some reach the ground between the blades";
  EXPECT_GT(spread, 0.1) << "hits spread in depth [m]";
  // The ground truth is unchanged: tall grass is intermediate, not lethal.
  EXPECT_EQ(w->groundTruth(20.0, 0.0).cls, SemanticClass::TallGrass);
  EXPECT_LT(w->groundTruth(20.0, 0.0).geometric_cost, kCostLethal);
}

TEST(sim_world, GroundTruthClassesAndCosts) {
  Scenario s = test::flatWorld(TerrainType::Grass);
  Region mud;
  mud.terrain = TerrainType::Mud;
  mud.shape.kind = Shape::Kind::Circle;
  mud.shape.center_map = {10.0, 10.0};
  mud.shape.radius_m = 3.0;
  Region grass;
  grass.terrain = TerrainType::TallGrass;
  grass.grass_height_m = 1.0;
  grass.shape.kind = Shape::Kind::Rect;
  grass.shape.center_map = {20.0, -10.0};
  grass.shape.size_m = {6.0, 6.0};
  s.regions = {mud, grass};
  ObjectSpec bale;
  bale.type = ObjectType::HayBale;
  bale.position_map = {5.0, 0.0};
  bale.radius_m = 0.6;
  bale.length_m = 1.2;
  bale.yaw_deg = 90.0;
  s.objects = {bale};
  const auto w = build(s);
  EXPECT_EQ(w->groundTruth(0.0, 0.0).cls, SemanticClass::Grass);
  EXPECT_EQ(w->groundTruth(0.0, 0.0).cost, kCostLow);
  EXPECT_EQ(w->groundTruth(5.0, 0.3).cls, SemanticClass::HayBale);
  EXPECT_EQ(w->groundTruth(5.0, 0.3).cost, kCostLethal);
  EXPECT_EQ(w->groundTruth(5.0, 0.3).terrain, TerrainType::Grass);
  EXPECT_EQ(w->groundTruth(10.0, 10.0).cls, SemanticClass::Mud);
  EXPECT_EQ(w->groundTruth(10.0, 10.0).cost, kCostHigh);
  const GroundTruth tg = w->groundTruth(20.0, -10.0);
  EXPECT_EQ(tg.cls, SemanticClass::TallGrass);
  EXPECT_LT(tg.cost, kCostLethal);  // traversable...
  EXPECT_GT(w->surfaceHeight(20.0, -10.0), tg.height_m + 0.5);  // ...although it stands tall
  EXPECT_GT(tg.drag, 0.0);
  EXPECT_NEAR(tg.slip.slip(0.0), slipCurveFor(TerrainType::TallGrass).slip(0.0), 1e-12);

  // The cost grid: the bale's cells lethal, open cells low.
  const CostGrid g = w->groundTruthCostGrid({5.0, 0.0}, 4.0, 0.2);
  ASSERT_EQ(g.cost.rows, 20);
  auto cellOf = [&](double x, double y) {
    return g.cost.at<std::uint8_t>(static_cast<int>((y - g.origin_map.y()) / 0.2), static_cast<int>((x - g.origin_map.x()) / 0.2));
  };
  EXPECT_EQ(cellOf(5.0, 0.1), kCostLethal);
  EXPECT_EQ(cellOf(3.5, 0.1), kCostLow);
}

TEST(sim_world, SlopeCostsFollowThresholds) {
  EXPECT_EQ(build(test::flatWorld(TerrainType::Soil, 15.0))->groundTruth(5, 5).cost, kCostIntermediate);
  EXPECT_EQ(build(test::flatWorld(TerrainType::Soil, 25.0))->groundTruth(5, 5).cost, kCostHigh);
  EXPECT_EQ(build(test::flatWorld(TerrainType::Soil, 35.0))->groundTruth(5, 5).cost, kCostLethal);
}

TEST(sim_world, SlipCurvesAreMonotoneUphill) {
  for (int t = 0; t < kTerrainTypeCount; ++t) {
    const SlipCurve c = slipCurveFor(static_cast<TerrainType>(t));
    double prev = c.slip(0.0);
    EXPECT_NEAR(prev, c.base, 1e-12);
    for (double a = 1.0; a <= 40.0; a += 1.0) {
      EXPECT_GE(c.slip(a), prev);
      prev = c.slip(a);
    }
    EXPECT_LE(prev, 1.0);
  }
}

}  // namespace
}  // namespace farsight::sim
