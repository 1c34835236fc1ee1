farsight_add_executable(farsight-planner
  SOURCES main.cpp
  DEPS farsight::planner_dds)
