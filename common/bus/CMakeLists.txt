# The bus layer: the only code that calls the Cyclone DDS C API.
farsight_add_library(bus
  SOURCES
    dispatcher.cpp
    domain_lease.cpp
    loan.cpp
    participant.cpp
    qos.cpp
    rate_limited_log.cpp
    raw_reader.cpp
    topic_stats.cpp
    validation.cpp
  PUBLIC_DEPS farsight::core farsight::msgs CycloneDDS::ddsc spdlog::spdlog Threads::Threads)
