#include "tools/farsight/truth_route.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/grid/cost.hpp"
#include "services/planner/core/path_planner.hpp"
#include "services/planner/core/planning_grid.hpp"

namespace farsight::cli {

Result<TruthRoute> planTruthRoute(const sim::Scenario& scenario, const sim::World& world,
                                  const planner::NavigatorConfig& navigation, double resolution_m) {
  const auto inBounds = [&](const Eigen::Vector2d& p) {
    return (p.array() >= scenario.bounds_min_map.array()).all() && (p.array() <= scenario.bounds_max_map.array()).all();
  };
  if (!inBounds(scenario.start_map) || !inBounds(scenario.goal_map)) {
    return makeError("truth route: start or goal lies outside the scenario's bounds");
  }
  const Eigen::Vector2d extent = scenario.bounds_max_map - scenario.bounds_min_map;
  const sim::CostGrid truth =
      world.groundTruthCostGrid(0.5 * (scenario.bounds_min_map + scenario.bounds_max_map), extent.maxCoeff(), resolution_m);
  std::vector<std::uint8_t> nav2(static_cast<std::size_t>(truth.cost.total()));
  for (int r = 0; r < truth.cost.rows; ++r) {
    for (int c = 0; c < truth.cost.cols; ++c) {
      const std::uint8_t cost = truth.cost.at<std::uint8_t>(r, c);
      nav2[static_cast<std::size_t>(r) * static_cast<std::size_t>(truth.cost.cols) + static_cast<std::size_t>(c)] =
          grid::toNav2Cost(cost, true, cost >= grid::kCostLethal);
    }
  }
  auto grid = planner::PlanningGrid::create(truth.cost.cols, truth.cost.rows, resolution_m, truth.origin_map, std::move(nav2));
  if (!grid) return grid.error();
  planner::PlanningGrid inflated = planner::inflate(*grid, navigation.inflation);
  const auto start = inflated.cellOf(scenario.start_map);
  const auto goal = inflated.cellOf(scenario.goal_map);
  if (!start || !goal) return makeError("truth route: start or goal lies outside the ground-truth grid");

  planner::PlannerConfig config = navigation.planner;
  config.algorithm = planner::PlannerAlgorithm::kAStar;
  auto astar = planner::PathPlanner::create(config);
  if (!astar) return astar.error();
  (*astar)->setGrid(std::move(inflated));
  (*astar)->setGoal(*goal);
  auto plan = (*astar)->plan(*start);
  if (!plan) return makeError("truth route: " + plan.error().message);

  // An 8-connected path zig-zags (up to 8 % longer than the line it
  // follows); a robot's follower cuts those corners. Pull the path taut:
  // from each kept cell, jump to the farthest later one the straight segment
  // reaches over cells no costlier than the dearest cell the path itself
  // crossed between them.
  const planner::PlanningGrid& g = (*astar)->grid();
  const std::vector<grid::CellIndex>& cells = plan->cells;
  const auto segmentWithin = [&](std::size_t i, std::size_t j, std::uint8_t ceiling) {
    const Eigen::Vector2d a = g.cellCenter(cells[i]), b = g.cellCenter(cells[j]);
    const int steps = static_cast<int>(std::ceil(4.0 * (b - a).norm() / g.resolution()));
    for (int k = 1; k < steps; ++k) {
      const auto c = g.cellOf(a + (b - a) * (static_cast<double>(k) / steps));
      if (!c || g.cost(*c) > ceiling) return false;
    }
    return true;
  };
  TruthRoute route;
  route.cost_m = plan->cost;
  route.points_map.push_back(g.cellCenter(cells.front()));
  for (std::size_t i = 0; i + 1 < cells.size();) {
    std::size_t best = i + 1;
    std::uint8_t ceiling = std::max(g.cost(cells[i]), g.cost(cells[i + 1]));
    for (std::size_t j = i + 2; j < cells.size(); ++j) {
      ceiling = std::max(ceiling, g.cost(cells[j]));
      if (segmentWithin(i, j, ceiling)) best = j;
    }
    const Eigen::Vector2d p = g.cellCenter(cells[best]);
    route.length_m += (p - route.points_map.back()).norm();
    route.points_map.push_back(p);
    i = best;
  }
  return route;
}

}  // namespace farsight::cli
