farsight_add_library(sim_dds
  SOURCES sim_messages.cpp sim_service.cpp
  PUBLIC_DEPS farsight::sim_core farsight::runtime farsight::convert)
