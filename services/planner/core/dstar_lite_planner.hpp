#pragma once
// D* Lite (S. Koenig and M. Likhachev, "D* Lite", AAAI 2002; the optimised
// version, Fig. 4) on the 8-connected cost grid of grid_graph.hpp. It
// searches backwards from the goal, keeping g (cost-to-goal) and its
// one-step lookahead rhs for every cell, and after the robot moved and cells
// changed it repairs only the part of the search those changes affect:
//   - updateCells() applies new costs and queues the cells whose rhs may
//     change (each changed cell and its 8 neighbours: every edge touching a
//     cell, and every diagonal squeezing past it, ends in one of them);
//   - plan(start) raises the key modifier k_m by h(s_last, start) (so keys
//     already queued stay lower bounds), recomputes rhs of the queued cells,
//     runs ComputeShortestPath, and follows argmin c(s, s') + g(s') from the
//     start to the goal.
// The path cost equals A*'s on the same grid (both are optimal); expansions
// are usually far fewer after small changes near the robot.
// Not thread safe.

#include <cstdint>
#include <optional>
#include <vector>

#include "services/planner/core/indexed_heap.hpp"
#include "services/planner/core/path_planner.hpp"

namespace farsight::planner {

class DStarLitePlanner final : public PathPlanner {
 public:
  // `model` must be valid (CostModel::validate).
  explicit DStarLitePlanner(const CostModel& model) : model_(model), graph_(grid_, model_) {}
  DStarLitePlanner(const DStarLitePlanner&) = delete;  // graph_ points into grid_
  DStarLitePlanner& operator=(const DStarLitePlanner&) = delete;

  PlannerAlgorithm algorithm() const override { return PlannerAlgorithm::kDStarLite; }
  void setGrid(PlanningGrid grid) override;
  Status updateCells(std::span<const CellChange> changes) override;
  void setGoal(CellIndex goal) override;
  Result<Plan> plan(CellIndex start) override;
  const PlanningGrid& grid() const override { return grid_; }

 private:
  HeapKey calculateKey(std::uint32_t s) const;
  Cost minSuccessor(std::uint32_t s) const;  // min over s' of c(s, s') + g(s')
  void updateVertex(std::uint32_t s);
  std::size_t computeShortestPath();
  void initialize(CellIndex start);
  std::uint32_t id(CellIndex c) const { return static_cast<std::uint32_t>(grid_.index(c)); }

  PlanningGrid grid_;
  CostModel model_;
  GridGraph graph_;
  std::optional<CellIndex> goal_;
  bool initialized_ = false;  // g, rhs and the queue describe grid_ and goal_
  CellIndex start_{}, last_{};
  Cost km_ = 0;
  std::vector<Cost> g_, rhs_;
  IndexedHeap open_;
  std::vector<std::uint32_t> pending_;  // cells whose rhs must be recomputed
  std::vector<std::uint8_t> is_pending_;
};

}  // namespace farsight::planner
