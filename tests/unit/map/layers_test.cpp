// The layers on their own: H eq. 5-8, the stereo grid's confidence rule
// with its decay, latest-wins patches, expiry, and re-indexing into the map
// grid.

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "services/map/core/cell_layers.hpp"
#include "tests/unit/map/map_test_util.hpp"

namespace farsight::map {
namespace {

using test::geometryCell;
using test::uniformPatch;

TEST(StereoConfidenceTest, FollowsHEquations5To8) {
  const double fov = 60.0 * std::numbers::pi / 180.0, p = 0.5;
  // On the axis G = 1, so confidence = 1 / U(r).
  EXPECT_DOUBLE_EQ(stereoConfidence(0.0, 2.0, fov, p), 1.0);          // U(2) = 1: the peak
  EXPECT_DOUBLE_EQ(stereoConfidence(0.0, 1.0, fov, p), 1.0 / 4.0);    // (3 - 1)^2
  EXPECT_DOUBLE_EQ(stereoConfidence(0.0, 3.0, fov, p), 1.0 / 4.0);    // (3 - 1)^2
  EXPECT_DOUBLE_EQ(stereoConfidence(0.0, 5.0, fov, p), 1.0 / 16.0);   // (5 - 1)^2
  // At a lateral offset equal to the FOV width F(r): G = exp(-1).
  const double width = 2.0 * (4.0 - p) * std::tan(fov / 2.0);
  EXPECT_NEAR(stereoConfidence(width, 4.0, fov, p), std::exp(-1.0) / 9.0, 1e-12);
  EXPECT_DOUBLE_EQ(stereoConfidence(-1.3, 4.0, fov, p), stereoConfidence(1.3, 4.0, fov, p));
  EXPECT_LT(stereoConfidence(1.0, 4.0, fov, p), stereoConfidence(0.5, 4.0, fov, p));
  EXPECT_EQ(stereoConfidence(0.0, 0.4, fov, p), 0.0);  // before the FOV starts
}

class StereoLayerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    LayerConfig config;
    config.decay.confidence_half_life_s = 10.0;
    ASSERT_TRUE(layer_.initialize(config).ok());
  }
  StereoLayer layer_;
};

TEST_F(StereoLayerTest, UpdateOverwritesOnlyWithConfidenceAtLeastTheStoredOne) {
  auto stats = layer_.addFrame({0.0, {geometryCell(1, 1, 100, 0.6f, 0.05f)}});
  EXPECT_EQ(stats.applied, 1u);
  // Lower confidence, same instant: kept.
  stats = layer_.addFrame({0.0, {geometryCell(1, 1, 255, 0.5f)}});
  EXPECT_EQ(stats.kept, 1u);
  EXPECT_EQ(layer_.cell({1, 1})->cost, 100);
  // Equal confidence overwrites (H: "equal to or greater than").
  stats = layer_.addFrame({0.0, {geometryCell(1, 1, 150, 0.6f, 0.3f)}});
  EXPECT_EQ(stats.applied, 1u);
  EXPECT_EQ(layer_.cell({1, 1})->cost, 150);
  EXPECT_FLOAT_EQ(layer_.cell({1, 1})->height_variation_m, 0.3f);
  // Higher overwrites; lethal cost sets the lethal flag.
  layer_.addFrame({0.0, {geometryCell(1, 1, 255, 0.9f)}});
  EXPECT_EQ(layer_.cell({1, 1})->cost, 255);
  EXPECT_TRUE(layer_.cell({1, 1})->lethal);
  EXPECT_FLOAT_EQ(layer_.cell({1, 1})->confidence, 0.9f);
  EXPECT_EQ(layer_.knownCellCount(), 1u);
}

TEST_F(StereoLayerTest, StoredConfidenceHalvesEveryHalfLife) {
  layer_.addFrame({0.0, {geometryCell(0, 0, 100, 0.8f)}});
  EXPECT_NEAR(layer_.decayedConfidence(*layer_.cell({0, 0}), 10.0), 0.4, 1e-7);  // stored as float
  EXPECT_NEAR(layer_.decayedConfidence(*layer_.cell({0, 0}), 20.0), 0.2, 1e-7);
  // At t = 5 the stored 0.8 counts as 0.566: a 0.5 update is kept ...
  EXPECT_EQ(layer_.addFrame({5.0, {geometryCell(0, 0, 25, 0.5f)}}).kept, 1u);
  // ... at t = 10 it counts as 0.4: the 0.5 update wins.
  EXPECT_EQ(layer_.addFrame({10.0, {geometryCell(0, 0, 25, 0.5f)}}).applied, 1u);
  EXPECT_EQ(layer_.cell({0, 0})->cost, 25);
  EXPECT_DOUBLE_EQ(layer_.cell({0, 0})->stamp_s, 10.0);
}

