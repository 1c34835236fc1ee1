farsight_add_library(appearance_dds
  SOURCES appearance_messages.cpp appearance_service.cpp
  PUBLIC_DEPS farsight::appearance_core farsight::runtime farsight::convert farsight::robot_frames
  PRIVATE_DEPS opencv_imgproc)
