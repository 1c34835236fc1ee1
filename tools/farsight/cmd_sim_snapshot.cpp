// farsight sim-snapshot: the left camera image at a scenario's start pose and
// a top-down ground-truth map, as PNGs, to see what a scenario looks like.

#include <cstdio>
#include <filesystem>

#include "services/sim/core/scenario.hpp"
#include "services/sim/core/snapshot.hpp"
#include "tools/farsight/commands.hpp"

namespace farsight::cli {

void addSimSnapshotCommand(CLI::App& app) {
  struct Args {
    std::string scenario = "culdesac";
    std::string out = "sim-snapshots";
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("sim-snapshot", "Write a scenario's start view and ground-truth map as PNG");
  cmd->add_option("--scenario", args->scenario, "Bundled scenario name or scenario YAML file")->capture_default_str();
  cmd->add_option("--out", args->out, "Output folder (created)")->capture_default_str();
  cmd->callback([args] {
    auto scenario = sim::loadScenarioByNameOrPath(args->scenario);
    if (!scenario) {
      std::fprintf(stderr, "farsight sim-snapshot: %s\n", scenario.error().message.c_str());
      throw CLI::RuntimeError(1);
    }
    std::error_code ec;
    std::filesystem::create_directories(args->out, ec);
    if (Status s = sim::writeSnapshot(*scenario, args->out); !s) {
      std::fprintf(stderr, "farsight sim-snapshot: %s\n", s.error().message.c_str());
      throw CLI::RuntimeError(1);
    }
    std::printf("scenario=%s\nout=%s\n", scenario->name.c_str(), args->out.c_str());
  });
}

}  // namespace farsight::cli
