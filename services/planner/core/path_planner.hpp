#pragma once
// PathPlanner: the role both grid planners play for the navigator — hold a
// grid and a goal, take cell changes as the map updates, and plan from
// wherever the robot now is. Built from config:
//   kAStar      (astar_planner.hpp): searches from scratch on every plan().
//   kDStarLite  (dstar_lite_planner.hpp): Koenig & Likhachev's incremental
//               search; plan() repairs the previous search after moves and
//               changes instead of starting over.
// Both search the 8-connected graph of grid_graph.hpp and return a
// least-cost path under the same CostModel.
// Not thread safe.

#include <cstddef>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "common/core/result.hpp"
#include "services/planner/core/grid_graph.hpp"
#include "services/planner/core/planning_grid.hpp"

namespace farsight::planner {

enum class PlannerAlgorithm { kAStar, kDStarLite };
const char* toString(PlannerAlgorithm algorithm);  // "astar", "dstar_lite"
bool parseAlgorithm(std::string_view name, PlannerAlgorithm& out);

struct PlannerConfig {
  PlannerAlgorithm algorithm = PlannerAlgorithm::kDStarLite;
  CostModel cost;
  Status validate() const { return cost.validate(); }
};

struct Plan {
  std::vector<CellIndex> cells;  // start first, goal last; neighbours in the 8-connected sense
  Cost cost_units = 0;           // sum of step costs, exact (grid_graph.hpp)
  double cost = 0.0;             // the same in metres of free travel
  std::size_t expansions = 0;    // vertices this plan() call expanded
};

class PathPlanner {
 public:
  virtual ~PathPlanner() = default;
  // Errors: an invalid config (names the field).
  static Result<std::unique_ptr<PathPlanner>> create(const PlannerConfig& config);

  virtual PlannerAlgorithm algorithm() const = 0;
  // A new map: replaces the grid and forgets all search state.
  virtual void setGrid(PlanningGrid grid) = 0;
  // New costs for some cells of the current grid. Error (nothing applied):
  // a cell outside the grid.
  virtual Status updateCells(std::span<const CellChange> changes) = 0;
  // A new goal cell; forgets the search state of the old one.
  virtual void setGoal(CellIndex goal) = 0;
  // The least-cost path from `start` to the goal. Errors, in words: no grid
  // or goal yet, start or goal outside the grid or blocked, no path.
  virtual Result<Plan> plan(CellIndex start) = 0;
  virtual const PlanningGrid& grid() const = 0;
};

// Checks a planning request against a graph (shared by the planners).
Status checkEndpoints(const GridGraph& graph, CellIndex start, CellIndex goal);
// Applies `changes` to `grid` after checking every cell is inside it.
Status applyChanges(PlanningGrid& grid, std::span<const CellChange> changes);

}  // namespace farsight::planner
