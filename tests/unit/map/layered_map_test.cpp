// LayeredMap: the nav2 call order, every case of the H §II.C merge, slip /
// LiP by max, stale cells, the OccupancyGrid / Nav2 windows and the
// changed-tile output.

#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/grid/cost.hpp"
#include "services/map/core/layered_map.hpp"
#include "services/map/core/proto/map_snapshot.pb.h"
#include "tests/unit/map/map_test_util.hpp"

namespace farsight::map {
namespace {

using test::geometryCell;
using test::uniformPatch;

// Records every call into a shared log; reports fixed bounds; writes its
// cost where the master is still unknown, so the test can see what the
// master held when it ran.
class RecordingLayer final : public Layer {
 public:
  RecordingLayer(std::string name, std::vector<std::string>& log, CellBounds report, std::uint8_t cost)
      : name_(std::move(name)), log_(log), report_(report), cost_(cost) {}
  std::string_view name() const override { return name_; }
  Status initialize(const LayerConfig&) override {
    log_.push_back(name_ + ".initialize");
    return okStatus();
  }
  void updateBounds(double now_s, CellBounds& bounds) override {
    log_.push_back(name_ + ".updateBounds@" + std::to_string(static_cast<int>(now_s)));
    bounds.include(report_);
  }
  void updateCosts(MasterGrid& master, const CellBounds& bounds) override {
    log_.push_back(name_ + ".updateCosts");
    seen_bounds = bounds;
    MergedCell& m = master.at({bounds.min_ix, bounds.min_iy});
    saw_unknown = !m.known;
    if (!m.known) {
      m.known = true;
      m.cost = cost_;
    }
  }
  std::size_t knownCellCount() const override { return 0; }
  std::size_t bytesUsed() const override { return 0; }
  void clear() override {}
  void writeSnapshot(proto::LayerSnapshot&) const override {}
  Status readSnapshot(const proto::LayerSnapshot&) override { return okStatus(); }

  CellBounds seen_bounds;
  bool saw_unknown = false;

 private:
  std::string name_;
  std::vector<std::string>& log_;
  CellBounds report_;
  std::uint8_t cost_;
};

TEST(LayeredMapTest, CallsUpdateBoundsOfAllLayersThenUpdateCostsOfAllInOrder) {
  std::vector<std::string> log;
  std::vector<std::unique_ptr<Layer>> layers;
  layers.push_back(std::make_unique<RecordingLayer>("a", log, CellBounds{0, 0, 2, 2}, 10));
  layers.push_back(std::make_unique<RecordingLayer>("b", log, CellBounds{5, 5, 6, 7}, 20));
  layers.push_back(std::make_unique<RecordingLayer>("c", log, CellBounds{}, 30));
  auto map = LayeredMap::create({}, std::move(layers));
  ASSERT_TRUE(map.ok()) << map.error().message;
  EXPECT_EQ(log, (std::vector<std::string>{"a.initialize", "b.initialize", "c.initialize"}));
  log.clear();

  const CellBounds updated = map->update(4.0);
  EXPECT_EQ(log, (std::vector<std::string>{"a.updateBounds@4", "b.updateBounds@4", "c.updateBounds@4", "a.updateCosts",
                                           "b.updateCosts", "c.updateCosts"}));
  // Every layer's updateCosts sees the union of all bounds.
  EXPECT_EQ(updated, (CellBounds{0, 0, 6, 7}));
  for (const auto& l : map->layers()) EXPECT_EQ(static_cast<const RecordingLayer&>(*l).seen_bounds, updated);
  // The master was reset before the first layer, and later layers see what
  // earlier ones wrote.
  const auto& a = static_cast<const RecordingLayer&>(*map->layers()[0]);
  const auto& b = static_cast<const RecordingLayer&>(*map->layers()[1]);
  EXPECT_TRUE(a.saw_unknown);
  EXPECT_FALSE(b.saw_unknown);
  EXPECT_EQ(map->cell({0, 0}).cost, 10);

  // The next update resets the master inside the bounds again: layer a
  // again finds the cell unknown, though it wrote it last time.
  log.clear();
  map->update(5.0);
  EXPECT_TRUE(a.saw_unknown);
  EXPECT_EQ(log.size(), 6u);
  EXPECT_EQ(log[3], "a.updateCosts");
}

class MergeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    LayeredMapConfig config;
    config.height_variation_threshold_m = 0.1;
    config.stereo_decay = {};
    config.appearance_decay = {};
    auto m = LayeredMap::create(config);
    ASSERT_TRUE(m.ok());
    map_ = std::make_unique<LayeredMap>(std::move(*m));
  }
  void stereo(int ix, int iy, std::uint8_t cost, float hv, bool lethal = false) {
    ASSERT_TRUE(map_->addGeometry({1.0, {geometryCell(ix, iy, cost, 0.5f, hv, lethal)}}).ok());
  }
  void appearance(int ix, int iy, std::uint8_t cost, std::uint8_t flags = kPatchKnown) {
    ASSERT_TRUE(map_->addAppearance(uniformPatch({ix, iy}, 1, 1, cost, 1.0, flags)).ok());
  }
  std::unique_ptr<LayeredMap> map_;
};

