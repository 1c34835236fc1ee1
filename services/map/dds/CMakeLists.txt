farsight_add_library(map_dds
  SOURCES map_service.cpp
  PUBLIC_DEPS farsight::map_core farsight::runtime farsight::convert farsight::robot_frames)
