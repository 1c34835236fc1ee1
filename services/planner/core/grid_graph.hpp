#pragma once
// The 8-connected graph the planners search over a PlanningGrid, and the
// cost of moving on it (CostModel). Shared by A* and D* Lite so both find
// the same optimum.
//
// Step cost between neighbouring cells u and v (centres `length` apart:
// r or r*sqrt(2)) integrates a per-metre multiplier along the segment, half
// of which lies in each cell:
//     c(u, v) = length * (m(u) + m(v)) / 2,   m(c) = 1 + w * c / 252
// with c the cell's Nav2 cost (unknown cells count as `unknown_cost`) and w
// = `cost_weight`: a cell of cost 252 is (1 + w) times as expensive to cross
// as free ground. c(u, v) = c(v, u). Cells whose cost is >= `blocked_cost`
// (after the unknown substitution) cannot be entered or left, and a diagonal
// step is blocked when either cell beside it is (no squeezing past a corner).
//
// Costs are exact integers (Cost): a straight step on free ground is
// kStraightUnits = 2^20, a diagonal one round(2^20 sqrt 2), each half-step
// rounded once per cell cost, so every half-step is at least its free-ground
// value and the octile distance in the same units is an admissible and
// consistent heuristic. Integers make sums exact and ties exact: D* Lite's
// termination test compares keys that are equal in exact arithmetic, and
// floating-point rounding there breaks the wrong way (a repair stops before
// it reaches the start). toMetres() converts to metres of free travel
// (relative error < 1e-6).

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "common/core/result.hpp"
#include "services/planner/core/planning_grid.hpp"

namespace farsight::planner {

struct CostModel {
  // w [-], at most 1000. 20: a cost-252 cell costs 21x free ground (Nav2
  // NavFn's defaults, neutral 50 + factor 3 x cost, give 16x). Measured on
  // culdesac (sim-test): with w = 3 a wall of high (not lethal) appearance
  // costs was cheaper to cross than the detour, and the robot drove into the
  // cul-de-sac 3 times of 3; with w = 20, once of 3; with w = 20 and unknown
  // cells as cheap as before (unknown_cost 8), 0 of 2.
  double cost_weight = 20.0;
  // Nav2 cost assumed for unknown (255) cells; >= blocked_cost blocks them.
  // 8: unknown ground costs 1.6x free (1 + 20 * 8 / 252), optimistic, as it
  // was at w = 3 with 50; dearer unknown keeps the robot on what it has seen.
  // Known traversable ground (H's low class) is free (common/grid/cost.hpp),
  // so a route over ground the robot has seen or predicted traversable is
  // preferred to the same length of unknown.
  std::uint8_t unknown_cost = 8;
  std::uint8_t blocked_cost = grid::kNav2Inscribed;  // 253: inscribed and lethal cells are obstacles
  // Errors name the field: w negative, not finite or above 1000; blocked_cost 0 (nothing passable).
  Status validate() const;
};

using Cost = std::int64_t;
inline constexpr Cost kInfiniteCost = std::numeric_limits<Cost>::max();
inline constexpr Cost kStraightUnits = Cost{1} << 20;  // a free straight step
inline constexpr Cost kDiagonalUnits = 1482910;        // round(2^20 * sqrt(2)), a free diagonal step

// a + b, staying infinite when either is.
constexpr Cost addCost(Cost a, Cost b) { return a == kInfiniteCost || b == kInfiniteCost ? kInfiniteCost : a + b; }

// A view of one grid under one cost model. Holds a reference: the grid must
// outlive it (and may change between calls). Thread safe for reading.
class GridGraph {
 public:
  static constexpr int kNeighbours = 8;
  // Neighbour order: E, N, W, S, NE, NW, SW, SE (orthogonal first).
  static constexpr std::array<int, kNeighbours> kDx{1, 0, -1, 0, 1, -1, -1, 1};
  static constexpr std::array<int, kNeighbours> kDy{0, 1, 0, -1, 1, 1, -1, -1};

  GridGraph(const PlanningGrid& grid, const CostModel& model);

  const PlanningGrid& grid() const { return *grid_; }
  bool blockedCost(std::uint8_t cost) const { return half_straight_[cost] == kInfiniteCost; }
  bool blocked(std::size_t index) const { return blockedCost(grid_->costs()[index]); }
  bool blocked(CellIndex c) const { return blocked(grid_->index(c)); }

  // Cost of the step from `from` (inside the grid) in direction `dir`
  // (0..7); kInfiniteCost when it leaves the grid or is blocked. `neighbour`
  // receives the target cell.
  Cost stepCost(CellIndex from, int dir, CellIndex& neighbour) const {
    neighbour = {from.ix + kDx[static_cast<std::size_t>(dir)], from.iy + kDy[static_cast<std::size_t>(dir)]};
    if (!grid_->contains(neighbour)) return kInfiniteCost;
    const auto costs = grid_->costs();
    const std::uint8_t cu = costs[grid_->index(from)], cv = costs[grid_->index(neighbour)];
    if (blockedCost(cu) || blockedCost(cv)) return kInfiniteCost;
    if (dir < 4) return half_straight_[cu] + half_straight_[cv];
    // Diagonal: both cells beside the step must be passable.
    if (blockedCost(costs[grid_->index({neighbour.ix, from.iy})]) ||
        blockedCost(costs[grid_->index({from.ix, neighbour.iy})])) {
      return kInfiniteCost;
    }
    return half_diagonal_[cu] + half_diagonal_[cv];
  }

  // Octile distance between cell centres, in Cost units: a lower bound of
  // any path cost between them.
  static Cost heuristic(CellIndex a, CellIndex b) {
    const Cost dx = a.ix > b.ix ? a.ix - b.ix : b.ix - a.ix;
    const Cost dy = a.iy > b.iy ? a.iy - b.iy : b.iy - a.iy;
    const Cost lo = dx < dy ? dx : dy, hi = dx < dy ? dy : dx;
    return kStraightUnits * (hi - lo) + kDiagonalUnits * lo;
  }

  // Cost units -> metres of free travel (+inf stays infinite).
  double toMetres(Cost cost) const {
    return cost == kInfiniteCost ? std::numeric_limits<double>::infinity()
                                 : static_cast<double>(cost) * grid_->resolution() / static_cast<double>(kStraightUnits);
  }

 private:
  const PlanningGrid* grid_;
  // Half a step's cost in a cell of each Nav2 cost value, or kInfiniteCost when blocked.
  std::array<Cost, 256> half_straight_{};
  std::array<Cost, 256> half_diagonal_{};
};

// Sum of step costs along a path of neighbouring cells; kInfiniteCost if a
// cell is outside the grid, a step is blocked or two consecutive cells are
// not neighbours.
Cost pathCost(const GridGraph& graph, const std::vector<CellIndex>& cells);

}  // namespace farsight::planner
