# What every service binary runs on: config, logging, lifecycle, signals, health.
farsight_add_library(runtime
  SOURCES
    child_process.cpp
    health.cpp
    lifecycle.cpp
    logging.cpp
    service.cpp
    shutdown_signal.cpp
  PUBLIC_DEPS farsight::bus farsight::config farsight::core CLI11::CLI11 spdlog::spdlog)
