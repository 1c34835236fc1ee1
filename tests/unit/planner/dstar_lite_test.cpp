#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "services/planner/core/astar_planner.hpp"
#include "services/planner/core/dstar_lite_planner.hpp"
#include "tests/unit/planner/planner_test_util.hpp"

namespace farsight::planner {
namespace {

using test::fillRect;
using test::freeGrid;

Plan aStar(const PlanningGrid& grid, CellIndex start, CellIndex goal, const CostModel& model = {}) {
  AStarPlanner planner(model);
  planner.setGrid(grid);
  planner.setGoal(goal);
  auto plan = planner.plan(start);
  EXPECT_TRUE(plan.ok()) << plan.error().message;
  return plan.ok() ? *plan : Plan{};
}

// A*'s answer, path or error, as the reference for D* Lite.
Result<Plan> referencePlan(const PlanningGrid& grid, const CostModel& model, CellIndex start, CellIndex goal) {
  AStarPlanner reference(model);
  reference.setGrid(grid);
  reference.setGoal(goal);
  return reference.plan(start);
}

void expectValidPath(const Plan& plan, const PlanningGrid& grid, CellIndex start, CellIndex goal,
                     const CostModel& model = {}) {
  ASSERT_FALSE(plan.cells.empty());
  EXPECT_EQ(plan.cells.front(), start);
  EXPECT_EQ(plan.cells.back(), goal);
  EXPECT_EQ(pathCost(GridGraph(grid, model), plan.cells), plan.cost_units);
}

TEST(DStarLite, FirstPlanCostsWhatAStarFinds) {
  const PlanningGrid grid = test::randomGrid(80, 60, 11, 60);
  DStarLitePlanner planner{CostModel{}};
  planner.setGrid(grid);
  planner.setGoal({77, 57});
  auto plan = planner.plan({1, 1});
  ASSERT_TRUE(plan.ok()) << plan.error().message;
  expectValidPath(*plan, grid, {1, 1}, {77, 57});
  EXPECT_EQ(plan->cost_units, aStar(grid, {1, 1}, {77, 57}).cost_units);
}

TEST(DStarLite, FreeGridClosedForm) {
  DStarLitePlanner planner{CostModel{}};
  planner.setGrid(freeGrid(30, 20));
  planner.setGoal({12, 7});
  auto plan = planner.plan({2, 3});
  ASSERT_TRUE(plan.ok());
  EXPECT_NEAR(plan->cost, 0.1 * (6 + 4 * std::numbers::sqrt2), 1e-5);
}

// The robot drives along its path; a wall drops across the path ahead of it.
// D* Lite repairs its search and finds A*'s cost on the changed grid, with
// far fewer expansions than A* planning from scratch.
TEST(DStarLite, ReplanAfterAWallAppearsMatchesAStarWithFewerExpansions) {
  PlanningGrid grid = test::randomGrid(120, 120, 21, 80);
  const CellIndex goal{117, 117};
  DStarLitePlanner planner{CostModel{}};
  planner.setGrid(grid);
  planner.setGoal(goal);
  auto first = planner.plan({1, 1});
  ASSERT_TRUE(first.ok()) << first.error().message;

  // Drive 15 cells along the path, then block 5 cells of it 5 cells ahead.
  const CellIndex start = first->cells.at(15);
  std::vector<CellChange> changes;
  for (std::size_t i = 20; i < 25; ++i) {
    const CellIndex c = first->cells.at(i);
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        const CellIndex n{c.ix + dx, c.iy + dy};
        if (!grid.contains(n) || grid.cost(n) == grid::kNav2Lethal) continue;
        grid.setCost(n, grid::kNav2Lethal);
        changes.push_back({n, grid::kNav2Lethal});
      }
    }
  }
  ASSERT_TRUE(planner.updateCells(changes).ok());
  auto replanned = planner.plan(start);
  ASSERT_TRUE(replanned.ok()) << replanned.error().message;
  expectValidPath(*replanned, grid, start, goal);
  const Plan scratch = aStar(grid, start, goal);
  EXPECT_EQ(replanned->cost_units, scratch.cost_units);
  // Costs only rose, so the way on cannot be cheaper than what was left of the old one.
  const Cost driven = pathCost(GridGraph(grid, {}), {first->cells.begin(), first->cells.begin() + 16});
  EXPECT_GE(replanned->cost_units, first->cost_units - driven);
  std::cout << "dstar_replan_expansions=" << replanned->expansions << " astar_expansions=" << scratch.expansions << "\n";
  EXPECT_LT(replanned->expansions * 2, scratch.expansions);
  // Moving on without changes: nothing to repair.
  auto moved = planner.plan(replanned->cells.at(3));
  ASSERT_TRUE(moved.ok());
  EXPECT_EQ(moved->cost_units, aStar(grid, replanned->cells.at(3), goal).cost_units);
  EXPECT_LT(moved->expansions, 10u);
}

