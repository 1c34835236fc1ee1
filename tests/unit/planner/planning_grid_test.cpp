#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "services/planner/core/planning_grid.hpp"
#include "tests/unit/planner/planner_test_util.hpp"

namespace farsight::planner {
namespace {

using test::freeGrid;

TEST(PlanningGrid, CreateRejectsBadGeometryNamingIt) {
  const Eigen::Vector2d o = Eigen::Vector2d::Zero();
  EXPECT_NE(PlanningGrid::create(0, 3, 0.1, o, {}).error().message.find("size"), std::string::npos);
  EXPECT_NE(PlanningGrid::filled(3, 3, 0.0, o, 0).error().message.find("resolution"), std::string::npos);
  EXPECT_NE(PlanningGrid::filled(3, 3, std::nan(""), o, 0).error().message.find("resolution"), std::string::npos);
  EXPECT_NE(PlanningGrid::filled(3, 3, 0.1, Eigen::Vector2d(std::numeric_limits<double>::infinity(), 0), 0)
                .error().message.find("origin"), std::string::npos);
  const auto wrong = PlanningGrid::create(3, 2, 0.1, o, std::vector<std::uint8_t>(5, 0));
  ASSERT_FALSE(wrong.ok());
  EXPECT_NE(wrong.error().message.find("needs 6 costs, got 5"), std::string::npos) << wrong.error().message;
}

TEST(PlanningGrid, WorldAndCellConvertBothWaysAroundTheOrigin) {
  // 40 x 20 cells of 0.25 m with the corner at (-3, 2): covers x in [-3, 7), y in [2, 7).
  const PlanningGrid grid = freeGrid(40, 20, 0.25, Eigen::Vector2d(-3.0, 2.0));
  EXPECT_EQ(grid.cellOf({-3.0, 2.0}), (CellIndex{0, 0}));
  EXPECT_EQ(grid.cellOf({-2.76, 2.24}), (CellIndex{0, 0}));
  EXPECT_EQ(grid.cellOf({-2.75, 2.25}), (CellIndex{1, 1}));
  EXPECT_EQ(grid.cellOf({6.99, 6.99}), (CellIndex{39, 19}));
  EXPECT_FALSE(grid.cellOf({7.0, 3.0}).has_value());
  EXPECT_FALSE(grid.cellOf({-3.01, 3.0}).has_value());
  EXPECT_FALSE(grid.cellOf({0.0, 1e30}).has_value());
  EXPECT_FALSE(grid.cellOf({std::nan(""), 3.0}).has_value());
  const Eigen::Vector2d c = grid.cellCenter({5, 7});
  EXPECT_DOUBLE_EQ(c.x(), -3.0 + 5.5 * 0.25);
  EXPECT_DOUBLE_EQ(c.y(), 2.0 + 7.5 * 0.25);
  for (int iy = 0; iy < 20; iy += 3)
    for (int ix = 0; ix < 40; ix += 7) EXPECT_EQ(grid.cellOf(grid.cellCenter({ix, iy})), (CellIndex{ix, iy}));
  // Row-major like nav2_msgs/Costmap.
  EXPECT_EQ(grid.index({3, 2}), 2u * 40u + 3u);
  EXPECT_EQ(grid.cellAt(83), (CellIndex{3, 2}));
}

TEST(Inflation, MarksCellsWithinTheRadiusInscribedAndRampsBeyond) {
  PlanningGrid grid = freeGrid(21, 21, 0.1);
  grid.setCost({10, 10}, grid::kNav2Lethal);
  grid.setCost({0, 0}, grid::kNav2Unknown);   // far from the obstacle: stays unknown
  grid.setCost({10, 12}, grid::kNav2Unknown);  // 0.2 m away: becomes inscribed
  const PlanningGrid out = inflate(grid, {0.25, 0.5});
  EXPECT_EQ(out.cost({10, 10}), grid::kNav2Lethal);
  EXPECT_EQ(out.cost({12, 10}), grid::kNav2Inscribed);  // 0.2 m
  EXPECT_EQ(out.cost({11, 12}), grid::kNav2Inscribed);  // 0.224 m
  EXPECT_EQ(out.cost({10, 12}), grid::kNav2Inscribed);
  // 0.3 m: 252 * (1 - 0.05 / 0.5) = 226.8 -> 227; 0.5 m: 252 * 0.5 = 126; 0.75 m and beyond: untouched.
  EXPECT_EQ(out.cost({13, 10}), 227);
  EXPECT_EQ(out.cost({10, 5}), 126);
  EXPECT_EQ(out.cost({10, 2}), 0);
  EXPECT_EQ(out.cost({0, 0}), grid::kNav2Unknown);
  // Unknown just outside the radius keeps its unknown flag.
  PlanningGrid g2 = freeGrid(21, 21, 0.1);
  g2.setCost({10, 10}, grid::kNav2Lethal);
  g2.setCost({10, 13}, grid::kNav2Unknown);
  EXPECT_EQ(inflate(g2, {0.25, 0.5}).cost({10, 13}), grid::kNav2Unknown);
}

TEST(Inflation, KeepsHigherOwnCostsAndMatchesABruteForceDistanceCheck) {
  PlanningGrid grid = test::randomGrid(60, 50, 3, 25);
  const InflationConfig config{0.3, 0.0};
  const PlanningGrid out = inflate(grid, config);
  for (int y = 0; y < grid.height(); ++y) {
    for (int x = 0; x < grid.width(); ++x) {
      double nearest = std::numeric_limits<double>::infinity();
      for (int yy = 0; yy < grid.height(); ++yy)
        for (int xx = 0; xx < grid.width(); ++xx)
          if (grid.cost({xx, yy}) == grid::kNav2Lethal) nearest = std::min(nearest, std::hypot(xx - x, yy - y) * 0.1);
      const std::uint8_t own = grid.cost({x, y});
      const std::uint8_t expected = own == grid::kNav2Lethal ? own : nearest <= 0.3 + 1e-9 ? grid::kNav2Inscribed : own;
      ASSERT_EQ(out.cost({x, y}), expected) << "cell " << x << ", " << y;
    }
  }
}

TEST(Inflation, ZeroRadiusIsIdentity) {
  const PlanningGrid grid = test::randomGrid(30, 30, 5, 10);
  const PlanningGrid out = inflate(grid, {});
  EXPECT_TRUE(std::equal(grid.costs().begin(), grid.costs().end(), out.costs().begin()));
  EXPECT_FALSE((InflationConfig{-0.1, 0.0}.validate().ok()));
  EXPECT_NE((InflationConfig{0.0, std::nan("")}.validate().error().message.find("falloff_m")), std::string::npos);
}

TEST(ChangedCells, ListsExactlyTheDifferingCellsAndRejectsOtherGeometry) {
  PlanningGrid a = freeGrid(10, 8);
  PlanningGrid b = a;
  b.setCost({3, 4}, 200);
  b.setCost({9, 7}, grid::kNav2Lethal);
  auto changes = changedCells(a, b);
  ASSERT_TRUE(changes.ok());
  ASSERT_EQ(changes->size(), 2u);
  EXPECT_EQ((*changes)[0], (CellChange{{3, 4}, 200}));
  EXPECT_EQ((*changes)[1], (CellChange{{9, 7}, grid::kNav2Lethal}));
  EXPECT_FALSE(changedCells(a, freeGrid(10, 8, 0.2)).ok());
  EXPECT_FALSE(changedCells(a, freeGrid(10, 8, 0.1, Eigen::Vector2d(1.0, 0.0))).ok());
}

}  // namespace
}  // namespace farsight::planner
