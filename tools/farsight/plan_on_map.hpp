#pragma once
// Plans on a saved map as farsight-planner would (`farsight map plan`), and
// when it cannot, says what walls the start in: the blocked cells round the
// region the robot can reach, by the map layer whose cost blocked each —
// the cell's own lethal cost, or the inflation of a lethal cell nearby.
// "No path" in a closed-loop run is otherwise only a line in the planner's
// log; this tells a wrongly lethal learner from a real obstacle.
//
// Stateless; thread safe for a const map.

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/core/result.hpp"
#include "services/map/core/layered_map.hpp"
#include "services/planner/core/navigator.hpp"

namespace farsight::cli {

// Indexed by map::CellSource (none, stereo, appearance, slip, lip).
using CountBySource = std::array<std::size_t, 5>;
const char* sourceName(map::CellSource source);  // "none", "stereo", ...

struct MapPlanReport {
  bool planned = false;
  std::string why;               // the planner's error when not planned
  planner::ReplanSummary summary;  // when planned
  std::vector<Eigen::Vector2d> path;  // when planned: start first, goal last [m, map frame]
  // When not planned, or planned only by escaping through the pocket's wall
  // (summary.escaped): passable cells reachable from the start (its
  // stand-in's, if the start is blocked), and the blocked cells next to them.
  std::size_t reachable_cells = 0;
  std::size_t boundary_cells = 0;
  CountBySource boundary_lethal{};     // the cell itself is lethal in the map, from this layer
  CountBySource boundary_inflated{};   // blocked by inflation: the nearest lethal cell's layer
  std::size_t boundary_other = 0;      // neither (blocked_cost below the inscribed cost, unknown cells blocked)
};

// The map's known cells as the Nav2 costmap farsight-map publishes, planned
// on from `from` to `to` [m, map frame] by a Navigator with `config`.
// Errors: a map with no known cell.
Result<MapPlanReport> planOnMap(const map::LayeredMap& map, const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                                const planner::NavigatorConfig& config);

}  // namespace farsight::cli
