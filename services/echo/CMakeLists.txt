farsight_add_library(echo_dds
  SOURCES dds/echo_service.cpp
  PUBLIC_DEPS farsight::runtime)

farsight_add_executable(farsight-echo
  SOURCES app/main.cpp
  DEPS farsight::echo_dds)
