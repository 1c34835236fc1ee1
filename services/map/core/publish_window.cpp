#include "services/map/core/publish_window.hpp"

#include <cmath>

#include "common/grid/cell_index.hpp"

namespace farsight::map {

CellBounds publishWindow(const LayeredMap& layers, const Eigen::Vector2d& robot_xy, double window_m) {
  const double res = layers.resolution();
  if (window_m > 0.0) {
    const double r = window_m / 2.0;
    return CellBounds::of(grid::cellOf(robot_xy.x() - r, robot_xy.y() - r, res),
                          static_cast<std::int32_t>(std::ceil(window_m / res)),
                          static_cast<std::int32_t>(std::ceil(window_m / res)));
  }
  CellBounds window = layers.knownBounds();
  window.include(grid::cellOf(robot_xy.x() - 2.0, robot_xy.y() - 2.0, res));
  window.include(grid::cellOf(robot_xy.x() + 2.0, robot_xy.y() + 2.0, res));
  return window;
}

}  // namespace farsight::map
