#include "services/planner/core/grid_graph.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace farsight::planner {

Status CostModel::validate() const {
  if (!(cost_weight >= 0.0 && cost_weight <= 1000.0)) return makeError("cost_weight: must be within 0..1000");
  if (blocked_cost == 0) return makeError("blocked_cost: must be > 0 (0 would block every cell)");
  return okStatus();
}

GridGraph::GridGraph(const PlanningGrid& grid, const CostModel& model) : grid_(&grid) {
  const double half_straight = 0.5 * static_cast<double>(kStraightUnits);
  const double half_diagonal = 0.5 * static_cast<double>(kStraightUnits) * std::numbers::sqrt2;
  for (int c = 0; c < 256; ++c) {
    const int effective = c == grid::kNav2Unknown ? model.unknown_cost : c;
    const auto i = static_cast<std::size_t>(c);
    if (effective >= model.blocked_cost) {
      half_straight_[i] = half_diagonal_[i] = kInfiniteCost;
      continue;
    }
    const double m = 1.0 + model.cost_weight * std::min(effective, 252) / 252.0;
    // Never below the free-ground half step, so the octile heuristic stays consistent.
    half_straight_[i] = std::max<Cost>(kStraightUnits / 2, std::llround(half_straight * m));
    half_diagonal_[i] = std::max<Cost>((kDiagonalUnits + 1) / 2, std::llround(half_diagonal * m));
  }
}

Cost pathCost(const GridGraph& graph, const std::vector<CellIndex>& cells) {
  Cost total = 0;
  if (!cells.empty() && !graph.grid().contains(cells.front())) return kInfiniteCost;
  for (std::size_t i = 1; i < cells.size(); ++i) {
    const int dx = cells[i].ix - cells[i - 1].ix, dy = cells[i].iy - cells[i - 1].iy;
    int dir = -1;
    for (int d = 0; d < GridGraph::kNeighbours; ++d) {
      if (GridGraph::kDx[static_cast<std::size_t>(d)] == dx && GridGraph::kDy[static_cast<std::size_t>(d)] == dy) dir = d;
    }
    if (dir < 0) return kInfiniteCost;
    CellIndex next;
    total = addCost(total, graph.stepCost(cells[i - 1], dir, next));
  }
  return total;
}

}  // namespace farsight::planner
