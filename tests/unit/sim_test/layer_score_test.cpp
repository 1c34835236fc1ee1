// LayerScore: cells of a CostGrid judged against the culdesac world's truth,
// per range band from the robot.

#include <filesystem>

#include <gtest/gtest.h>

#include "common/convert/cost_grid.hpp"
#include "common/grid/cost.hpp"
#include "tests/unit/sim_test/culdesac_world_fixture.hpp"
#include "tools/farsight/layer_score.hpp"

namespace farsight::cli {
namespace {

constexpr double kRes = 0.2;

class LayerScoreTest : public test::CuldesacWorldTest {
 protected:
  convert::GridCell cell(double x, double y, std::uint8_t cost, bool lethal = false) const {
    return {grid::cellOf(x, y, kRes), cost, 0, lethal};
  }
  std::uint8_t truth(double x, double y) const {
    const Eigen::Vector2d c = grid::cellCenter(grid::cellOf(x, y, kRes), kRes);
    return world_->groundTruth(c.x(), c.y()).geometric_cost;
  }
  convert::CostGridStorage storage_;
};

TEST_F(LayerScoreTest, CountsMissesAndFalseAlarmsPerBand) {
  // The back wall's bales lie at x = 31 (lethal); open grass at (10, 10) and (0, -30).
  ASSERT_EQ(truth(31.1, 0.7), grid::kCostLethal);
  ASSERT_EQ(truth(31.1, -0.5), grid::kCostLethal);
  for (double x : {10.1, 10.3, 10.5}) ASSERT_LE(truth(x, 10.1), grid::kCostIntermediate);
  ASSERT_LE(truth(0.1, -30.1), grid::kCostIntermediate);
  const std::vector<convert::GridCell> cells{
      cell(31.1, 0.7, 240),         // obstacle, flagged (25-40 m)
      cell(31.1, -0.5, 60),         // obstacle, missed
      cell(10.1, 10.1, 200),        // traversable, flagged by cost (12-25 m)
      cell(10.3, 10.1, 30, true),   // traversable, flagged by the lethal flag
      cell(10.5, 10.1, 30),         // traversable, right
      cell(0.1, -30.1, 127),        // traversable, right (just under 128) (25-40 m)
      cell(70.1, 70.1, 255),        // beyond the last band: not scored
  };
  LayerScore score(*world_, {0.0, 12.0, 25.0, 40.0});
  score.add(convert::toCostGridMsg(cells, kRes, msg::Time{}, "map", "appearance", "test", false, storage_),
            Eigen::Vector2d(0.0, 0.0));
  const auto& b = score.bands();
  ASSERT_EQ(b.size(), 3u);
  EXPECT_EQ(b[0].obstacles + b[0].traversable, 0);
  EXPECT_DOUBLE_EQ(b[0].balancedErrorPct(), -1.0);
  EXPECT_EQ(b[1].traversable, 3);
  EXPECT_EQ(b[1].traversable_flagged, 2);
  EXPECT_NEAR(b[1].falseAlarmRatePct(), 200.0 / 3.0, 1e-9);
  EXPECT_DOUBLE_EQ(b[1].missRatePct(), -1.0);  // no obstacle seen there
  EXPECT_EQ(b[2].obstacles, 2);
  EXPECT_EQ(b[2].obstacles_missed, 1);
  EXPECT_EQ(b[2].traversable, 1);
  EXPECT_DOUBLE_EQ(b[2].balancedErrorPct(), 0.5 * (50.0 + 0.0));

  // The same grid from another robot position falls into other bands; runs add up.
  LayerScore moved(*world_, {0.0, 12.0, 25.0, 40.0});
  moved.add(convert::toCostGridMsg(cells, kRes, msg::Time{}, "map", "appearance", "test", false, storage_),
            Eigen::Vector2d(25.0, 0.0));
  EXPECT_EQ(moved.bands()[0].obstacles, 2);  // the wall is 6 m away now
  auto total = score.bands();
  for (std::size_t i = 0; i < total.size(); ++i) total[i] += moved.bands()[i];
  EXPECT_EQ(total[0].obstacles, 2);
  EXPECT_EQ(total[2].obstacles, 2);
  const std::string lines = bandKeyValues("appearance", total);
  EXPECT_NE(lines.find("appearance_false_alarm_pct_12_25=66.7\n"), std::string::npos) << lines;
  // 25-40 m: the wall and (0, -30) from the origin, and (0, -30) again from (25, 0), 39 m off.
  EXPECT_NE(lines.find("appearance_cells_25_40=4\n"), std::string::npos) << lines;
}

TEST_F(LayerScoreTest, SingleCellsScoreLikeAGridsCells) {
  // What `eval appearance --sim` scores its placed cells with: map-frame centres, one at a time.
  LayerScore score(*world_, {0.0, 12.0, 40.0});
  score.addCell(Eigen::Vector2d(31.1, 0.7), kRes, true, Eigen::Vector2d::Zero());    // obstacle flagged, 25-40 m -> band 1
  score.addCell(Eigen::Vector2d(31.1, -0.5), kRes, false, Eigen::Vector2d::Zero());  // obstacle missed
  score.addCell(Eigen::Vector2d(10.1, 10.1), kRes, true, Eigen::Vector2d(5.0, 5.0)); // traversable flagged, 7 m -> band 0
  score.addCell(Eigen::Vector2d(70.1, 70.1), kRes, true, Eigen::Vector2d::Zero());   // beyond the bands
  const auto& b = score.bands();
  EXPECT_EQ(b[0].traversable, 1);
  EXPECT_EQ(b[0].traversable_flagged, 1);
  EXPECT_EQ(b[1].obstacles, 2);
  EXPECT_EQ(b[1].obstacles_missed, 1);
  EXPECT_EQ(b[1].traversable, 0);
  EXPECT_DOUBLE_EQ(b[1].missRatePct(), 50.0);
}

TEST_F(LayerScoreTest, MalformedGridsAreNotScoredAndTheVerdictPictureIsWritten) {
  LayerScore score(*world_, {0.0, 40.0});
  const std::string png = ::testing::TempDir() + "/layer_score_verdicts.png";
  std::filesystem::remove(png);
  EXPECT_FALSE(score.writeVerdictPng(png).ok());  // nothing scored yet
  const std::vector<convert::GridCell> cells{cell(31.1, 0.7, 240), cell(10.1, 10.1, 30)};
  msg::CostGrid grid = convert::toCostGridMsg(cells, kRes, msg::Time{}, "map", "appearance", "test", false, storage_);
  msg::CostGrid short_flags = grid;
  short_flags.flags._length = 1;  // fewer flags than width x height
  score.add(short_flags, Eigen::Vector2d::Zero());
  EXPECT_EQ(score.bands()[0].obstacles + score.bands()[0].traversable, 0);
  score.add(grid, Eigen::Vector2d::Zero());
  EXPECT_EQ(score.bands()[0].obstacles, 1);
  EXPECT_EQ(score.bands()[0].traversable, 1);
  ASSERT_TRUE(score.writeVerdictPng(png).ok());
  EXPECT_TRUE(std::filesystem::exists(png));
  EXPECT_FALSE(score.writeVerdictPng("/nonexistent-dir/x.png").ok());
}

}  // namespace
}  // namespace farsight::cli
