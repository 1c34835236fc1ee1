#pragma once
// A* on the 8-connected cost grid (grid_graph.hpp): forward search from the
// start with the octile heuristic, ties on f broken towards the goal (smaller
// h first), so equal-cost paths come out the same every run. Every plan()
// searches from scratch; buffers are reused between calls.
// Not thread safe.

#include <cstdint>
#include <optional>
#include <vector>

#include "services/planner/core/indexed_heap.hpp"
#include "services/planner/core/path_planner.hpp"

namespace farsight::planner {

class AStarPlanner final : public PathPlanner {
 public:
  // `model` must be valid (CostModel::validate).
  explicit AStarPlanner(const CostModel& model) : model_(model), graph_(grid_, model_) {}
  AStarPlanner(const AStarPlanner&) = delete;  // graph_ points into grid_
  AStarPlanner& operator=(const AStarPlanner&) = delete;

  PlannerAlgorithm algorithm() const override { return PlannerAlgorithm::kAStar; }
  void setGrid(PlanningGrid grid) override { grid_ = std::move(grid); }
  Status updateCells(std::span<const CellChange> changes) override { return applyChanges(grid_, changes); }
  void setGoal(CellIndex goal) override { goal_ = goal; }
  Result<Plan> plan(CellIndex start) override;
  const PlanningGrid& grid() const override { return grid_; }

 private:
  PlanningGrid grid_;
  CostModel model_;
  GridGraph graph_;
  std::optional<CellIndex> goal_;
  std::vector<Cost> g_;
  std::vector<std::uint32_t> parent_;
  std::vector<std::uint8_t> closed_;
  IndexedHeap open_;
};

}  // namespace farsight::planner
