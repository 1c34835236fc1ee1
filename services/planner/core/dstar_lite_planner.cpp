#include "services/planner/core/dstar_lite_planner.hpp"

#include <algorithm>
#include <string>

namespace farsight::planner {

void DStarLitePlanner::setGrid(PlanningGrid grid) {
  grid_ = std::move(grid);
  initialized_ = false;
}

void DStarLitePlanner::setGoal(CellIndex goal) {
  goal_ = goal;
  initialized_ = false;
}

Status DStarLitePlanner::updateCells(std::span<const CellChange> changes) {
  if (Status s = applyChanges(grid_, changes); !s) return s;
  if (!initialized_) return okStatus();  // the next plan() starts from scratch anyway
  for (const CellChange& change : changes) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const CellIndex c{change.cell.ix + dx, change.cell.iy + dy};
        if (!grid_.contains(c)) continue;
        const std::uint32_t s = id(c);
        if (is_pending_[s]) continue;
        is_pending_[s] = 1;
        pending_.push_back(s);
      }
    }
  }
  return okStatus();
}

// [min(g, rhs) + h(s_start, s) + k_m; min(g, rhs)]  (D* Lite, CalculateKey)
HeapKey DStarLitePlanner::calculateKey(std::uint32_t s) const {
  const Cost m = std::min(g_[s], rhs_[s]);
  return {addCost(m, GridGraph::heuristic(start_, grid_.cellAt(s)) + km_), m};
}

Cost DStarLitePlanner::minSuccessor(std::uint32_t s) const {
  const CellIndex cs = grid_.cellAt(s);
  Cost best = kInfiniteCost;
  for (int dir = 0; dir < GridGraph::kNeighbours; ++dir) {
    CellIndex next;
    const Cost c = graph_.stepCost(cs, dir, next);
    if (c == kInfiniteCost) continue;
    best = std::min(best, addCost(c, g_[grid_.index(next)]));
  }
  return best;
}

// UpdateVertex: queue s exactly when it is locally inconsistent.
void DStarLitePlanner::updateVertex(std::uint32_t s) {
  if (g_[s] != rhs_[s]) open_.push(s, calculateKey(s));
  else if (open_.contains(s)) open_.remove(s);
}

void DStarLitePlanner::initialize(CellIndex start) {
  const std::size_t n = grid_.size();
  g_.assign(n, kInfiniteCost);
  rhs_.assign(n, kInfiniteCost);
  open_.reset(n);
  pending_.clear();
  is_pending_.assign(n, 0);
  km_ = 0;
  start_ = last_ = start;
  const std::uint32_t goal = id(*goal_);
  rhs_[goal] = 0;
  open_.push(goal, calculateKey(goal));
  initialized_ = true;
}

std::size_t DStarLitePlanner::computeShortestPath() {
  std::size_t expansions = 0;
  const std::uint32_t start = id(start_);
  const std::uint32_t goal = id(*goal_);
  while (!open_.empty() && (open_.topKey() < calculateKey(start) || rhs_[start] > g_[start])) {
    const std::uint32_t u = open_.top();
    const HeapKey k_old = open_.topKey();
    const HeapKey k_new = calculateKey(u);
    if (k_old < k_new) {  // queued before k_m grew: re-queue with its true key
      open_.update(u, k_new);
      continue;
    }
    ++expansions;
    const CellIndex cu = grid_.cellAt(u);
    if (g_[u] > rhs_[u]) {
      // Overconsistent: settle g and relax the predecessors (= neighbours, c is symmetric).
      g_[u] = rhs_[u];
      open_.remove(u);
      for (int dir = 0; dir < GridGraph::kNeighbours; ++dir) {
        CellIndex cs;
        const Cost c = graph_.stepCost(cu, dir, cs);
        if (c == kInfiniteCost) continue;
        const auto s = static_cast<std::uint32_t>(grid_.index(cs));
        if (s != goal) rhs_[s] = std::min(rhs_[s], addCost(c, g_[u]));
        updateVertex(s);
      }
    } else {
      // Underconsistent: g was too low. The paper recomputes rhs only for
      // predecessors whose rhs came through u (rhs(s) == c(s, u) + g_old).
      const Cost g_old = g_[u];
      g_[u] = kInfiniteCost;
      for (int dir = 0; dir < GridGraph::kNeighbours; ++dir) {
        CellIndex cs;
        const Cost c = graph_.stepCost(cu, dir, cs);
        if (c == kInfiniteCost) continue;
        const auto s = static_cast<std::uint32_t>(grid_.index(cs));
        if (s != goal && rhs_[s] == addCost(c, g_old)) rhs_[s] = minSuccessor(s);
        updateVertex(s);
      }
      if (u != goal) rhs_[u] = minSuccessor(u);
      updateVertex(u);
    }
  }
  return expansions;
}

Result<Plan> DStarLitePlanner::plan(CellIndex start) {
  if (!goal_) return makeError("no goal set");
  const CellIndex goal = *goal_;
  if (Status s = checkEndpoints(graph_, start, goal); !s) return s.error();

  if (!initialized_) {
    initialize(start);
  } else {
    // The robot moved from s_last: keys already queued were computed with a
    // heuristic from there; adding h(s_last, s_start) to k_m keeps them lower
    // bounds of the keys computed from the new start (D* Lite, main loop).
    km_ += GridGraph::heuristic(last_, start);
    last_ = start_ = start;
    for (const std::uint32_t s : pending_) {
      is_pending_[s] = 0;
      if (s != id(goal)) rhs_[s] = minSuccessor(s);
      updateVertex(s);
    }
    pending_.clear();
  }
  Plan plan;
  plan.expansions = computeShortestPath();

  const std::uint32_t startId = id(start);
  if (rhs_[startId] == kInfiniteCost) {
    return makeError("no path from (" + std::to_string(start.ix) + ", " + std::to_string(start.iy) + ") to (" +
                     std::to_string(goal.ix) + ", " + std::to_string(goal.iy) + ")");
  }
  // Follow argmin c(s, s') + g(s') from the start; g strictly decreases
  // along it, so it ends at the goal within grid-size steps.
  CellIndex s = start;
  plan.cells.push_back(s);
  while (!(s == goal)) {
    if (plan.cells.size() > grid_.size()) return makeError("D* Lite path extraction did not reach the goal");
    Cost best = kInfiniteCost, step = 0;
    CellIndex best_cell{};
    for (int dir = 0; dir < GridGraph::kNeighbours; ++dir) {
      CellIndex next;
      const Cost c = graph_.stepCost(s, dir, next);
      if (c == kInfiniteCost) continue;
      const Cost total = addCost(c, g_[grid_.index(next)]);
      if (total < best) {
        best = total;
        step = c;
        best_cell = next;
      }
    }
    if (best == kInfiniteCost) return makeError("D* Lite path extraction found no way on from an expanded cell");
    plan.cost_units += step;
    s = best_cell;
    plan.cells.push_back(s);
  }
  plan.cost = graph_.toMetres(plan.cost_units);
  return plan;
}

}  // namespace farsight::planner
