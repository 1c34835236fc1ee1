farsight_add_library(geometry_dds
  SOURCES geometry_messages.cpp geometry_service.cpp
  PUBLIC_DEPS farsight::geometry_core farsight::runtime farsight::convert farsight::robot_frames
  PRIVATE_DEPS farsight::files)
