# What every service binary runs on: config, logging, lifecycle, signals, health.
farsight_add_library(runtime
  SOURCES
    child_process.cpp
    config.cpp
    health.cpp
    lifecycle.cpp
    logging.cpp
    service.cpp
    shutdown_signal.cpp
  PUBLIC_DEPS farsight::bus farsight::core yaml-cpp CLI11::CLI11 spdlog::spdlog)
