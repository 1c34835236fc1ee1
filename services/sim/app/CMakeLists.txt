farsight_add_executable(farsight-sim
  SOURCES main.cpp
  DEPS farsight::sim_dds)
