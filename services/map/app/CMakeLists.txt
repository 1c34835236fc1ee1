farsight_add_executable(farsight-map
  SOURCES main.cpp
  DEPS farsight::map_dds)
