#include "services/planner/core/astar_planner.hpp"

#include <algorithm>
#include <string>

namespace farsight::planner {

Result<Plan> AStarPlanner::plan(CellIndex start) {
  if (!goal_) return makeError("no goal set");
  const CellIndex goal = *goal_;
  if (Status s = checkEndpoints(graph_, start, goal); !s) return s.error();

  const std::size_t n = grid_.size();
  g_.assign(n, kInfiniteCost);
  parent_.resize(n);
  closed_.assign(n, 0);
  open_.reset(n);

  const auto startId = static_cast<std::uint32_t>(grid_.index(start));
  const auto goalId = static_cast<std::uint32_t>(grid_.index(goal));
  g_[startId] = 0;
  parent_[startId] = startId;
  {
    const Cost h = GridGraph::heuristic(start, goal);
    open_.push(startId, {h, h});
  }
  Plan plan;
  while (!open_.empty()) {
    const std::uint32_t u = open_.pop();
    closed_[u] = 1;
    ++plan.expansions;
    if (u == goalId) break;
    const CellIndex cu = grid_.cellAt(u);
    for (int dir = 0; dir < GridGraph::kNeighbours; ++dir) {
      CellIndex cv;
      const Cost c = graph_.stepCost(cu, dir, cv);
      if (c == kInfiniteCost) continue;
      const auto v = static_cast<std::uint32_t>(grid_.index(cv));
      if (closed_[v]) continue;  // a consistent heuristic never reopens a closed cell
      const Cost g = g_[u] + c;
      if (g < g_[v]) {
        g_[v] = g;
        parent_[v] = u;
        const Cost h = GridGraph::heuristic(cv, goal);
        open_.push(v, {g + h, h});  // ties on f: nearer the goal first
      }
    }
  }
  if (!closed_[goalId]) {
    return makeError("no path from (" + std::to_string(start.ix) + ", " + std::to_string(start.iy) + ") to (" +
                     std::to_string(goal.ix) + ", " + std::to_string(goal.iy) + ")");
  }
  for (std::uint32_t v = goalId;; v = parent_[v]) {
    plan.cells.push_back(grid_.cellAt(v));
    if (v == startId) break;
  }
  std::reverse(plan.cells.begin(), plan.cells.end());
  plan.cost_units = g_[goalId];
  plan.cost = graph_.toMetres(plan.cost_units);
  return plan;
}

}  // namespace farsight::planner
