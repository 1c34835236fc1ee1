#pragma once
// The cells the map service publishes (rt/map, rt/global_costmap/costmap).

#include <Eigen/Core>

#include "services/map/core/layered_map.hpp"

namespace farsight::map {

// window_m > 0: the square window_m [m] wide around the robot (robot_xy, in
// map). Otherwise every known cell, and the ground within 2 m of the robot
// even before it is seen (stereo starts a metre ahead): a planner must find
// the robot on the map. Thread safe as LayeredMap's const methods are.
CellBounds publishWindow(const LayeredMap& layers, const Eigen::Vector2d& robot_xy, double window_m);

}  // namespace farsight::map