// Closing the only gap far ahead of the robot disconnects it from the goal:
// the repair must raise every cost-to-goal between the gap and the robot,
// whose keys tie with the start's in exact arithmetic (a floating-point key
// broke this tie the wrong way and stopped the repair early).
TEST(DStarLite, ClosingTheOnlyGapFarAheadLeavesNoPathThenReopeningFindsOne) {
  PlanningGrid grid = freeGrid(200, 100);
  fillRect(grid, 100, 0, 101, 69, grid::kNav2Lethal);
  DStarLitePlanner planner{CostModel{}};
  planner.setGrid(grid);
  planner.setGoal({180, 50});
  ASSERT_TRUE(planner.plan({20, 50}).ok());
  std::vector<CellChange> changes;
  for (int y = 70; y < 100; ++y)
    for (int x = 100; x <= 101; ++x) changes.push_back({{x, y}, grid::kNav2Lethal});
  ASSERT_TRUE(planner.updateCells(changes).ok());
  auto none = planner.plan({21, 50});
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.error().message.find("no path from (21, 50) to (180, 50)"), std::string::npos)
      << none.error().message;
  for (CellChange& c : changes) c.cost = 0;
  ASSERT_TRUE(planner.updateCells(changes).ok());
  auto again = planner.plan({22, 50});
  ASSERT_TRUE(again.ok()) << again.error().message;
  EXPECT_EQ(again->cost_units, aStar(grid, {22, 50}, {180, 50}).cost_units);
}

// Random moves and random cost changes (up and down, lethal and back):
// after each, D* Lite's cost equals A*'s on the changed grid.
class DStarLiteSweep : public ::testing::TestWithParam<std::uint32_t> {};

TEST_P(DStarLiteSweep, CostEqualsAStarAfterEveryMoveAndChange) {
  const std::uint32_t seed = GetParam();
  PlanningGrid grid = test::randomGrid(50, 40, seed, 30);
  const CostModel model{2.5, 120, grid::kNav2Inscribed};
  const CellIndex goal{48, 38};
  DStarLitePlanner planner(model);
  planner.setGrid(grid);
  planner.setGoal(goal);
  CellIndex start{1, 1};
  std::mt19937 rng(seed * 7919u);
  std::uniform_int_distribution<int> px(0, 49), py(0, 39), cost(0, 255);
  for (int round = 0; round < 12; ++round) {
    auto plan = planner.plan(start);
    auto expected = referencePlan(grid, model, start, goal);
    ASSERT_EQ(plan.ok(), expected.ok()) << "round " << round << ": "
                                        << (plan.ok() ? expected.error().message : plan.error().message);
    if (!plan.ok()) break;
    expectValidPath(*plan, grid, start, goal, model);
    ASSERT_EQ(plan->cost_units, expected->cost_units) << "round " << round;
    // Move a few cells along the path, then change a cluster of cells
    // (sometimes on the path), never the robot's or the goal's.
    start = plan->cells.at(std::min<std::size_t>(plan->cells.size() - 1, 4));
    if (start == goal) break;
    std::vector<CellChange> changes;
    const CellIndex centre = round % 2 == 0 ? plan->cells.at(std::min<std::size_t>(plan->cells.size() - 1, 9))
                                            : CellIndex{px(rng), py(rng)};
    for (int i = 0; i < 12; ++i) {
      const CellIndex c{centre.ix + i % 4 - 2, centre.iy + i / 4 - 1};
      if (!grid.contains(c) || c == start || c == goal) continue;
      int v = cost(rng);
      if (v > 200) v = grid::kNav2Lethal;
      grid.setCost(c, static_cast<std::uint8_t>(v));
      changes.push_back({c, static_cast<std::uint8_t>(v)});
    }
    ASSERT_TRUE(planner.updateCells(changes).ok());
  }
}

INSTANTIATE_TEST_SUITE_P(Seeds, DStarLiteSweep, ::testing::Values(1u, 2u, 3u, 4u, 5u, 6u, 7u, 8u));

// What the map does to the planner in the closed loop: whole disks of cells
// (an appearance view, up to 20 m across) turn high-cost or lethal, and back,
// between moves of tens of cells; at times no way is left. After each
// change, D* Lite's answer (path or no path, and its cost) is A*'s.
class DStarLiteDiskSweep : public ::testing::TestWithParam<std::uint32_t> {};

