farsight_add_executable(farsight-stereo
  SOURCES main.cpp
  DEPS farsight::stereo_dds)
