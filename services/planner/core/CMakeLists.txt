# farsight::planner_core: cost grid, A*, D* Lite, pure-pursuit path follower
# and the navigator that joins them, and the service's config (read with
# farsight::config). Pure: Eigen and YAML, no DDS header.
farsight_add_library(planner_core
  SOURCES
    planning_grid.cpp
    grid_graph.cpp
    path_planner.cpp
    astar_planner.cpp
    dstar_lite_planner.cpp
    path_follower.cpp
    navigator.cpp
    planner_service_config.cpp
  PUBLIC_DEPS
    farsight::core farsight::config farsight::grid Eigen3::Eigen)
