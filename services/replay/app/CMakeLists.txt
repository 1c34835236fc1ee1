farsight_add_executable(farsight-replay
  SOURCES main.cpp
  DEPS farsight::replay_dds)
