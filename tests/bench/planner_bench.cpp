// farsight-bench-planner: A* from scratch next to D* Lite replanning on a
// large seeded grid, as a robot drives along its path and obstacles appear
// on the path ahead of it. Prints key=value lines, both planners side by side.
//
//   farsight-bench-planner [--size 500] [--seed 1] [--replans 20] ...

#include "common/core/cli11.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "services/planner/core/astar_planner.hpp"
#include "services/planner/core/dstar_lite_planner.hpp"
#include "services/planner/core/planning_grid.hpp"

namespace {

using farsight::planner::AStarPlanner;
using farsight::planner::CellChange;
using farsight::planner::CellIndex;
using farsight::planner::CostModel;
using farsight::planner::DStarLitePlanner;
using farsight::planner::Plan;
using farsight::planner::PlanningGrid;
namespace grid = farsight::grid;

double msSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

struct Stats {
  std::vector<double> ms;
  std::vector<double> expansions;
  static double mean(const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return v.empty() ? 0.0 : s / static_cast<double>(v.size());
  }
  static double percentile(std::vector<double> v, double q) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[static_cast<std::size_t>(std::lround(q * static_cast<double>(v.size() - 1)))];
  }
  void print(const char* name) const {
    std::printf("%s_replan_ms_mean=%.3f\n%s_replan_ms_p50=%.3f\n%s_replan_ms_max=%.3f\n%s_replan_expansions_mean=%.0f\n",
                name, mean(ms), name, percentile(ms, 0.5), name, percentile(ms, 1.0), name, mean(expansions));
  }
};

}  // namespace