TEST_F(MergeTest, AppearanceRaisesStereoWhereHeightVariationIsAboveTheThresholdAndItIsHigher) {
  stereo(0, 0, 100, 0.3f);
  appearance(0, 0, 150);
  map_->update(1.0);
  const MergedCell& m = map_->cell({0, 0});
  EXPECT_TRUE(m.known);
  EXPECT_EQ(m.cost, 150);
  EXPECT_EQ(m.source, CellSource::kAppearance);
  EXPECT_TRUE(m.stereo_known);
}

TEST_F(MergeTest, StereoStaysWhereAppearanceIsLower) {
  stereo(0, 0, 150, 0.3f);
  appearance(0, 0, 100);
  map_->update(1.0);
  EXPECT_EQ(map_->cell({0, 0}).cost, 150);
  EXPECT_EQ(map_->cell({0, 0}).source, CellSource::kStereo);
}

TEST_F(MergeTest, StereoStaysWhereHeightVariationIsAtOrBelowTheThreshold) {
  // Flat ground that stereo saw well: a higher colour cost (a shadow, say)
  // must not turn it into an obstacle (H §II.C).
  stereo(0, 0, 25, 0.05f);
  appearance(0, 0, 255);
  stereo(1, 0, 25, 0.1f);  // exactly at the threshold: not above
  appearance(1, 0, 255);
  map_->update(1.0);
  EXPECT_EQ(map_->cell({0, 0}).cost, 25);
  EXPECT_FALSE(map_->cell({0, 0}).lethal);
  EXPECT_EQ(map_->cell({1, 0}).cost, 25);
}

TEST_F(MergeTest, AppearanceBeyondStereoAndStereoWithoutAppearanceAreTakenAsTheyAre) {
  appearance(10, 10, 150);  // beyond stereo range: stereo does not know it
  stereo(2, 2, 100, 0.5f);  // no colour data there
  map_->update(1.0);
  EXPECT_EQ(map_->cell({10, 10}).cost, 150);
  EXPECT_EQ(map_->cell({10, 10}).source, CellSource::kAppearance);
  EXPECT_FALSE(map_->cell({10, 10}).stereo_known);
  EXPECT_EQ(map_->cell({2, 2}).cost, 100);
  EXPECT_EQ(map_->cell({2, 2}).source, CellSource::kStereo);
}

TEST_F(MergeTest, UnknownWhereNoLayerKnowsTheCell) {
  stereo(0, 0, 100, 0.5f);
  appearance(0, 0, 100, 0);  // an entry without the known flag says nothing
  map_->update(1.0);
  EXPECT_FALSE(map_->cell({1, 0}).known);
  EXPECT_FALSE(map_->cell({-50, 300}).known);
  EXPECT_EQ(map_->cell({-50, 300}).source, CellSource::kNone);
}

TEST_F(MergeTest, LethalFlagsSurviveTheMerge) {
  stereo(0, 0, 150, 0.5f, /*lethal=*/true);  // lethal below 255 (lowered threshold after a bump)
  appearance(0, 0, 200);
  map_->update(1.0);
  EXPECT_EQ(map_->cell({0, 0}).cost, 200);
  EXPECT_TRUE(map_->cell({0, 0}).lethal);
}

TEST_F(MergeTest, SlipAndLipCombineByMax) {
  stereo(0, 0, 100, 0.0f);
  stereo(1, 0, 100, 0.0f);
  ASSERT_TRUE(map_->addSlip(uniformPatch({0, 0}, 1, 1, 150, 1.0)).ok());  // raises
  ASSERT_TRUE(map_->addSlip(uniformPatch({1, 0}, 1, 1, 25, 1.0)).ok());   // lower: no effect
  ASSERT_TRUE(map_->addLip(uniformPatch({5, 5}, 1, 1, 255, 1.0, kPatchKnown | kPatchLethal)).ok());  // unseen hazard
  ASSERT_TRUE(map_->addLip(uniformPatch({0, 0}, 1, 1, 120, 1.0)).ok());  // below slip's 150
  map_->update(1.0);
  EXPECT_EQ(map_->cell({0, 0}).cost, 150);
  EXPECT_EQ(map_->cell({0, 0}).source, CellSource::kSlip);
  EXPECT_EQ(map_->cell({1, 0}).cost, 100);
  EXPECT_EQ(map_->cell({1, 0}).source, CellSource::kStereo);
  EXPECT_TRUE(map_->cell({5, 5}).known);
  EXPECT_TRUE(map_->cell({5, 5}).lethal);
  EXPECT_EQ(map_->cell({5, 5}).source, CellSource::kLip);
}

