// CellFusion: the range-weighted vote of each cell's views (high or not)
// with each side's mean, capped so that old views fade, and forgetting of
// cells unseen for long.

#include <gtest/gtest.h>

#include "services/appearance/core/cell_fusion.hpp"

namespace farsight::appearance {
namespace {

constexpr double kCell = 0.2;

CellFusionConfig enabled() {
  CellFusionConfig config;  // off by default
  config.enabled = true;
  return config;
}

std::vector<RasterCell> oneCell(std::uint8_t cost, grid::CellIndex index = {50, 0}) { return {{index, cost, 1}}; }

TEST(CellFusion, ScatterIsOutvotedAndNearViewsWeighMore) {
  CellFusion fusion(enabled());  // reference 10 m, max weight 10, high from 128
  const Eigen::Vector2d near(5.0, 0.0);   // cell (50, 0) is 5.1 m away: weight 1
  const Eigen::Vector2d far(-19.9, 0.0);  // 30 m away: weight 1/9
  // Three near views of the track's ground (20 and 30), then one frame's scatter of a bush onto it.
  EXPECT_EQ(fusion.fuse(oneCell(20), near, kCell, 0.0).front().cost, 20);
  EXPECT_EQ(fusion.fuse(oneCell(30), near, kCell, 0.2).front().cost, 25) << "the mean of the low side";
  EXPECT_EQ(fusion.fuse(oneCell(20), near, kCell, 0.4).front().cost, 23);
  const auto scattered = fusion.fuse(oneCell(255), near, kCell, 0.6);
  EXPECT_EQ(scattered.front().cost, 23) << "outvoted 3 to 1: the track stays open, not an intermediate cost";
  EXPECT_EQ(scattered.front().count, 1) << "everything but the cost is as placed";
  // Far views count a ninth of a near one: 1 + 9 / 9 = 2 against 3.
  for (int i = 0; i < 9; ++i) EXPECT_EQ(fusion.fuse(oneCell(255), far, kCell, 0.8 + 0.1 * i).front().cost, 23);
  // Two more near high views outweigh the low ones, and the cell is the high side's mean.
  fusion.fuse(oneCell(255), near, kCell, 1.8);
  EXPECT_EQ(fusion.fuse(oneCell(200), near, kCell, 2.0).front().cost, 241);  // (3 * 255 + 200) / 4: 4 against 3
  // A cell seen high in every view stays high.
  const grid::CellIndex bush{52, 0};
  for (int i = 0; i < 5; ++i) EXPECT_EQ(fusion.fuse(oneCell(255, bush), near, kCell, 3.0 + i).front().cost, 255);
  EXPECT_EQ(fusion.size(), 2u);
}

TEST(CellFusion, OldViewsFadeOnceTheCapIsReachedAndUnseenCellsAreForgotten) {
  CellFusionConfig config = enabled();
  config.max_weight = 2.0;
  config.forget_after_s = 10.0;
  CellFusion fusion(config);
  const Eigen::Vector2d near(5.0, 0.0);
  for (int i = 0; i < 20; ++i) fusion.fuse(oneCell(20), near, kCell, 0.0);
  // Capped at 2 views' weight: a changed scene takes over at its second view
  // (1 against 2, scaled to 0.67 : 1.33; then 1.67 against 1.33).
  EXPECT_EQ(fusion.fuse(oneCell(200), near, kCell, 1.0).front().cost, 20);
  EXPECT_EQ(fusion.fuse(oneCell(200), near, kCell, 1.2).front().cost, 200);
  // Unseen for longer than forget_after_s: dropped, so the next view starts afresh.
  fusion.fuse(oneCell(30, {0, 80}), near, kCell, 12.0);
  EXPECT_EQ(fusion.size(), 1u);
  EXPECT_EQ(fusion.fuse(oneCell(20), near, kCell, 12.2).front().cost, 20);
  EXPECT_EQ(fusion.fuse(oneCell(200), near, kCell, 12.4).front().cost, 200) << "one view each: a tie goes high";
}

TEST(CellFusion, DisabledPassesCellsThroughAndBadConfigIsNamed) {
  CellFusionConfig config;
  EXPECT_FALSE(config.enabled);
  CellFusion fusion(config);
  fusion.fuse(oneCell(20), {5.0, 0.0}, kCell, 0.0);
  EXPECT_EQ(fusion.fuse(oneCell(255), {5.0, 0.0}, kCell, 0.2).front().cost, 255);
  EXPECT_EQ(fusion.size(), 0u);
  config.enabled = true;
  config.max_weight = 0.5;
  EXPECT_NE(config.validate().error().message.find("max_weight"), std::string::npos);
  config.max_weight = 10.0;
  config.reference_range_m = 0.0;
  EXPECT_NE(config.validate().error().message.find("reference_range_m"), std::string::npos);
  auto yaml = config::ConfigReader::fromString("fusion: {enabled: true, max_weight: 4, forget_after_s: 30, typo: 1}\n");
  ASSERT_TRUE(yaml.ok());
  CellFusionConfig read;
  read.read(yaml->section("fusion"));
  EXPECT_TRUE(read.enabled);
  EXPECT_EQ(read.max_weight, 4.0);
  EXPECT_EQ(read.forget_after_s, 30.0);
  EXPECT_NE(yaml->finish().error().message.find("typo"), std::string::npos);
}

}  // namespace
}  // namespace farsight::appearance
