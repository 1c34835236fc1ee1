#pragma once
// What every `farsight` subcommand shares: one way to fail, and one way to
// read a config from `--config FILE` plus `--set key=value` overrides.

#include <string>
#include <vector>

#include "common/config/config_reader.hpp"
#include "tools/farsight/commands.hpp"

namespace farsight::cli {

// Prints "error: <message>" to stderr and ends the subcommand with exit code 1.
[[noreturn]] void fail(const std::string& message);

// --config FILE (a YAML mapping) and --set section.key=value (repeatable).
struct ConfigOptions {
  std::string path;
  std::vector<std::string> overrides;
};

// Adds --config and --set to `cmd`; the help texts say what the file holds
// and give an example override.
void addConfigOptions(CLI::App& cmd, ConfigOptions& options, const std::string& config_help, const std::string& set_example);

// The file's YAML (an empty mapping without --config) with each --set laid
// over it in order (config::overlayYaml): a --set replaces one key at any
// depth and keeps its siblings. Errors (fail()): an unreadable or invalid
// file, a top level that is not a mapping, a malformed --set.
config::ConfigReader loadConfig(const ConfigOptions& options);

}  // namespace farsight::cli
