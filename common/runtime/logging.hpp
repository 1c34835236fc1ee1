#pragma once
// Structured logging for every binary: spdlog's default logger, each line
// tagged with the service and instance. Text for people, JSON lines
// ({"ts":..,"level":..,"service":..,"instance":..,"msg":..}) for collectors.

#include <string>

#include "common/core/result.hpp"

namespace farsight::runtime {

enum class LogFormat { kText, kJson };

struct LoggingOptions {
  std::string service;
  std::string instance;
  std::string level = "info";  // trace, debug, info, warn, error, critical, off
  LogFormat format = LogFormat::kText;
};

// Replaces the default logger (stderr). Error names a bad level.
Status initLogging(const LoggingOptions& options);

}  // namespace farsight::runtime
