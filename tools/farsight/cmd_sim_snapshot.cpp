// farsight sim-snapshot: the left camera image at a scenario's start pose and
// a top-down ground-truth map with the truth route drawn on it, as PNGs, to
// see what a scenario looks like; prints the truth route's length
// (truth_route.hpp) beside the straight line's.

#include <cstdio>
#include <filesystem>

#include "services/sim/core/scenario.hpp"
#include "services/sim/core/world.hpp"
#include "services/sim/core/snapshot.hpp"
#include "tools/farsight/commands.hpp"
#include "tools/farsight/cli_options.hpp"
#include "tools/farsight/truth_route.hpp"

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
      fail("sim-snapshot: " + scenario.error().message);
    }
    auto world = sim::World::build(*scenario);
    if (!world) {
      fail("sim-snapshot: " + world.error().message);
    }
    auto route = planTruthRoute(*scenario, **world, planner::NavigatorConfig{});
    if (!route) std::fprintf(stderr, "farsight sim-snapshot: %s\n", route.error().message.c_str());
    std::error_code ec;
    std::filesystem::create_directories(args->out, ec);
    if (Status s = sim::writeSnapshot(*scenario, args->out, route ? route->points_map : std::vector<Eigen::Vector2d>{}); !s) {
      fail("sim-snapshot: " + s.error().message);
    }
    std::printf("scenario=%s\nout=%s\nstraight_line_m=%.1f\ntruth_route_m=%.1f\n", scenario->name.c_str(), args->out.c_str(),
                (scenario->goal_map - scenario->start_map).norm(), route ? route->length_m : -1.0);
  });
}

}  // namespace farsight::cli
