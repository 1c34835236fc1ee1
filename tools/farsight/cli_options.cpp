#include "tools/farsight/cli_options.hpp"

#include <fstream>
#include <iostream>
#include <sstream>

#include "common/config/overlay.hpp"

namespace farsight::cli {

void fail(const std::string& message) {
  std::cerr << "error: " << message << "\n";
  throw CLI::RuntimeError(1);
}

void addConfigOptions(CLI::App& cmd, ConfigOptions& options, const std::string& config_help, const std::string& set_example) {
  cmd.add_option("--config", options.path, config_help)->check(CLI::ExistingFile);
  cmd.add_option("--set", options.overrides, "override one key (repeatable), e.g. --set " + set_example)->expected(1, -1);
}

config::ConfigReader loadConfig(const ConfigOptions& options) {
  std::string yaml;
  if (!options.path.empty()) {
    std::ifstream in(options.path);
    if (!in) fail("--config " + options.path + ": cannot read");
    std::ostringstream text;
    text << in.rdbuf();
    // Through the overlay even without --set: it checks the top level is a mapping.
    auto checked = config::overlayYaml("{}", text.str(), "--config " + options.path);
    if (!checked) fail(checked.error().message);
    yaml = *checked;
  }
  for (const std::string& item : options.overrides) {
    auto mapping = config::setItemToYaml(item);
    if (!mapping) fail(mapping.error().message);
    auto merged = config::overlayYaml(yaml, *mapping, "--set " + item);
    if (!merged) fail(merged.error().message);
    yaml = *merged;
  }
  std::string origin = options.path.empty() ? std::string("--set") : options.path;
  if (!options.path.empty() && !options.overrides.empty()) origin += " with --set";
  auto reader = config::ConfigReader::fromString(yaml, origin);
  if (!reader) fail(reader.error().message);
  return std::move(*reader);
}

}  // namespace farsight::cli
