farsight_add_library(planner_dds
  SOURCES planner_messages.cpp planner_service.cpp
  PUBLIC_DEPS farsight::planner_core farsight::runtime farsight::convert)
