#pragma once
// The route a robot that knew the whole world would drive: the least-cost
// path from a scenario's start to its goal over the simulator's ground-truth
// cost map, planned the way farsight-planner plans on the live map (the same
// Nav2 cost scale, lethal inflation and cost model, A*). Its length is the
// reference a closed-loop run's path is compared with: a perception system
// cannot beat it, so a speed-up over a baseline is bounded by the
// baseline's path against it.
//
// Ground truth per 0.2 m cell is the highest cost of 3x3 sub-samples
// (World::groundTruthCostGrid), over the scenario's bounds. The A* path is
// then pulled taut (straight segments over cells no costlier than the ones
// the path crossed there), as a path follower cuts an 8-connected path's
// corners; length_m is the taut route's.
#include <vector>

#include <Eigen/Core>

#include "common/core/result.hpp"
#include "services/planner/core/navigator.hpp"
#include "services/sim/core/scenario.hpp"
#include "services/sim/core/world.hpp"

namespace farsight::cli {

struct TruthRoute {
  double length_m = 0.0;  // along the taut route
  double cost_m = 0.0;    // the planner's cost, in metres of free travel
  std::vector<Eigen::Vector2d> points_map;  // the taut route's corners, start first
};

// Errors, in words: start or goal outside the bounds, or no route (the
// planner's message).
Result<TruthRoute> planTruthRoute(const sim::Scenario& scenario, const sim::World& world,
                                  const planner::NavigatorConfig& navigation, double resolution_m = 0.2);

}  // namespace farsight::cli
