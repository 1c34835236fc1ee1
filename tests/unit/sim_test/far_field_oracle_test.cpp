// farFieldOracleCells: what a perfect camera-based far field sends the map,
// from the culdesac start (bales 5 m off, the U's back wall at x = 31 m).

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "common/grid/cell_index.hpp"
#include "common/grid/cost.hpp"
#include "tests/unit/sim_test/culdesac_world_fixture.hpp"
#include "tools/farsight/far_field_oracle.hpp"

namespace farsight::cli {
namespace {

class FarFieldOracleTest : public test::CuldesacCamerasTest {
 protected:
  std::vector<convert::GridCell> cells(const Eigen::Isometry3d& estimate, const FarFieldOracleConfig& config) const {
    std::vector<convert::GridCell> all;
    for (const auto& head : heads_) {
      auto c = farFieldOracleCells(*world_, head, T_start_, estimate, config);
      EXPECT_TRUE(std::is_sorted(c.begin(), c.end(), [](const auto& a, const auto& b) { return grid::rowMajorLess(a.index, b.index); }));
      all.insert(all.end(), c.begin(), c.end());
    }
    return all;
  }
  FarFieldOracleConfig config_{2, 40.0, 0.2};
};

TEST_F(FarFieldOracleTest, SeesTheBackWallLethalAndTheGroundLowButNothingBehindTheWall) {
  int wall = 0, ground_near = 0, behind_wall = 0, beyond_range = 0;
  for (const auto& c : cells(T_start_, config_)) {
    const Eigen::Vector2d p = grid::cellCenter(c.index, config_.cell_size_m);
    EXPECT_EQ(c.lethal, c.cost == grid::kCostLethal);
    if (p.x() > 30.0 && p.x() < 32.0 && std::abs(p.y()) < 4.0 && c.lethal) ++wall;
    if (p.x() > 1.5 && p.x() < 4.0 && std::abs(p.y()) < 1.0) {
      EXPECT_FALSE(c.lethal) << p.transpose();
      EXPECT_LT(c.cost, 128) << p.transpose();
      ++ground_near;
    }
    // The bales (1.5 m high) hide the ground just behind the wall from a camera 1 m up.
    if (p.x() > 33.0 && p.x() < 35.0 && std::abs(p.y()) < 3.0) ++behind_wall;
    if ((p - scenario_.start_map).norm() > config_.max_range_m + 1.0) ++beyond_range;
  }
  EXPECT_GT(wall, 20);
  EXPECT_GT(ground_near, 50);
  EXPECT_EQ(behind_wall, 0);
  EXPECT_EQ(beyond_range, 0);
}

TEST_F(FarFieldOracleTest, CellsArePlacedByThePoseEstimate) {
  Eigen::Isometry3d estimate = T_start_;
  estimate.translation().x() += 1.0;  // the robot believes itself 1 m further on
  const auto truth_placed = cells(T_start_, config_), estimate_placed = cells(estimate, config_);
  ASSERT_FALSE(truth_placed.empty());
  EXPECT_NEAR(static_cast<double>(estimate_placed.size()), static_cast<double>(truth_placed.size()),
              0.01 * static_cast<double>(truth_placed.size()));
  const auto farthest_lethal_x = [&](const std::vector<convert::GridCell>& cs) {
    double x = -1e9;
    for (const auto& c : cs) if (c.lethal) x = std::max(x, grid::cellCenter(c.index, config_.cell_size_m).x());
    return x;
  };
  EXPECT_NEAR(farthest_lethal_x(estimate_placed) - farthest_lethal_x(truth_placed), 1.0, 0.21);
}

TEST_F(FarFieldOracleTest, MaxRangeLimitsWhatIsSent) {
  const FarFieldOracleConfig near{2, 12.0, 0.2};
  const auto cs = cells(T_start_, near);
  ASSERT_FALSE(cs.empty());
  for (const auto& c : cs) {
    // Cell centres lie within half a diagonal of the hit they hold.
    EXPECT_LE((grid::cellCenter(c.index, near.cell_size_m) - scenario_.start_map).norm(), near.max_range_m + 0.5);
  }
  EXPECT_LT(cs.size(), cells(T_start_, config_).size());
}

TEST_F(FarFieldOracleTest, SurfacesSplitTheCellsIntoObstacleFacesAndGround) {
  FarFieldOracleConfig obstacles = config_, ground = config_;
  obstacles.surfaces = FarFieldOracleConfig::Surfaces::kObstacles;
  ground.surfaces = FarFieldOracleConfig::Surfaces::kGround;
  const auto all = cells(T_start_, config_), faces = cells(T_start_, obstacles), floor = cells(T_start_, ground);
  ASSERT_GT(faces.size(), 20u);
  ASSERT_GT(floor.size(), 20u);
  for (const auto& c : faces) EXPECT_GE(c.cost, 128) << "only what is not traversable";
  for (const auto& c : floor) EXPECT_LT(c.cost, 128) << "only traversable ground";
  // Between them, every cell of the whole field (a cell holding both keeps one in each).
  EXPECT_GE(faces.size() + floor.size(), all.size());
  EXPECT_LT(faces.size(), all.size());
}

TEST_F(FarFieldOracleTest, DisparityNoiseSpreadsTheFarWallAlongTheRaysAndRepeatsWithItsSeed) {
  const auto wall_depth_m = [&](const std::vector<convert::GridCell>& cs) {
    double lo = 1e9, hi = -1e9;
    for (const auto& c : cs) {
      const Eigen::Vector2d p = grid::cellCenter(c.index, config_.cell_size_m);
      if (!c.lethal || p.x() < 20.0 || std::abs(p.y()) > 4.0) continue;
      lo = std::min(lo, p.x());
      hi = std::max(hi, p.x());
    }
    return hi - lo;
  };
  FarFieldOracleConfig noisy = config_;
  noisy.disparity_noise_px = 0.25;  // at 30 m (1 px of disparity) about 8 m of depth
  noisy.noise_seed = 7;
  const auto exact = cells(T_start_, config_), a = cells(T_start_, noisy), b = cells(T_start_, noisy);
  EXPECT_LT(wall_depth_m(exact), 3.0);  // the bales' own depth
  EXPECT_GT(wall_depth_m(a), 6.0);
  // Hits thrown far by a disparity near zero are dropped, not sent 1000s of metres off.
  FarFieldOracleConfig very_noisy = noisy;
  very_noisy.disparity_noise_px = 2.0;
  for (const auto& c : cells(T_start_, very_noisy)) {
    ASSERT_LE((grid::cellCenter(c.index, config_.cell_size_m) - scenario_.start_map).norm(), config_.max_range_m + 1.0);
  }
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].index, b[i].index);
    ASSERT_EQ(a[i].cost, b[i].cost);
  }
}

}  // namespace
}  // namespace farsight::cli