TEST_F(StereoLayerTest, RejectsNonFiniteOrOutOfRangeCells) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  auto stats = layer_.addFrame({1.0,
                                {geometryCell(0, 0, 100, nan), geometryCell(0, 1, 100, 1.5f),
                                 geometryCell(0, 2, 100, -0.1f), geometryCell(0, 3, 100, 0.5f, nan),
                                 geometryCell(0, 4, 100, 0.5f)}});
  EXPECT_EQ(stats.rejected, 4u);
  EXPECT_EQ(stats.applied, 1u);
  EXPECT_EQ(layer_.knownCellCount(), 1u);
  EXPECT_NE(layer_.cell({0, 4}), nullptr);
}

TEST(LayerConfigTest, ValidateNamesTheField) {
  LayerConfig c;
  c.decay.max_age_s = -1.0;
  auto st = c.validate("layers.stereo");
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().message.rfind("layers.stereo.max_age_s:", 0), 0u) << st.error().message;
  c = {};
  c.tile_size_cells = 48;
  EXPECT_FALSE(c.validate("x").ok());
  StereoLayer layer;
  EXPECT_FALSE(layer.initialize(c).ok());
}

TEST(CostPatchLayerTest, LatestKnownValueWinsAndUnknownEntriesLeaveCellsAlone) {
  AppearanceLayer layer;
  ASSERT_TRUE(layer.initialize({}).ok());
  ASSERT_TRUE(layer.addPatch(uniformPatch({0, 0}, 3, 2, 150, 1.0)).ok());
  // A newer patch overwrites regardless of its cost; its unknown entries do not.
  CostPatch newer = uniformPatch({1, 0}, 3, 1, 25, 2.0);
  newer.flags[2] = 0;  // cell (3, 0) unknown in this patch
  auto written = layer.addPatch(newer);
  ASSERT_TRUE(written.ok());
  EXPECT_EQ(*written, 2u);
  EXPECT_EQ(layer.cell({0, 0})->cost, 150);
  EXPECT_EQ(layer.cell({1, 0})->cost, 25);
  EXPECT_EQ(layer.cell({2, 0})->cost, 25);
  EXPECT_EQ(layer.cell({3, 0}), nullptr);
  EXPECT_EQ(layer.cell({2, 1})->cost, 150);
  EXPECT_EQ(layer.knownCellCount(), 6u);
  // Lethal flag.
  ASSERT_TRUE(layer.addPatch(uniformPatch({5, 5}, 1, 1, 200, 3.0, kPatchKnown | kPatchLethal)).ok());
  EXPECT_TRUE(layer.cell({5, 5})->lethal);
}

TEST(CostPatchLayerTest, InconsistentPatchIsAnErrorAndWritesNothing) {
  SlipLayer layer;
  ASSERT_TRUE(layer.initialize({}).ok());
  CostPatch bad = uniformPatch({0, 0}, 3, 3, 100, 0.0);
  bad.flags.pop_back();
  auto r = layer.addPatch(bad);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("width * height"), std::string::npos) << r.error().message;
  EXPECT_EQ(layer.knownCellCount(), 0u);
  bad = uniformPatch({0, 0}, 1, 1, 100, 0.0);
  bad.width = -1;
  EXPECT_FALSE(layer.addPatch(bad).ok());
}

TEST(GridLayerTest, CellsOlderThanMaxAgeRevertToUnknownAndFreeTheirTiles) {
  LipLayer layer;
  LayerConfig config;
  config.decay.max_age_s = 10.0;
  ASSERT_TRUE(layer.initialize(config).ok());
  ASSERT_TRUE(layer.addPatch(uniformPatch({0, 0}, 2, 1, 255, 0.0)).ok());
  ASSERT_TRUE(layer.addPatch(uniformPatch({200, 0}, 1, 1, 255, 8.0)).ok());
  CellBounds b;
  layer.updateBounds(9.0, b);  // nothing stale yet; reports the new cells
  EXPECT_EQ(b, (CellBounds{0, 0, 201, 1}));
  EXPECT_EQ(layer.knownCellCount(), 3u);
  const std::size_t bytes_two_tiles = layer.bytesUsed();
  b = {};
  layer.updateBounds(9.5, b);
  EXPECT_TRUE(b.empty());  // changes are reported once
  b = {};
  layer.updateBounds(10.5, b);  // cells of t = 0 are 10.5 s old
  EXPECT_EQ(b, (CellBounds{0, 0, 2, 1}));
  EXPECT_EQ(layer.cell({0, 0}), nullptr);
  EXPECT_EQ(layer.cell({1, 0}), nullptr);
  EXPECT_NE(layer.cell({200, 0}), nullptr);
  EXPECT_EQ(layer.knownCellCount(), 1u);
  EXPECT_LT(layer.bytesUsed(), bytes_two_tiles);  // the emptied tile is gone
  b = {};
  layer.updateBounds(18.5, b);
  EXPECT_EQ(layer.knownCellCount(), 0u);
  EXPECT_EQ(b, (CellBounds{200, 0, 201, 1}));
}

