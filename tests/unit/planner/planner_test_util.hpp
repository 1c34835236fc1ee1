#pragma once
// Shared worlds of the planner tests: grids built from rectangles, seeded
// random obstacle fields, a kinematic unicycle.

#include <cmath>
#include <cstdint>
#include <random>

#include "services/planner/core/path_follower.hpp"
#include "services/planner/core/planning_grid.hpp"

namespace farsight::planner::test {

inline PlanningGrid freeGrid(int width, int height, double resolution_m = 0.1,
                             Eigen::Vector2d origin_m = Eigen::Vector2d::Zero(), std::uint8_t cost = 0) {
  return PlanningGrid::filled(width, height, resolution_m, origin_m, cost).value();
}

// Sets cells [x0, x1] x [y0, y1] (inclusive, clipped) to `cost`.
inline void fillRect(PlanningGrid& grid, int x0, int y0, int x1, int y1, std::uint8_t cost) {
  for (int y = std::max(0, y0); y <= std::min(grid.height() - 1, y1); ++y)
    for (int x = std::max(0, x0); x <= std::min(grid.width() - 1, x1); ++x) grid.setCost({x, y}, cost);
}

// A seeded field: random costs 0..150 on every cell and `blobs` lethal
// squares of side 2..side_max, keeping the corners (3 x 3) free.
inline PlanningGrid randomGrid(int width, int height, std::uint32_t seed, int blobs, int side_max = 6) {
  PlanningGrid grid = freeGrid(width, height);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> cost(0, 150);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) grid.setCost({x, y}, static_cast<std::uint8_t>(cost(rng)));
  std::uniform_int_distribution<int> px(0, width - 1), py(0, height - 1), side(2, side_max);
  for (int i = 0; i < blobs; ++i) {
    const int x = px(rng), y = py(rng), s = side(rng);
    fillRect(grid, x, y, x + s - 1, y + s - 1, grid::kNav2Lethal);
  }
  fillRect(grid, 0, 0, 2, 2, 0);
  fillRect(grid, width - 3, height - 3, width - 1, height - 1, 0);
  return grid;
}

// Exact unicycle motion over dt under a constant command.
inline Pose2D integrate(const Pose2D& p, const VelocityCommand& cmd, double dt) {
  Pose2D q = p;
  const double w = cmd.angular_rps, v = cmd.linear_mps;
  if (std::abs(w) < 1e-9) {
    q.x_m += v * dt * std::cos(p.yaw_rad);
    q.y_m += v * dt * std::sin(p.yaw_rad);
  } else {
    q.yaw_rad = p.yaw_rad + w * dt;
    q.x_m += v / w * (std::sin(q.yaw_rad) - std::sin(p.yaw_rad));
    q.y_m -= v / w * (std::cos(q.yaw_rad) - std::cos(p.yaw_rad));
  }
  return q;
}

}  // namespace farsight::planner::test
