farsight_add_executable(farsight-appearance
  SOURCES main.cpp
  DEPS farsight::appearance_dds)