TEST(LayeredMapDecayTest, ExpiredAppearanceRevertsToUnknownAndStereoShowsThrough) {
  LayeredMapConfig config;
  config.appearance_decay.max_age_s = 10.0;
  auto map = LayeredMap::create(config);
  ASSERT_TRUE(map.ok());
  ASSERT_TRUE(map->addGeometry({0.0, {geometryCell(0, 0, 100, 0.5f, 0.5f)}}).ok());
  ASSERT_TRUE(map->addAppearance(uniformPatch({0, 0}, 2, 1, 200, 0.0)).ok());
  map->update(0.0);
  EXPECT_EQ(map->cell({0, 0}).cost, 200);
  EXPECT_EQ(map->cell({1, 0}).cost, 200);
  map->update(10.5);
  EXPECT_EQ(map->cell({0, 0}).cost, 100);  // stereo's, kept forever
  EXPECT_FALSE(map->cell({1, 0}).known);   // appearance only: forgotten
  EXPECT_EQ(map->appearance()->knownCellCount(), 0u);
  // Clearing a layer takes its cells out of the merge at the next update.
  map->stereo()->clear();
  map->update(11.0);
  EXPECT_FALSE(map->cell({0, 0}).known);
  EXPECT_TRUE(map->knownBounds().empty());
}

TEST(LayeredMapOutputTest, WindowsFollowTheOccupancyGridAndNav2Conventions) {
  auto map = LayeredMap::create({});
  ASSERT_TRUE(map.ok());
  ASSERT_TRUE(map->addGeometry({0.0,
                                {geometryCell(0, 0, 0, 0.5f), geometryCell(1, 0, 100, 0.5f),
                                 geometryCell(0, 1, 255, 0.5f), geometryCell(-1, -1, 150, 0.5f, 0.0f, true)}})
                  .ok());
  map->update(0.0);
  const CellBounds window{-1, -1, 2, 2};  // 3 x 3, data[0] at (-1, -1)
  const auto occ = map->occupancyGrid(window);
  const auto nav2 = map->nav2Costmap(window);
  ASSERT_EQ(occ.size(), 9u);
  auto at = [&](int ix, int iy) { return static_cast<std::size_t>((iy + 1) * 3 + (ix + 1)); };
  EXPECT_EQ(occ[at(0, 0)], 0);
  EXPECT_EQ(occ[at(1, 0)], grid::toOccupancy(100, true, false));
  EXPECT_EQ(occ[at(0, 1)], 100);
  EXPECT_EQ(occ[at(-1, -1)], 100);  // lethal flag
  EXPECT_EQ(occ[at(1, 1)], -1);
  EXPECT_EQ(nav2[at(0, 0)], grid::kNav2Free);
  EXPECT_EQ(nav2[at(1, 0)], grid::toNav2Cost(100, true, false));
  EXPECT_EQ(nav2[at(0, 1)], grid::kNav2Lethal);
  EXPECT_EQ(nav2[at(-1, -1)], grid::kNav2Lethal);
  EXPECT_EQ(nav2[at(1, 1)], grid::kNav2Unknown);
  const Eigen::Vector2d origin = map->windowOrigin(window);
  EXPECT_DOUBLE_EQ(origin.x(), -0.2);
  EXPECT_DOUBLE_EQ(origin.y(), -0.2);
  EXPECT_EQ(map->knownBounds(), window);
}

