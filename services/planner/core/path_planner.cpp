#include "services/planner/core/path_planner.hpp"

#include <string>

#include "services/planner/core/astar_planner.hpp"
#include "services/planner/core/dstar_lite_planner.hpp"

namespace farsight::planner {
namespace {

std::string describe(CellIndex c) { return "(" + std::to_string(c.ix) + ", " + std::to_string(c.iy) + ")"; }

}  // namespace

const char* toString(PlannerAlgorithm algorithm) {
  switch (algorithm) {
    case PlannerAlgorithm::kAStar: return "astar";
    case PlannerAlgorithm::kDStarLite: return "dstar_lite";
  }
  return "unknown";
}

bool parseAlgorithm(std::string_view name, PlannerAlgorithm& out) {
  if (name == "astar") out = PlannerAlgorithm::kAStar;
  else if (name == "dstar_lite") out = PlannerAlgorithm::kDStarLite;
  else return false;
  return true;
}

Result<std::unique_ptr<PathPlanner>> PathPlanner::create(const PlannerConfig& config) {
  if (Status s = config.validate(); !s) return s.error();
  std::unique_ptr<PathPlanner> planner;
  if (config.algorithm == PlannerAlgorithm::kAStar) planner = std::make_unique<AStarPlanner>(config.cost);
  else planner = std::make_unique<DStarLitePlanner>(config.cost);
  return planner;
}

Status checkEndpoints(const GridGraph& graph, CellIndex start, CellIndex goal) {
  const PlanningGrid& grid = graph.grid();
  const std::string size = std::to_string(grid.width()) + " x " + std::to_string(grid.height());
  if (grid.size() == 0) return makeError("no grid to plan on yet");
  if (!grid.contains(start)) return makeError("start cell " + describe(start) + " is outside the " + size + " grid");
  if (!grid.contains(goal)) return makeError("goal cell " + describe(goal) + " is outside the " + size + " grid");
  if (graph.blocked(start)) {
    return makeError("start cell " + describe(start) + " is blocked (cost " + std::to_string(grid.cost(start)) + ")");
  }
  if (graph.blocked(goal)) {
    return makeError("goal cell " + describe(goal) + " is blocked (cost " + std::to_string(grid.cost(goal)) + ")");
  }
  return okStatus();
}

Status applyChanges(PlanningGrid& grid, std::span<const CellChange> changes) {
  for (const CellChange& change : changes) {
    if (!grid.contains(change.cell)) {
      return makeError("changed cell " + describe(change.cell) + " is outside the " + std::to_string(grid.width()) +
                       " x " + std::to_string(grid.height()) + " grid");
    }
  }
  for (const CellChange& change : changes) grid.setCost(change.cell, change.cost);
  return okStatus();
}

}  // namespace farsight::planner
