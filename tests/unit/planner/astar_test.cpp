#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "services/planner/core/astar_planner.hpp"
#include "tests/unit/planner/planner_test_util.hpp"

namespace farsight::planner {
namespace {

using test::fillRect;
using test::freeGrid;

Result<Plan> planOn(const PlanningGrid& grid, CellIndex start, CellIndex goal, const CostModel& model = {}) {
  AStarPlanner planner(model);
  planner.setGrid(grid);
  planner.setGoal(goal);
  return planner.plan(start);
}

void expectConnected(const Plan& plan, const PlanningGrid& grid, const CostModel& model) {
  for (std::size_t i = 1; i < plan.cells.size(); ++i) {
    EXPECT_LE(std::abs(plan.cells[i].ix - plan.cells[i - 1].ix), 1);
    EXPECT_LE(std::abs(plan.cells[i].iy - plan.cells[i - 1].iy), 1);
  }
  // The reported cost is the cost of the cells returned.
  EXPECT_EQ(pathCost(GridGraph(grid, model), plan.cells), plan.cost_units);
}

TEST(AStar, FreeGridCostIsTheOctileDistance) {
  const PlanningGrid grid = freeGrid(30, 20);
  auto straight = planOn(grid, {0, 0}, {10, 0});
  ASSERT_TRUE(straight.ok()) << straight.error().message;
  EXPECT_NEAR(straight->cost, 1.0, 1e-5);
  EXPECT_EQ(straight->cells.size(), 11u);
  auto slanted = planOn(grid, {2, 3}, {12, 7});
  ASSERT_TRUE(slanted.ok());
  EXPECT_NEAR(slanted->cost, 0.1 * (6 + 4 * std::numbers::sqrt2), 1e-5);
  EXPECT_EQ(slanted->cells.front(), (CellIndex{2, 3}));
  EXPECT_EQ(slanted->cells.back(), (CellIndex{12, 7}));
  expectConnected(*slanted, grid, {});
  // A consistent heuristic on a free grid expands only cells on an optimal path's f-level.
  EXPECT_LT(slanted->expansions, 60u);
}

TEST(AStar, UniformCostScalesEveryStepByOnePlusWeightTimesCost) {
  const CostModel model{2.0, 50, grid::kNav2Inscribed};
  const PlanningGrid grid = freeGrid(20, 20, 0.1, Eigen::Vector2d::Zero(), 126);
  auto plan = planOn(grid, {1, 1}, {9, 4}, model);
  ASSERT_TRUE(plan.ok());
  EXPECT_NEAR(plan->cost, 0.1 * (5 + 3 * std::numbers::sqrt2) * (1 + 2.0 * 126 / 252), 1e-5);
}

// A cost-252 strip across the straight line, with a free gap at its end:
// crossing it costs 0.1 (20 + w); the detour through the gap 0.2 (6 + 4 sqrt 2).
TEST(AStar, CostWeightDecidesBetweenCrossingCostlyCellsAndADetour) {
  PlanningGrid grid = freeGrid(21, 11);
  fillRect(grid, 10, 0, 10, 8, 252);
  const double detour = 0.2 * (6 + 4 * std::numbers::sqrt2);  // 2.3314
  auto cross = planOn(grid, {0, 5}, {20, 5}, CostModel{3.0, 50, grid::kNav2Inscribed});
  ASSERT_TRUE(cross.ok());
  EXPECT_NEAR(cross->cost, 0.1 * (20 + 3.0), 1e-5);
  EXPECT_LT(cross->cost, detour);
  auto around = planOn(grid, {0, 5}, {20, 5}, CostModel{4.0, 50, grid::kNav2Inscribed});
  ASSERT_TRUE(around.ok());
  EXPECT_NEAR(around->cost, detour, 1e-5);
  EXPECT_NE(std::find(around->cells.begin(), around->cells.end(), CellIndex{10, 9}), around->cells.end());
  expectConnected(*around, grid, CostModel{4.0, 50, grid::kNav2Inscribed});
}

TEST(AStar, LethalWallIsPassedThroughItsGapOnly) {
  PlanningGrid grid = freeGrid(40, 30);
  fillRect(grid, 20, 0, 20, 24, grid::kNav2Lethal);  // gap at y = 25..29
  auto plan = planOn(grid, {5, 5}, {35, 5});
  ASSERT_TRUE(plan.ok());
  for (const CellIndex& c : plan->cells) EXPECT_NE(grid.cost(c), grid::kNav2Lethal);
  bool through_gap = false;
  for (const CellIndex& c : plan->cells) through_gap |= c.ix == 20 && c.iy >= 25;
  EXPECT_TRUE(through_gap);
  // Optimal: (20, 25) can only be entered and left straight along x (a
  // diagonal would squeeze past the wall's end (20, 24)), so two 14 x 20-cell
  // legs (6 straight + 14 diagonal steps each) and two straight steps.
  EXPECT_NEAR(plan->cost, 0.1 * (14 + 28 * std::numbers::sqrt2), 1e-5);
  // Deterministic: the same cells again.
  auto again = planOn(grid, {5, 5}, {35, 5});
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->cells, plan->cells);
}

TEST(AStar, NoSqueezingDiagonallyBetweenTwoBlockedCells) {
  PlanningGrid grid = freeGrid(10, 10);
  for (int i = 0; i < 10; ++i) grid.setCost({i, i}, grid::kNav2Lethal);  // a diagonal wall corner to corner
  auto plan = planOn(grid, {0, 5}, {5, 0});
  ASSERT_FALSE(plan.ok());
  EXPECT_NE(plan.error().message.find("no path"), std::string::npos) << plan.error().message;
}

TEST(AStar, UnknownCellsCostWhatTheModelSays) {
  PlanningGrid grid = freeGrid(30, 10);
  fillRect(grid, 10, 0, 12, 9, grid::kNav2Unknown);
  auto blocked = planOn(grid, {0, 5}, {29, 5}, CostModel{3.0, grid::kNav2Inscribed, grid::kNav2Inscribed});
  ASSERT_FALSE(blocked.ok());
  auto free = planOn(grid, {0, 5}, {29, 5}, CostModel{3.0, 0, grid::kNav2Inscribed});
  ASSERT_TRUE(free.ok());
  EXPECT_NEAR(free->cost, 2.9, 1e-5);
  auto costly = planOn(grid, {0, 5}, {29, 5}, CostModel{3.0, 84, grid::kNav2Inscribed});
  ASSERT_TRUE(costly.ok());
  // m = 1 + 3 * 84 / 252 = 2: two steps lie wholly in unknown cells, two half.
  EXPECT_NEAR(costly->cost, 0.1 * (25 + 2 * 2 + 2 * 1.5), 1e-5);
}

TEST(AStar, InflatedObstaclesKeepThePathARadiusAway) {
  PlanningGrid grid = freeGrid(60, 40);
  fillRect(grid, 30, 0, 30, 24, grid::kNav2Lethal);
  fillRect(grid, 30, 35, 30, 39, grid::kNav2Lethal);  // a 1 m gap at y = 25..34
  const PlanningGrid inflated = inflate(grid, {0.3, 0.0});
  auto plan = planOn(inflated, {5, 5}, {55, 5});
  ASSERT_TRUE(plan.ok()) << plan.error().message;
  for (const CellIndex& c : plan->cells) {
    for (int y = 0; y < grid.height(); ++y)
      for (int x = 0; x < grid.width(); ++x)
        if (grid.cost({x, y}) == grid::kNav2Lethal) {
          ASSERT_GT(std::hypot(x - c.ix, y - c.iy) * 0.1, 0.3 + 1e-6);
        }
  }
}

TEST(AStar, BadRequestsAreErrorsThatSayWhy) {
  PlanningGrid grid = freeGrid(10, 10);
  grid.setCost({9, 9}, grid::kNav2Lethal);
  grid.setCost({0, 0}, grid::kNav2Inscribed);
  AStarPlanner planner(CostModel{});
  EXPECT_NE(planner.plan({1, 1}).error().message.find("no goal"), std::string::npos);
  planner.setGoal({5, 5});
  EXPECT_NE(planner.plan({1, 1}).error().message.find("no grid"), std::string::npos);
  planner.setGrid(grid);
  EXPECT_NE(planner.plan({10, 1}).error().message.find("start cell (10, 1) is outside the 10 x 10 grid"),
            std::string::npos);
  EXPECT_NE(planner.plan({0, 0}).error().message.find("start cell (0, 0) is blocked (cost 253)"), std::string::npos);
  planner.setGoal({9, 9});
  EXPECT_NE(planner.plan({1, 1}).error().message.find("goal cell (9, 9) is blocked (cost 254)"), std::string::npos);
  const CellChange outside{{11, 0}, 0};
  EXPECT_FALSE(planner.updateCells({&outside, 1}).ok());
  EXPECT_FALSE((CostModel{-1.0, 0, 253}.validate().ok()));
  EXPECT_NE((CostModel{1.0, 0, 0}.validate().error().message.find("blocked_cost")), std::string::npos);
}

}  // namespace
}  // namespace farsight::planner
