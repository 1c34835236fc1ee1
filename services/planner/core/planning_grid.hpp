#pragma once
// PlanningGrid: the 2-D cost grid the planners search, in Nav2 costmap
// semantics (common/grid/cost.hpp): 0 free ... 252 costly, 253 inscribed,
// 254 lethal, 255 unknown. Row-major like nav2_msgs/Costmap: cell (ix, iy)
// is costs()[iy * width + ix]; its square covers
// [ox + ix*r, ox + (ix+1)*r) x [oy + iy*r, oy + (iy+1)*r) in the grid's frame
// (origin (ox, oy) = the corner of cell (0, 0), r = resolution), i.e. the
// shared cell convention of common/grid/cell_index.hpp shifted by the origin.
//
// inflate() grows lethal cells by a robot radius; changedCells() lists what
// differs between two grids of the same geometry, for incremental replanning.
// A PlanningGrid is a plain value; const access is thread safe.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "common/core/result.hpp"
#include "common/grid/cell_index.hpp"
#include "common/grid/cost.hpp"

namespace farsight::planner {

using grid::CellIndex;

class PlanningGrid {
 public:
  PlanningGrid() = default;  // 0 x 0: contains no cell

  // Errors: width or height < 1, resolution not a positive finite number,
  // non-finite origin, or cost.size() != width * height.
  static Result<PlanningGrid> create(int width, int height, double resolution_m, const Eigen::Vector2d& origin_m,
                                     std::vector<std::uint8_t> cost);
  // Every cell set to `cost` (same errors, less the size check).
  static Result<PlanningGrid> filled(int width, int height, double resolution_m, const Eigen::Vector2d& origin_m,
                                     std::uint8_t cost);

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_m_; }         // [m]
  const Eigen::Vector2d& origin() const { return origin_m_; }  // corner of cell (0, 0) [m]
  std::size_t size() const { return cost_.size(); }

  bool contains(CellIndex c) const { return c.ix >= 0 && c.iy >= 0 && c.ix < width_ && c.iy < height_; }
  // Row-major index of a contained cell, and back.
  std::size_t index(CellIndex c) const {
    return static_cast<std::size_t>(c.iy) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(c.ix);
  }
  CellIndex cellAt(std::size_t index) const {
    return {static_cast<std::int32_t>(index % static_cast<std::size_t>(width_)),
            static_cast<std::int32_t>(index / static_cast<std::size_t>(width_))};
  }

  // Cost of a contained cell.
  std::uint8_t cost(CellIndex c) const { return cost_[index(c)]; }
  void setCost(CellIndex c, std::uint8_t cost) { cost_[index(c)] = cost; }
  std::span<const std::uint8_t> costs() const { return cost_; }

  // The cell holding world point p [m], or nullopt when p is outside the
  // grid or not finite.
  std::optional<CellIndex> cellOf(const Eigen::Vector2d& p_m) const;
  // Centre of a cell [m] (any index, contained or not).
  Eigen::Vector2d cellCenter(CellIndex c) const { return origin_m_ + grid::cellCenter(c, resolution_m_); }

  // Same size, resolution and origin: cell indices mean the same places.
  bool sameGeometry(const PlanningGrid& other) const;

 private:
  int width_ = 0;
  int height_ = 0;
  double resolution_m_ = 1.0;
  Eigen::Vector2d origin_m_ = Eigen::Vector2d::Zero();
  std::vector<std::uint8_t> cost_;
};

// Lethal-cell inflation by the robot's size, as nav2's inflation layer does
// it: a cell whose centre lies within radius_m of a lethal (254) cell's
// centre becomes inscribed (253: the robot would touch the obstacle); beyond
// that, over falloff_m, a cost falling linearly from 252 to 0 is kept where
// it exceeds the cell's own (paths keep a margin). Unknown cells (255) become
// inscribed within radius_m and otherwise stay unknown.
struct InflationConfig {
  double radius_m = 0.0;   // 0: no inflation
  double falloff_m = 0.0;  // 0: no cost gradient beyond the radius
  Status validate() const;
};

PlanningGrid inflate(const PlanningGrid& grid, const InflationConfig& config);

// `grid` grown on its own cell lattice until it holds point p with
// `margin_m` around it; the added cells are unknown (255). A grid that
// already holds p (with the margin) comes back unchanged. Errors: p not
// finite, or the grown grid would exceed max_cells.
Result<PlanningGrid> extendToCover(const PlanningGrid& grid, const Eigen::Vector2d& p_m, double margin_m,
                                   std::size_t max_cells);

// One cell's new cost.
struct CellChange {
  CellIndex cell;
  std::uint8_t cost = 0;
  friend bool operator==(const CellChange&, const CellChange&) = default;
};

// The cells of `after` whose cost differs from `before`, in index order.
// Error: the grids differ in geometry.
Result<std::vector<CellChange>> changedCells(const PlanningGrid& before, const PlanningGrid& after);

}  // namespace farsight::planner
