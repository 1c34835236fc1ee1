farsight_add_library(replay_dds
  SOURCES replay_service.cpp
  PUBLIC_DEPS farsight::replay_core farsight::runtime farsight::convert)