int main(int argc, char** argv) {
  int size = 500;
  double resolution_m = 0.1;
  std::uint32_t seed = 1;
  int replans = 20;
  int step_cells = 10;
  int ahead_cells = 20;
  int block_side = 5;
  double obstacle_share = 0.06;
  CLI::App app("A* and D* Lite replanning times on a seeded grid (key=value)", "farsight-bench-planner");
  app.add_option("--size", size, "Grid side [cells]")->check(CLI::Range(20, 5000))->capture_default_str();
  app.add_option("--resolution", resolution_m, "Cell size [m]")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--seed", seed, "Obstacle field seed")->capture_default_str();
  app.add_option("--replans", replans, "Replans after the first plan")->check(CLI::Range(1, 10000))->capture_default_str();
  app.add_option("--step-cells", step_cells, "Cells the robot drives between replans")->check(CLI::Range(1, 1000))
      ->capture_default_str();
  app.add_option("--ahead-cells", ahead_cells, "How far ahead on the path the new obstacle appears [cells]")
      ->check(CLI::Range(1, 1000))->capture_default_str();
  app.add_option("--block-side", block_side, "Side of the square obstacle that appears [cells]")
      ->check(CLI::Range(1, 100))->capture_default_str();
  app.add_option("--obstacle-share", obstacle_share, "Share of cells covered by random lethal squares")
      ->check(CLI::Range(0.0, 0.3))->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  // Costs 0..150 everywhere, lethal squares of side 2..12 up to the share, free corners.
  std::mt19937 rng(seed);
  PlanningGrid map = PlanningGrid::filled(size, size, resolution_m, Eigen::Vector2d::Zero(), 0).value();
  std::uniform_int_distribution<int> cost(0, 150), pos(0, size - 1), side(2, 12);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) map.setCost({x, y}, static_cast<std::uint8_t>(cost(rng)));
  const auto target = static_cast<std::size_t>(obstacle_share * size * size);
  std::size_t lethal = 0;
  while (lethal < target) {
    const int x0 = pos(rng), y0 = pos(rng), s = side(rng);
    for (int y = y0; y < std::min(size, y0 + s); ++y)
      for (int x = x0; x < std::min(size, x0 + s); ++x)
        if (map.cost({x, y}) != grid::kNav2Lethal) {
          map.setCost({x, y}, grid::kNav2Lethal);
          ++lethal;
        }
  }
  const CellIndex goal{size - 3, size - 3};
  CellIndex start{2, 2};
  for (const CellIndex c : {start, goal})
    for (int dy = -2; dy <= 2; ++dy)
      for (int dx = -2; dx <= 2; ++dx) map.setCost({c.ix + dx, c.iy + dy}, 0);

  auto t0 = std::chrono::steady_clock::now();
  const PlanningGrid inflated = farsight::planner::inflate(map, {0.45, 0.6});
  const double inflate_ms = msSince(t0);
  t0 = std::chrono::steady_clock::now();
  const auto diff = farsight::planner::changedCells(map, inflated);
  const double diff_ms = msSince(t0);

  const CostModel model;
  AStarPlanner astar(model);
  DStarLitePlanner dstar(model);
  astar.setGrid(map);
  dstar.setGrid(map);
  astar.setGoal(goal);
  dstar.setGoal(goal);

  std::printf("grid=%dx%d\nresolution_m=%g\nseed=%u\nlethal_cells=%zu\n", size, size, resolution_m, seed, lethal);
  std::printf("inflate_ms=%.3f\nchanged_cells_diff_ms=%.3f\ninflation_changed_cells=%zu\n", inflate_ms, diff_ms,
              diff->size());
  t0 = std::chrono::steady_clock::now();
  auto a0 = astar.plan(start);
  const double astar_ms = msSince(t0);
  t0 = std::chrono::steady_clock::now();
  auto d0 = dstar.plan(start);
  const double dstar_ms = msSince(t0);
  if (!a0 || !d0) {
    std::fprintf(stderr, "no initial path: %s\n", (!a0 ? a0.error() : d0.error()).message.c_str());
    return 1;
  }
  std::printf("astar_initial_ms=%.3f\nastar_initial_expansions=%zu\ndstar_initial_ms=%.3f\ndstar_initial_expansions=%zu\n"
              "initial_cost=%.4f\ninitial_cost_difference=%.3g\n",
              astar_ms, a0->expansions, dstar_ms, d0->expansions, d0->cost, std::abs(a0->cost - d0->cost));

  Stats a_stats, d_stats;
  double worst_mismatch = 0.0;
  int done = 0;
  Plan path = *d0;
  for (int r = 0; r < replans; ++r) {
    if (path.cells.size() <= static_cast<std::size_t>(step_cells + ahead_cells + block_side)) break;  // near the goal
    start = path.cells[static_cast<std::size_t>(step_cells)];
    const CellIndex centre = path.cells[static_cast<std::size_t>(step_cells + ahead_cells)];
    std::vector<CellChange> changes;
    for (int dy = -block_side / 2; dy <= block_side / 2; ++dy) {
      for (int dx = -block_side / 2; dx <= block_side / 2; ++dx) {
        const CellIndex c{centre.ix + dx, centre.iy + dy};
        if (!map.contains(c) || c == start || c == goal || map.cost(c) == grid::kNav2Lethal) continue;
        map.setCost(c, grid::kNav2Lethal);
        changes.push_back({c, grid::kNav2Lethal});
      }
    }
    t0 = std::chrono::steady_clock::now();
    (void)dstar.updateCells(changes);
    auto d = dstar.plan(start);
    d_stats.ms.push_back(msSince(t0));
    t0 = std::chrono::steady_clock::now();
    (void)astar.updateCells(changes);
    auto a = astar.plan(start);
    a_stats.ms.push_back(msSince(t0));
    if (!a || !d) {
      std::fprintf(stderr, "replan %d failed: %s\n", r, (!a ? a.error() : d.error()).message.c_str());
      return 1;
    }
    d_stats.expansions.push_back(static_cast<double>(d->expansions));
    a_stats.expansions.push_back(static_cast<double>(a->expansions));
    worst_mismatch = std::max(worst_mismatch, std::abs(a->cost - d->cost));
    path = std::move(*d);
    ++done;
  }
  std::printf("replans=%d\nstep_cells=%d\nahead_cells=%d\nblock_side=%d\n", done, step_cells, ahead_cells, block_side);
  a_stats.print("astar");
  d_stats.print("dstar");
  std::printf("replan_speedup=%.2f\nreplan_cost_difference_max=%.3g\n",
              Stats::mean(d_stats.ms) > 0 ? Stats::mean(a_stats.ms) / Stats::mean(d_stats.ms) : 0.0, worst_mismatch);
  return 0;
}
