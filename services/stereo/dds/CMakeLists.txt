farsight_add_library(stereo_dds
  SOURCES stereo_messages.cpp stereo_service.cpp
  PUBLIC_DEPS farsight::stereo_core farsight::runtime farsight::convert
  PRIVATE_DEPS opencv_imgproc)
