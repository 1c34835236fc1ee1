// H's eight features and J's voxel features on analytic clouds with
// closed-form answers: a flat plane, a 0.5 m box, a plane tilted 20 deg, a
// sparse penetrable bush (and a solid box it is compared with), a wall.
// Clouds are regular lattices kept 1 cm or more away from cell and voxel-layer
// boundaries, seen from a camera at (0, 0.1, 1) m; the ground plane is z = 0
// and the control point the odom origin, so voxel layer 10 is [-0.05, 0.05) m
// and layer 10 + k is centred on k * 0.1 m.

#include <cmath>
#include <map>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "services/geometry/core/geometry_frame_processor.hpp"

namespace farsight::geometry {
namespace {

using Points = std::vector<Eigen::Vector3f>;
const Eigen::Vector3f kCamera(0.0f, 0.1f, 1.0f);
constexpr double kDeg = std::numbers::pi / 180.0;

Eigen::Isometry3f cameraAt(const Eigen::Vector3f& origin) {
  Eigen::Isometry3f T = Eigen::Isometry3f::Identity();
  T.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // optical z along odom +x
  T.translation() = origin;
  return T;
}

GeometryFrameInput frameOf(const Points& points, std::optional<GroundPlane> plane = GroundPlane{}) {
  GeometryFrameInput in;
  in.points_odom = points;
  in.T_odom_camera = cameraAt(kCamera);
  in.ground_plane_odom = plane;
  return in;
}

GeometryFrameOutput run(const Points& points, GeometryConfig config = {},
                        std::optional<GroundPlane> plane = GroundPlane{}) {
  auto processor = GeometryFrameProcessor::create(config);
  EXPECT_TRUE(processor.ok());
  GeometryFrameOutput out;
  EXPECT_TRUE(processor->process(frameOf(points, plane), out).ok());
  return out;
}

std::map<std::pair<int, int>, CellRecord> byCell(const GeometryFrameOutput& out) {
  std::map<std::pair<int, int>, CellRecord> m;
  for (const CellRecord& r : out.cells) m[{r.cell.ix, r.cell.iy}] = r;
  return m;
}

// Sum over points of range / 1 m: H feature 3 by its definition, for one cell.
double rangeSum(const Points& points, int ix, int iy, float min_height_m = -1e9f) {
  double s = 0.0;
  for (const auto& p : points) {
    const auto c = grid::cellOf(p.x(), p.y(), 0.2);
    if (c.ix == ix && c.iy == iy && p.z() >= min_height_m) s += (p - kCamera).norm();
  }
  return s;
}

// x0 + 0.02 i + 0.01 for i < nx: 10 values per 0.2 m cell, none on a boundary.
std::vector<float> lattice(float from, float to) {
  std::vector<float> v;
  for (float x = from + 0.01f; x < to; x += 0.02f) v.push_back(x);
  return v;
}

Points flatPlane(float x0, float x1, float y0, float y1) {
  Points p;
  for (float x : lattice(x0, x1))
    for (float y : lattice(y0, y1)) p.emplace_back(x, y, 0.0f);
  return p;
}

TEST(CellFeatures, FlatPlane) {
  const Points points = flatPlane(1.0f, 5.0f, -1.0f, 1.0f);
  const auto out = run(points);
  ASSERT_EQ(out.cells.size(), 200u);  // 20 x 10 cells of 10 x 10 points
  EXPECT_EQ(out.plane_source, PlaneSource::kGiven);
  EXPECT_EQ(out.counters.points_binned, points.size());
  for (const CellRecord& r : out.cells) {
    ASSERT_EQ(r.point_count, 100u);
    const auto& f = r.features;
    EXPECT_NEAR(f[kHeightVariation], 0.0f, 1e-6);
    EXPECT_NEAR(f[kSlope], 0.0f, 1e-3);
    EXPECT_NEAR(f[kPointCount], rangeSum(points, r.cell.ix, r.cell.iy), 1e-3);
    EXPECT_EQ(f[kPointCountAboveGround], 0.0f);
    // Every ray ends on the ground and passes above the cells before it.
    EXPECT_EQ(r.pass_count, 0u);
    EXPECT_FLOAT_EQ(f[kDensity], 1.0f);
    EXPECT_EQ(f[kMeanZ], 0.0f);
    EXPECT_EQ(f[kStdZ], 0.0f);
    EXPECT_EQ(f[kNgp], 0.0f);
    // Nothing above the ground voxel was hit.
    const auto& v = r.voxel_features;
    EXPECT_EQ(v[kRhoMax], 0.0f);
    EXPECT_EQ(v[kRhoSecond], 0.0f);
    EXPECT_EQ(v[kHeightRhoMax], 0.0f);
    EXPECT_EQ(v[kHeightRhoSecond], 0.0f);
    EXPECT_GT(r.confidence, 0.0f);
    EXPECT_LE(r.confidence, 1.0f);
  }
}

TEST(CellFeatures, HalfMetreBox) {
  // Ground in front of a box filling x in [3.0, 3.6), y in [-0.2, 0.4): its
  // front face at x = 3.001 (z on a 2.5 cm lattice from 1.25 cm to 48.75 cm)
  // and its top at z = 0.5.
  Points points = flatPlane(1.0f, 3.0f, -1.0f, 1.0f);
  for (float y : lattice(-0.2f, 0.4f))
    for (int j = 0; j < 20; ++j) points.emplace_back(3.001f, y, 0.0125f + 0.025f * j);
  for (float x : lattice(3.0f, 3.6f))
    for (float y : lattice(-0.2f, 0.4f)) points.emplace_back(x, y, 0.5f);
  // The cloud is exact: a 5 mm inlier band keeps the top's front rows
  // (1 and 3 cm behind the face) out of the face's RANSAC plane.
  GeometryConfig config;
  config.slope.inlier_threshold_m = 0.005;
  const auto cells = byCell(run(points, config));
  for (int iy = -1; iy <= 1; ++iy) {
    // Behind the front face: all of it 0.5 m above the ground.
    for (int ix = 16; ix <= 17; ++ix) {
      const CellRecord& r = cells.at({ix, iy});
      const auto& f = r.features;
      EXPECT_EQ(r.point_count, 100u);
      EXPECT_NEAR(f[kHeightVariation], 0.0f, 1e-6);
      EXPECT_NEAR(f[kSlope], 0.0f, 1e-3);
      EXPECT_NEAR(f[kPointCountAboveGround], f[kPointCount], 1e-3);
      EXPECT_FLOAT_EQ(f[kDensity], 1.0f);  // rays to the far top pass above the near top
      EXPECT_NEAR(f[kMeanZ], 0.5f, 1e-6);
      EXPECT_NEAR(f[kStdZ], 0.0f, 1e-5);
      EXPECT_FLOAT_EQ(f[kNgp], 100.0f);
      EXPECT_EQ(r.voxel_features[kRhoMax], 0.0f);  // the top is the column's ground voxel
    }
    // The front cells: 200 face points (160 of them >= 10 cm) and 100 top points.
    const CellRecord& r = cells.at({15, iy});
    const auto& f = r.features;
    EXPECT_EQ(r.point_count, 300u);
    EXPECT_NEAR(f[kHeightVariation], 0.5f - 0.0125f, 1e-6);
    EXPECT_NEAR(f[kSlope], 90.0f, 0.01);  // the face has most of the points
    EXPECT_NEAR(f[kPointCountAboveGround], rangeSum(points, 15, iy, 0.1f), 1e-2);
    EXPECT_FLOAT_EQ(f[kDensity], 1.0f);
    double sum = 100 * 0.5, sum2 = 100 * 0.25;
    for (int j = 4; j < 20; ++j) {
      const double z = 0.0125 + 0.025 * j;
      sum += 10 * z;
      sum2 += 10 * z * z;
    }
    const double mean = sum / 260.0;
    EXPECT_NEAR(f[kMeanZ], mean, 1e-5);
    EXPECT_NEAR(f[kStdZ], std::sqrt(sum2 / 260.0 - mean * mean), 1e-5);
    EXPECT_NEAR(f[kNgp], 100.0 * 260.0 / 300.0, 1e-4);
    // Voxels: ground = layer 10 (two face rows); layers 11-14 hold four face
    // rows each, every ray ending there and none passing: density 1.
    const auto& v = r.voxel_features;
    EXPECT_FLOAT_EQ(v[kRhoMax], 1.0f);
    EXPECT_FLOAT_EQ(v[kRhoSecond], 1.0f);
    EXPECT_NEAR(v[kHeightRhoMax], 0.1f, 1e-6);
    EXPECT_NEAR(v[kHeightRhoSecond], 0.2f, 1e-6);
    EXPECT_FLOAT_EQ(v[kPassesRhoMax], 40.0f);
  }
}

TEST(CellFeatures, PlaneTiltedTwentyDegrees) {
  const float t = static_cast<float>(std::tan(20.0 * kDeg));
  Points points;
  for (float x : lattice(2.0f, 4.0f))
    for (float y : lattice(-0.6f, 0.6f)) points.emplace_back(x, y, t * (x - 2.0f));
  // Features against the tilted plane itself: nothing is above the ground.
  const GroundPlane tilted{Eigen::Vector3f(-std::sin(20.0f * static_cast<float>(kDeg)), 0.0f,
                                           std::cos(20.0f * static_cast<float>(kDeg))),
                           2.0f * std::sin(20.0f * static_cast<float>(kDeg))};
  const auto out = run(points, {}, tilted);
  ASSERT_EQ(out.cells.size(), 60u);  // rows iy = -3 .. 2
  for (const CellRecord& r : out.cells) {
    const auto& f = r.features;
    EXPECT_NEAR(f[kSlope], 20.0f, 0.01);
    EXPECT_NEAR(f[kHeightVariation], t * 0.18f, 1e-5);  // x spans 0.18 m within a cell
    // The outermost rows are crossed by no ray to another cell. Rays to the
    // rows beyond an inner row cross into them inside a cell, skimming the
    // ramp below that cell's top (on its far, higher side): a few passes.
    if (r.cell.iy == -3 || r.cell.iy == 2) {
      EXPECT_FLOAT_EQ(f[kDensity], 1.0f);
    } else {
      EXPECT_GE(f[kDensity], 0.95f);
    }
    EXPECT_EQ(f[kNgp], 0.0f);
    EXPECT_EQ(f[kMeanZ], 0.0f);
  }
  // Against flat ground: the cells from x = 3 m up are wholly above 10 cm,
  // with MeanZ the ramp's mean height over the cell.
  const auto flat = byCell(run(points));
  for (int ix = 15; ix < 20; ++ix) {
    const auto& f = flat.at({ix, 0}).features;
    EXPECT_FLOAT_EQ(f[kNgp], 100.0f);
    EXPECT_NEAR(f[kMeanZ], t * (0.2f * ix + 0.1f - 2.0f), 1e-5);
    EXPECT_NEAR(f[kStdZ], t * 0.02f * std::sqrt((100.0f - 1.0f) / 12.0f), 1e-5);  // 10 evenly spaced x
  }
}

// A sight line along y = 0.1 (the camera's y), so every ray stays in row iy = 0.
// In the cell x in [2.0, 2.2): 3 ground points at (2.1, 0.1, 0) and `above`
// points at (2.1, 0.1, top_m); 12 ground points far behind at (4.1, 0.1, 0)
// whose rays cross that cell at heights 0.463 .. 0.512 m (layer 15).
Points sightLine(float top_m, int above) {
  Points p;
  for (int i = 0; i < above; ++i) p.emplace_back(2.1f, 0.1f, top_m);
  for (int i = 0; i < 3; ++i) p.emplace_back(2.1f, 0.1f, 0.0f);
  for (int i = 0; i < 12; ++i) p.emplace_back(4.1f, 0.1f, 0.0f);
  return p;
}

TEST(CellFeatures, SparsePenetrableBush) {
  // A bush: 5 leaves at 0.5 m and its top at 0.7 m; the far rays pass
  // through it, more than pass_margin_m below its top.
  Points points = sightLine(0.5f, 5);
  points.emplace_back(2.1f, 0.1f, 0.7f);
  const auto cells = byCell(run(points));
  const CellRecord& r = cells.at({10, 0});
  const auto& f = r.features;
  EXPECT_EQ(r.point_count, 9u);
  EXPECT_EQ(r.pass_count, 12u);
  EXPECT_FLOAT_EQ(f[kDensity], 9.0f / 21.0f);
  EXPECT_NEAR(f[kHeightVariation], 0.7f, 1e-6);
  EXPECT_EQ(f[kSlope], 0.0f);  // all on one vertical line: no plane
  const double r_leaf = std::hypot(2.1, 0.5), r_top = std::hypot(2.1, 0.3), r_ground = std::hypot(2.1, 1.0);
  EXPECT_NEAR(f[kPointCount], 5 * r_leaf + r_top + 3 * r_ground, 1e-4);
  EXPECT_NEAR(f[kPointCountAboveGround], 5 * r_leaf + r_top, 1e-4);
  const double mean = (5 * 0.5 + 0.7) / 6.0;
  EXPECT_NEAR(f[kMeanZ], mean, 1e-6);
  EXPECT_NEAR(f[kStdZ], std::sqrt((5 * 0.25 + 0.49) / 6.0 - mean * mean), 1e-5);
  EXPECT_NEAR(f[kNgp], 100.0 * 6.0 / 9.0, 1e-4);
  // J: ground voxel layer 10 (3 hits, 3 passes). Above it the rays cross
  // only layer 15 (the leaves: 5 hits, 5 + 12 passes) and layer 17 (the top:
  // 1 hit, 1 pass).
  const auto& v = r.voxel_features;
  EXPECT_FLOAT_EQ(v[kRhoMax], 1.0f);
  EXPECT_NEAR(v[kHeightRhoMax], 0.7f, 1e-6);
  EXPECT_FLOAT_EQ(v[kPassesRhoMax], 1.0f);
  EXPECT_FLOAT_EQ(v[kRhoSecond], 5.0f / 17.0f);
  EXPECT_NEAR(v[kHeightRhoSecond], 0.5f, 1e-6);
  // The far ground cell is solid: density 1.
  EXPECT_FLOAT_EQ(cells.at({20, 0}).features[kDensity], 1.0f);

  // H's literal infinite columns count the same crossings here.
  GeometryConfig infinite;
  infinite.pass_through = PassThroughRule::kInfiniteColumn;
  EXPECT_FLOAT_EQ(byCell(run(points, infinite)).at({10, 0}).features[kDensity], 9.0f / 21.0f);
}

TEST(CellFeatures, SolidBoxSeenOverIsNotPenetrable) {
  // The same sight line with a 0.4 m block: the far rays pass above it.
  const Points points = sightLine(0.4f, 5);
  const CellRecord box = byCell(run(points)).at({10, 0});
  EXPECT_EQ(box.pass_count, 0u);
  EXPECT_FLOAT_EQ(box.features[kDensity], 1.0f);
  EXPECT_FLOAT_EQ(box.voxel_features[kRhoMax], 1.0f);  // layer 14: 5 hits, 5 passes
  EXPECT_NEAR(box.voxel_features[kHeightRhoMax], 0.4f, 1e-6);
  EXPECT_EQ(box.voxel_features[kRhoSecond], 0.0f);  // layer 15: the far rays, no hit
  // H's infinite columns make it look like the bush.
  GeometryConfig infinite;
  infinite.pass_through = PassThroughRule::kInfiniteColumn;
  const CellRecord literal = byCell(run(points, infinite)).at({10, 0});
  EXPECT_EQ(literal.pass_count, 12u);
  EXPECT_FLOAT_EQ(literal.features[kDensity], 8.0f / 20.0f);
  // So does the rule without its noise margin when the rays graze the top:
  // a 0.48 m block under rays at 0.463 m and up.
  GeometryConfig no_margin;
  no_margin.pass_margin_m = 0.0;
  EXPECT_EQ(byCell(run(sightLine(0.48f, 5), no_margin)).at({10, 0}).pass_count, 12u);
  EXPECT_EQ(byCell(run(sightLine(0.48f, 5))).at({10, 0}).pass_count, 0u);
}

TEST(CellFeatures, Wall) {
  // A wall at x = 3.001 m, y in [-1, 1), z on a 2.5 cm lattice from 1.25 cm to 1.4875 m.
  Points points;
  for (float y : lattice(-1.0f, 1.0f))
    for (int j = 0; j < 60; ++j) points.emplace_back(3.001f, y, 0.0125f + 0.025f * j);
  const auto out = run(points);
  ASSERT_EQ(out.cells.size(), 10u);
  for (const CellRecord& r : out.cells) {
    const auto& f = r.features;
    EXPECT_EQ(r.cell.ix, 15);
    EXPECT_EQ(r.point_count, 600u);
    EXPECT_NEAR(f[kHeightVariation], 1.475f, 1e-5);
    EXPECT_NEAR(f[kSlope], 90.0f, 0.01);
    EXPECT_FLOAT_EQ(f[kDensity], 1.0f);
    EXPECT_NEAR(f[kNgp], 100.0 * 56.0 / 60.0, 1e-4);  // z >= 0.1 from j = 4
    EXPECT_NEAR(f[kMeanZ], 0.0125 + 0.025 * 31.5, 1e-5);
    EXPECT_NEAR(f[kStdZ], 0.025 * std::sqrt((56.0 * 56.0 - 1.0) / 12.0), 1e-4);
    EXPECT_NEAR(f[kPointCountAboveGround], rangeSum(points, 15, r.cell.iy, 0.1f), 0.05);
    // Every wall voxel is hit by every ray through it; layers 11-24 have 4 rows x 10 points.
    const auto& v = r.voxel_features;
    EXPECT_FLOAT_EQ(v[kRhoMax], 1.0f);
    EXPECT_FLOAT_EQ(v[kRhoSecond], 1.0f);
    EXPECT_NEAR(v[kHeightRhoMax], 0.1f, 1e-6);
    EXPECT_NEAR(v[kHeightRhoSecond], 0.2f, 1e-6);
    EXPECT_FLOAT_EQ(v[kPassesRhoMax], 40.0f);
  }
}

}  // namespace
}  // namespace farsight::geometry