TEST(LayeredMapOutputTest, ChangedTilesAreThoseWhosePublishedCellsChanged) {
  LayeredMapConfig config;
  config.tile_size_cells = 16;
  config.stereo_decay = {5.0, 0.0};
  auto map = LayeredMap::create(config);
  ASSERT_TRUE(map.ok());
  EXPECT_TRUE(map->takeChangedTiles().empty());
  ASSERT_TRUE(map->addGeometry({0.0, {geometryCell(1, 1, 100, 0.5f), geometryCell(20, 1, 150, 0.5f)}}).ok());
  map->update(0.0);
  auto tiles = map->takeChangedTiles();
  ASSERT_EQ(tiles.size(), 2u);
  EXPECT_EQ(tiles[0].origin, (CellIndex{0, 0}));
  EXPECT_EQ(tiles[1].origin, (CellIndex{16, 0}));
  EXPECT_EQ(tiles[0].width, 16);
  EXPECT_EQ(tiles[0].cost[1 * 16 + 1], 100);
  EXPECT_EQ(tiles[0].flags[1 * 16 + 1], kPatchKnown);
  EXPECT_EQ(tiles[0].flags[0], 0);
  EXPECT_TRUE(map->takeChangedTiles().empty());  // taken

  // Re-stating the same value changes nothing published.
  ASSERT_TRUE(map->addGeometry({1.0, {geometryCell(1, 1, 100, 0.5f)}}).ok());
  map->update(1.0);
  EXPECT_TRUE(map->takeChangedTiles().empty());

  // A change in the second tile only.
  ASSERT_TRUE(map->addGeometry({2.0, {geometryCell(20, 1, 255, 0.9f)}}).ok());
  map->update(2.0);
  tiles = map->takeChangedTiles();
  ASSERT_EQ(tiles.size(), 1u);
  EXPECT_EQ(tiles[0].origin, (CellIndex{16, 0}));
  EXPECT_EQ(tiles[0].flags[1 * 16 + 4], kPatchKnown | kPatchLethal);

  // Expiry empties the first tile (cell (1, 1) last seen at 1.0): it goes
  // out all unknown and its memory is released.
  const std::size_t bytes = map->bytesUsed();
  map->update(6.5);
  tiles = map->takeChangedTiles();
  ASSERT_EQ(tiles.size(), 1u);
  EXPECT_EQ(tiles[0].origin, (CellIndex{0, 0}));
  for (auto f : tiles[0].flags) EXPECT_EQ(f, 0);
  EXPECT_LT(map->bytesUsed(), bytes);
  EXPECT_TRUE(map->cell({20, 1}).known);
}

TEST(LayeredMapTest, MissingLayersAndBadConfigAreErrors) {
  std::vector<std::unique_ptr<Layer>> only_stereo;
  only_stereo.push_back(std::make_unique<StereoLayer>());
  auto map = LayeredMap::create({}, std::move(only_stereo));
  ASSERT_TRUE(map.ok());
  EXPECT_FALSE(map->addAppearance(uniformPatch({0, 0}, 1, 1, 100, 0.0)).ok());
  EXPECT_EQ(map->appearance(), nullptr);
  EXPECT_NE(map->stereo(), nullptr);
  LayeredMapConfig bad;
  bad.resolution_m = 0.0;
  auto r = LayeredMap::create(bad);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, "layers.resolution_m: must be > 0");
}

TEST(LayeredMapTest, SnapshotRoundTripRestoresEveryLayer) {
  auto map = LayeredMap::create({});
  ASSERT_TRUE(map.ok());
  ASSERT_TRUE(map->addGeometry({3.0, {geometryCell(-70, 5, 150, 0.75f, 0.4f, true)}}).ok());
  ASSERT_TRUE(map->addAppearance(uniformPatch({100, -3}, 2, 2, 200, 4.0)).ok());
  ASSERT_TRUE(map->addSlip(uniformPatch({0, 0}, 1, 1, 120, 5.0)).ok());
  ASSERT_TRUE(map->addLip(uniformPatch({1, 0}, 1, 1, 255, 6.0, kPatchKnown | kPatchLethal)).ok());
  map->update(6.0);
  proto::MapSnapshot snapshot;
  map->writeSnapshot(snapshot);
  snapshot.set_stamp_s(6.0);
  auto restored = LayeredMap::fromSnapshot(snapshot, {});
  ASSERT_TRUE(restored.ok()) << restored.error().message;
  const StereoCell* s = restored->stereo()->cell({-70, 5});
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->cost, 150);
  EXPECT_TRUE(s->lethal);
  EXPECT_FLOAT_EQ(s->confidence, 0.75f);
  EXPECT_FLOAT_EQ(s->height_variation_m, 0.4f);
  EXPECT_DOUBLE_EQ(s->stamp_s, 3.0);
  EXPECT_EQ(restored->appearance()->knownCellCount(), 4u);
  EXPECT_EQ(restored->cell({101, -2}).cost, 200);
  EXPECT_EQ(restored->cell({0, 0}).cost, 120);
  EXPECT_TRUE(restored->cell({1, 0}).lethal);
  EXPECT_EQ(restored->knownBounds(), map->knownBounds());
  // The restored master goes out as changed tiles.
  EXPECT_FALSE(restored->takeChangedTiles().empty());
  // A different grid resolution is refused.
  LayeredMapConfig other;
  other.resolution_m = 0.1;
  EXPECT_FALSE(LayeredMap::fromSnapshot(snapshot, other).ok());
  // Inconsistent arrays are refused.
  snapshot.mutable_layers(0)->mutable_tiles(0)->add_offsets(3);
  EXPECT_FALSE(LayeredMap::fromSnapshot(snapshot, {}).ok());
}

}  // namespace
}  // namespace farsight::map
