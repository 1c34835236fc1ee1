// TrapWatch: when the merged costmap has the culdesac's walls marked
// without a gap (sim-test's culdesac_detected_m), on the culdesac world.

#include <algorithm>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/bus/sequence.hpp"
#include "common/grid/cell_index.hpp"
#include "common/grid/cost.hpp"
#include "services/sim/core/scenario.hpp"
#include "tests/unit/sim_test/culdesac_world_fixture.hpp"
#include "tools/farsight/trap_watch.hpp"

namespace farsight::cli {
namespace {

constexpr double kRes = 0.2;

class TrapWatchTest : public test::CuldesacWorldTest {
 protected:
  // A costmap over x 18..38, y -10..10 (Nav2 values): free everywhere, high
  // on every truly lethal cell for which mark(x, y) holds.
  msg::Costmap costmap(const std::function<bool(double, double)>& mark) {
    constexpr int kSize = 100;
    data_.assign(kSize * kSize, 0);
    for (int iy = 0; iy < kSize; ++iy) {
      for (int ix = 0; ix < kSize; ++ix) {
        const double x = 18.0 + (ix + 0.5) * kRes, y = -10.0 + (iy + 0.5) * kRes;
        if (world_->groundTruth(x, y).geometric_cost >= grid::kCostLethal && mark(x, y)) {
          data_[static_cast<std::size_t>(iy) * kSize + ix] = grid::toNav2Cost(grid::kCostHigh, true, false);
        }
      }
    }
    msg::Costmap m{};
    m.metadata.resolution = static_cast<float>(kRes);
    m.metadata.size_x = kSize;
    m.metadata.size_y = kSize;
    m.metadata.origin.position.x = 18.0;
    m.metadata.origin.position.y = -10.0;
    m.metadata.origin.orientation.w = 1.0;
    bus::borrow(m.data, data_);
    return m;
  }

  std::vector<std::uint8_t> data_;
};

TEST_F(TrapWatchTest, WallsMarkedOnTheirFacesCountAsFullyMarkedAndAGapDoesNot) {
  const TrapWatch trap(scenario_, *world_, kRes);
  ASSERT_TRUE(trap.active());
  EXPECT_TRUE(trap.contains(Eigen::Vector2d(28.0, 0.0)));
  EXPECT_DOUBLE_EQ(trap.distance(Eigen::Vector2d(28.0, 0.0)), 0.0);
  EXPECT_NEAR(trap.distance(Eigen::Vector2d(15.0, 0.0)), 10.0, 1e-9);  // the mouth is at x = 25

  EXPECT_DOUBLE_EQ(trap.markedShare(costmap([](double, double) { return false; })), 0.0);
  EXPECT_DOUBLE_EQ(trap.markedShare(costmap([](double, double) { return true; })), 1.0);
  // Only the faces a robot at the mouth sees: the back wall's front half
  // (x <= 31) and the side walls' inner halves (|y| <= 4.8).
  EXPECT_TRUE(trap.fullyMarked(costmap([](double x, double y) { return x <= 31.0 && std::abs(y) <= 4.8; })));
  // A 1.4 m gap in the middle of the back wall is a way through.
  const msg::Costmap gap = costmap([](double x, double y) { return !(x > 30.0 && std::abs(y) < 0.7); });
  EXPECT_FALSE(trap.fullyMarked(gap)) << trap.markedShare(gap);
  EXPECT_GE(trap.widestGapSectors(gap), 4);
  EXPECT_GT(trap.markedShare(gap), 0.85);  // why a share of sectors would not do
  // trap.csv's picture of it: the mouth (bearings round 0, the -x side) has
  // no walls, the gap straddles 180 degrees (+x, the back wall's middle).
  const std::string pattern = trap.sectorPattern(gap);
  ASSERT_EQ(pattern.size(), 72u);
  EXPECT_EQ(pattern.front(), '-');
  EXPECT_EQ(pattern.back(), '-');
  EXPECT_EQ(pattern[35], '.');
  EXPECT_EQ(pattern[36], '.');
  EXPECT_EQ(pattern.find_first_not_of("-.#"), std::string::npos) << pattern;
  EXPECT_EQ(static_cast<int>(std::count(pattern.begin(), pattern.end(), '.')), trap.widestGapSectors(gap)) << pattern;
  // A 0.3 m gap (narrower than the robot) is not.
  EXPECT_TRUE(trap.fullyMarked(costmap([](double x, double y) { return !(x > 30.0 && std::abs(y - 0.1) < 0.15); })));
}

TEST_F(TrapWatchTest, AScenarioWithoutATrapIsInactive) {
  auto open_field = sim::loadScenarioByNameOrPath("open_field");
  ASSERT_TRUE(open_field.ok()) << open_field.error().message;
  const TrapWatch trap(*open_field, *world_, kRes);
  EXPECT_FALSE(trap.active());
  EXPECT_FALSE(trap.contains(Eigen::Vector2d(28.0, 0.0)));
}

}  // namespace
}  // namespace farsight::cli
