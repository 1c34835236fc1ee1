farsight_add_executable(farsight-geometry
  SOURCES main.cpp
  DEPS farsight::geometry_dds)
