# farsight::grid - cell indices and the cost scale shared by every grid
# producer and consumer (geometry, appearance, slip, map, planner).
farsight_add_library(grid INTERFACE PUBLIC_DEPS Eigen3::Eigen)
