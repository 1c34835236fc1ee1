# Unit tests of farsight::planner_core: grids with closed-form shortest
# paths, D* Lite against A* after changes, a simulated unicycle following paths.
farsight_add_test(planner_core_test
  SOURCES
    planning_grid_test.cpp
    astar_test.cpp
    dstar_lite_test.cpp
    path_follower_test.cpp
    navigator_test.cpp
    planner_service_config_test.cpp
  DEPS farsight::planner_core
  LABELS unit
  TIMEOUT 120)

# The DDS adapter's conversions, without a participant.
farsight_add_test(planner_dds_test
  SOURCES planner_messages_test.cpp
  DEPS farsight::planner_dds
  LABELS unit
  TIMEOUT 60)
