# YAML configuration read into Config structs with errors that name the key.
# No DDS: service cores use it as well as the runtime.
farsight_add_library(config
  SOURCES config_reader.cpp overlay.cpp
  PUBLIC_DEPS farsight::core yaml-cpp)