TEST_P(DStarLiteDiskSweep, AgreesWithAStarWhenWholeDisksChange) {
  const std::uint32_t seed = GetParam();
  PlanningGrid grid = test::randomGrid(160, 120, seed, 40);
  const CostModel model{};
  const CellIndex goal{157, 117};
  DStarLitePlanner planner(model);
  planner.setGrid(grid);
  planner.setGoal(goal);
  CellIndex start{1, 1};
  std::mt19937 rng(seed * 104729u);
  std::uniform_int_distribution<int> px(0, 159), py(0, 119), radius(3, 40), kind(0, 3), step(1, 15);
  int no_path_rounds = 0;
  for (int round = 0; round < 40; ++round) {
    auto plan = planner.plan(start);
    auto expected = referencePlan(grid, model, start, goal);
    ASSERT_EQ(plan.ok(), expected.ok()) << "seed " << seed << " round " << round << ": "
                                        << (plan.ok() ? expected.error().message : plan.error().message);
    if (plan.ok()) {
      expectValidPath(*plan, grid, start, goal, model);
      ASSERT_EQ(plan->cost_units, expected->cost_units) << "seed " << seed << " round " << round;
      start = plan->cells.at(std::min<std::size_t>(plan->cells.size() - 1, static_cast<std::size_t>(step(rng))));
      if (start == goal) break;
    } else {
      ++no_path_rounds;
    }
    // A disk near the path (or anywhere) turns lethal, high, free or back to the field.
    const CellIndex centre = plan.ok() && round % 2 == 0
                                 ? plan->cells.at(std::min<std::size_t>(plan->cells.size() - 1, 30))
                                 : CellIndex{px(rng), py(rng)};
    const int r = radius(rng), k = kind(rng);
    std::vector<CellChange> changes;
    for (int dy = -r; dy <= r; ++dy) {
      for (int dx = -r; dx <= r; ++dx) {
        const CellIndex c{centre.ix + dx, centre.iy + dy};
        if (dx * dx + dy * dy > r * r || !grid.contains(c) || c == start || c == goal) continue;
        const std::uint8_t v = k == 0 ? grid::kNav2Lethal : k == 1 ? std::uint8_t{200} : k == 2 ? std::uint8_t{0}
                                                                                        : static_cast<std::uint8_t>((dx + dy) & 0x7f);
        if (grid.cost(c) == v) continue;
        grid.setCost(c, v);
        changes.push_back({c, v});
      }
    }
    ASSERT_TRUE(planner.updateCells(changes).ok());
  }
  RecordProperty("no_path_rounds", no_path_rounds);
}

INSTANTIATE_TEST_SUITE_P(Seeds, DStarLiteDiskSweep, ::testing::Values(11u, 12u, 13u, 14u, 15u, 16u, 17u, 18u, 19u, 20u));

TEST(DStarLite, ReportsNoPathAndRecoversWhenTheWayReopens) {
  PlanningGrid grid = freeGrid(30, 20);
  fillRect(grid, 15, 0, 15, 19, grid::kNav2Lethal);
  DStarLitePlanner planner{CostModel{}};
  planner.setGrid(grid);
  planner.setGoal({25, 10});
  auto none = planner.plan({5, 10});
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.error().message.find("no path"), std::string::npos);
  const CellChange opened[] = {{{15, 10}, 0}, {{15, 11}, 0}};
  ASSERT_TRUE(planner.updateCells(opened).ok());
  auto plan = planner.plan({6, 10});
  ASSERT_TRUE(plan.ok()) << plan.error().message;
  EXPECT_NEAR(plan->cost, 1.9, 1e-5);  // straight through the opening
  // A new goal starts over.
  planner.setGoal({25, 11});
  auto other = planner.plan({6, 10});
  ASSERT_TRUE(other.ok());
  EXPECT_NEAR(other->cost, 0.1 * (18 + std::numbers::sqrt2), 1e-5);
  // Blocked goal and out-of-grid changes are errors.
  const CellChange block_goal{{25, 11}, grid::kNav2Lethal};
  ASSERT_TRUE(planner.updateCells({&block_goal, 1}).ok());
  EXPECT_NE(planner.plan({6, 10}).error().message.find("goal cell (25, 11) is blocked"), std::string::npos);
  const CellChange outside{{30, 0}, 0};
  EXPECT_FALSE(planner.updateCells({&outside, 1}).ok());
}

TEST(DStarLite, CreatedFromConfigByName) {
  PlannerAlgorithm a{};
  ASSERT_TRUE(parseAlgorithm("dstar_lite", a));
  EXPECT_EQ(a, PlannerAlgorithm::kDStarLite);
  ASSERT_TRUE(parseAlgorithm("astar", a));
  EXPECT_EQ(a, PlannerAlgorithm::kAStar);
  EXPECT_FALSE(parseAlgorithm("dijkstra", a));
  auto planner = PathPlanner::create(PlannerConfig{PlannerAlgorithm::kDStarLite, {}});
  ASSERT_TRUE(planner.ok());
  EXPECT_EQ((*planner)->algorithm(), PlannerAlgorithm::kDStarLite);
  EXPECT_FALSE(PathPlanner::create(PlannerConfig{PlannerAlgorithm::kAStar, CostModel{-2.0, 0, 253}}).ok());
}

}  // namespace
}  // namespace farsight::planner