TEST(LethalDiscTest, MarksTheCellsWithinTheRadiusAndAlwaysTheOneUnderTheCentre) {
  const CostPatch disc = lethalDisc({1.05, -0.15}, 0.3, 0.2, 7.0);
  EXPECT_EQ(disc.stamp_s, 7.0);
  ASSERT_EQ(disc.width, 5);
  ASSERT_EQ(disc.height, 5);
  EXPECT_EQ(disc.origin, (CellIndex{3, -3}));
  int marked = 0;
  for (std::int32_t y = 0; y < disc.height; ++y) {
    for (std::int32_t x = 0; x < disc.width; ++x) {
      const auto i = static_cast<std::size_t>(y * disc.width + x);
      const CellIndex c{disc.origin.ix + x, disc.origin.iy + y};
      const double d = (grid::cellCenter(c, 0.2) - Eigen::Vector2d(1.05, -0.15)).norm();
      const bool in = d <= 0.3;
      EXPECT_EQ(disc.flags[i], in ? (kPatchKnown | kPatchLethal) : 0) << c.ix << "," << c.iy;
      EXPECT_EQ(disc.cost[i], in ? 255 : 0);
      marked += in ? 1 : 0;
    }
  }
  EXPECT_EQ(marked, 8);  // cells 4..6 x -2..0 round the centre (5, -1), less the far corner (6, 0) at 0.35 m
  const CostPatch dot = lethalDisc({1.05, -0.15}, 0.0, 0.2, 7.0);
  ASSERT_EQ(dot.width, 1);
  EXPECT_EQ(dot.origin, (CellIndex{5, -1}));
  EXPECT_EQ(dot.flags[0], kPatchKnown | kPatchLethal);
}

TEST(ToMapGridTest, MovesCellCentresAndReindexes) {
  GeometryFrame frame{3.0, {geometryCell(0, 0, 100, 0.5f), geometryCell(-1, 2, 150, 0.7f)}};
  // Identity, same resolution: unchanged.
  GeometryFrame same = toMapGrid(frame, 0.2, Eigen::Isometry2d::Identity(), 0.2);
  EXPECT_EQ(same.cells[0].cell, (CellIndex{0, 0}));
  EXPECT_EQ(same.cells[1].cell, (CellIndex{-1, 2}));
  EXPECT_DOUBLE_EQ(same.stamp_s, 3.0);
  // A quarter turn about the origin: centre (0.1, 0.1) -> (-0.1, 0.1);
  // (-0.1, 0.5) -> (-0.5, -0.1).
  const Eigen::Isometry2d rot(Eigen::Rotation2Dd(std::numbers::pi / 2));
  GeometryFrame turned = toMapGrid(frame, 0.2, rot, 0.2);
  EXPECT_EQ(turned.cells[0].cell, (CellIndex{-1, 0}));
  EXPECT_EQ(turned.cells[1].cell, (CellIndex{-3, -1}));
  EXPECT_EQ(turned.cells[1].cost, 150);
  // Translation by (1, 0) m at 0.5 m map cells: (0.1, 0.1) -> (1.1, 0.1) -> cell (2, 0).
  Eigen::Isometry2d shift = Eigen::Isometry2d::Identity();
  shift.translation() = Eigen::Vector2d(1.0, 0.0);
  EXPECT_EQ(toMapGrid(frame, 0.2, shift, 0.5).cells[0].cell, (CellIndex{2, 0}));
}

TEST(ToMapGridTest, ResamplesPatchesNearest) {
  CostPatch patch = uniformPatch({0, 0}, 2, 1, 100, 1.0);
  patch.cost[1] = 200;  // cell (1, 0)
  // Shift by one cell in +y: the same values one row up.
  Eigen::Isometry2d shift = Eigen::Isometry2d::Identity();
  shift.translation() = Eigen::Vector2d(0.0, 0.2);
  auto moved = toMapGrid(patch, 0.2, shift, 0.2);
  ASSERT_TRUE(moved.ok());
  // The box of the moved corners includes the far edge's cell; entries
  // outside the patch stay unknown.
  ASSERT_GE(moved->width, 2);
  ASSERT_GE(moved->height, 1);
  EXPECT_EQ(moved->origin, (CellIndex{0, 1}));
  EXPECT_EQ(moved->cost[0], 100);
  EXPECT_EQ(moved->cost[1], 200);
  EXPECT_EQ(moved->flags[0], kPatchKnown);
  std::size_t known = 0;
  for (auto f : moved->flags) known += (f & kPatchKnown) != 0;
  EXPECT_EQ(known, 2u);
  // Half resolution in the map: each 0.4 m map cell takes the source cell under its centre.
  auto coarse = toMapGrid(uniformPatch({0, 0}, 4, 4, 150, 1.0), 0.2, Eigen::Isometry2d::Identity(), 0.4);
  ASSERT_TRUE(coarse.ok());
  EXPECT_EQ(coarse->origin, (CellIndex{0, 0}));
  std::size_t coarse_known = 0;
  for (auto f : coarse->flags) coarse_known += (f & kPatchKnown) != 0;
  EXPECT_EQ(coarse_known, 4u);
}

}  // namespace
}  // namespace farsight::map
