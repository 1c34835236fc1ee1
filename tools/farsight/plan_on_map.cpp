#include "tools/farsight/plan_on_map.hpp"

#include <cmath>
#include <deque>
#include <limits>
#include <vector>

#include "common/grid/cell_index.hpp"
#include "services/planner/core/grid_graph.hpp"

namespace farsight::cli {
namespace {

using planner::CellIndex;
using planner::GridGraph;
using planner::PlanningGrid;

std::size_t sourceIndex(map::CellSource source) { return static_cast<std::size_t>(source); }

// The layer of the nearest lethal map cell within radius_m of `centre`, if any.
std::optional<map::CellSource> nearestLethalSource(const map::LayeredMap& map, CellIndex centre, double radius_m) {
  const int reach = static_cast<int>(std::ceil(radius_m / map.resolution()));
  std::optional<map::CellSource> best;
  int best_d2 = std::numeric_limits<int>::max();
  for (int dy = -reach; dy <= reach; ++dy) {
    for (int dx = -reach; dx <= reach; ++dx) {
      const int d2 = dx * dx + dy * dy;
      if (d2 >= best_d2 || d2 > reach * reach) continue;
      const map::MergedCell& cell = map.cell({centre.ix + dx, centre.iy + dy});
      if (!cell.known || !cell.lethal) continue;
      best = cell.source;
      best_d2 = d2;
    }
  }
  return best;
}

}  // namespace

const char* sourceName(map::CellSource source) {
  switch (source) {
    case map::CellSource::kNone: return "none";
    case map::CellSource::kStereo: return "stereo";
    case map::CellSource::kAppearance: return "appearance";
    case map::CellSource::kSlip: return "slip";
    case map::CellSource::kLip: return "lip";
  }
  return "unknown";
}

Result<MapPlanReport> planOnMap(const map::LayeredMap& map, const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                                const planner::NavigatorConfig& config) {
  const map::CellBounds window = map.knownBounds();
  if (window.empty()) return makeError("the map knows no cell");
  auto grid = PlanningGrid::create(window.width(), window.height(), map.resolution(), map.windowOrigin(window),
                                   map.nav2Costmap(window));
  if (!grid) return grid.error();
  auto nav = planner::Navigator::create(config);
  if (!nav) return nav.error();
  nav->setMap(std::move(*grid));
  nav->setPose({from.x(), from.y(), 0.0}, 0.0);
  nav->setGoal(to);
  MapPlanReport report;
  auto summary = nav->replan(0.0);
  if (summary) {
    report.planned = true;
    report.summary = *summary;
    report.path = nav->path();
    if (!summary->escaped) return report;
  } else {
    report.why = summary.error().message;
  }

  // What the start can reach on the grid the planner searched.
  const PlanningGrid& planned = nav->plannedGrid();
  const auto start = planned.size() > 0 ? planned.cellOf(from) : std::nullopt;
  if (!start) return report;
  const GridGraph graph(planned, config.planner.cost);
  std::vector<std::uint8_t> seen(planned.size(), 0);  // 1 reached, 2 counted as boundary
  std::deque<CellIndex> open;
  // A blocked start plans from a passable cell near it: start from them all.
  const int reach = static_cast<int>(std::floor(config.start_search_radius_m / planned.resolution()));
  for (int dy = -reach; dy <= reach; ++dy) {
    for (int dx = -reach; dx <= reach; ++dx) {
      const CellIndex c{start->ix + dx, start->iy + dy};
      if (dx * dx + dy * dy > reach * reach || !planned.contains(c) || graph.blocked(c)) continue;
      if (!graph.blocked(*start) && !(c == *start)) continue;
      seen[planned.index(c)] = 1;
      open.push_back(c);
    }
  }
  const double inflation_m = config.inflation.radius_m + 0.5 * map.resolution();
  while (!open.empty()) {
    const CellIndex c = open.front();
    open.pop_front();
    ++report.reachable_cells;
    for (int dir = 0; dir < GridGraph::kNeighbours; ++dir) {
      CellIndex n;
      const bool passable = graph.stepCost(c, dir, n) != planner::kInfiniteCost;
      if (!planned.contains(n) || seen[planned.index(n)] != 0) continue;
      if (passable) {
        seen[planned.index(n)] = 1;
        open.push_back(n);
      } else if (graph.blocked(n)) {
        seen[planned.index(n)] = 2;
        ++report.boundary_cells;
        const CellIndex m = grid::cellOf(planned.cellCenter(n), map.resolution());
        const map::MergedCell& cell = map.cell(m);
        if (cell.known && cell.lethal) {
          ++report.boundary_lethal[sourceIndex(cell.source)];
        } else if (const auto source = nearestLethalSource(map, m, inflation_m)) {
          ++report.boundary_inflated[sourceIndex(*source)];
        } else {
          ++report.boundary_other;
        }
      }
      // A diagonal step squeezed past a corner: its target may be reached another way.
    }
  }
  return report;
}

}  // namespace farsight::cli
