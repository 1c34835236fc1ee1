// farsight demo: the whole system, end to end, on the simulator. One
// closed-loop run (closed_loop.hpp: sim, stereo per head, geometry,
// appearance, map, planner as processes on a private DDS domain over
// loopback, lock-stepped), then the map exported from the map service's last
// snapshot and a short report folder:
//   <out>/report.md, costmap.png (+ costmap_legend.png), costmap.yaml, map.bt,
//   <scenario>_left.png, <scenario>_ground_truth.png, path.csv, logs/, *.yaml
// It ends by itself (goal reached or --duration sim seconds).

#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>

#include "services/map/core/map_config.hpp"
#include "services/map/core/map_export.hpp"
#include "services/map/core/snapshot_store.hpp"
#include "services/sim/core/scenario.hpp"
#include "services/sim/core/snapshot.hpp"
#include "tools/farsight/closed_loop.hpp"
#include "tools/farsight/local_system.hpp"
#include "tools/farsight/commands.hpp"
#include "tools/farsight/cli_options.hpp"

namespace farsight::cli {
namespace {

struct DemoArgs {
  std::string scenario = "open_field";
  double duration_s = 240.0;
  std::string out = "demo-report";
  std::optional<int> domain;
};

int runDemo(const DemoArgs& args) {
  auto scenario = sim::loadScenarioByNameOrPath(args.scenario);
  if (!scenario) {
    fail("demo: " + scenario.error().message);
  }
  std::filesystem::create_directories(args.out);
  if (Status s = sim::writeSnapshot(*scenario, args.out); !s) spdlog::warn("snapshot: {}", s.error().message);

  ClosedLoopConfig config;
  config.scenario = args.scenario;
  config.max_sim_s = args.duration_s;
  config.out_dir = args.out;
  auto domain = chooseDomain(args.domain);
  if (!domain) {
    fail("demo: " + domain.error().message);
  }
  config.domain = domain->id;
  auto run = runClosedLoop(config);
  if (!run) {
    fail("demo: " + run.error().message);
  }
  {
    std::ofstream csv(args.out + "/path.csv");
    csv << "x_m,y_m\n";
    for (const auto& p : run->path_map) csv << p.x() << "," << p.y() << "\n";
  }
  map::MapCoreConfig map_config;
  map_config.snapshots.directory = (std::filesystem::path(args.out) / kMapSnapshotsDir).string();
  std::string exported = "no map snapshot was written";
  if (auto store = map::SnapshotStore::open(map_config.snapshots)) {
    auto restore = store->restoreNewest(map_config.layers, map_config.octree);
    if (restore.map) {
      auto info = map::exportMap(args.out, restore.map->layers, restore.map->octree, map_config.export_map);
      exported = info ? "exported" : info.error().message;
    }
  }
  std::ofstream report(args.out + "/report.md");
  report << "# FarSight demo: " << scenario->name << "\n\n"
         << "Outcome: **" << run->outcome << "** after " << run->time_to_goal_s << " s of sim time (" << run->frames
         << " frames, " << run->wall_s << " s wall); path " << run->path_length_m << " m, " << run->bumper_hits
         << " bumper hit(s).\n\n"
         << "What ran, as processes on DDS domain " << config.domain
         << " over loopback: farsight-sim (lock-step), farsight-stereo per head, farsight-geometry, "
            "farsight-appearance, farsight-map, farsight-planner. Map: " << exported << ".\n\n"
         << "| file | what |\n|---|---|\n"
         << "| `costmap.png`, `costmap_legend.png`, `costmap.yaml` | the final merged cost map, as ROS map_server loads it |\n"
         << "| `map.bt` | the OctoMap of every stereo cloud (`octovis map.bt`, `convert_octree map.bt out.ot`) |\n"
         << "| `" << scenario->name << "_left.png` | the left camera at the start |\n"
         << "| `" << scenario->name << "_ground_truth.png` | the world's true traversability, start and goal |\n"
         << "| `path.csv` | the true path, one row per frame |\n"
         << "| `*.yaml`, `logs/` | each service's configuration and log |\n";
  std::printf("scenario=%s\nreached=%d\noutcome=%s\ntime_to_goal_s=%.1f\nframes=%d\nlate_frames=%d\npath_length_m=%.1f\n"
              "bumper_hits=%d\nwall_time_s=%.1f\nmap=%s\nreport=%s/report.md\n",
              scenario->name.c_str(), run->reached ? 1 : 0, run->outcome.c_str(), run->time_to_goal_s, run->frames,
              run->late_frames, run->path_length_m, run->bumper_hits, run->wall_s, exported.c_str(), args.out.c_str());
  return 0;
}

}  // namespace

void addDemoCommand(CLI::App& app) {
  auto args = std::make_shared<DemoArgs>();
  auto* cmd = app.add_subcommand("demo", "Run the whole system on the simulator and write a report folder");
  cmd->add_option("--scenario", args->scenario, "Bundled scenario name or scenario YAML file")->capture_default_str();
  cmd->add_option("--duration", args->duration_s, "Sim seconds at most")->capture_default_str()->check(CLI::Range(1.0, 3600.0));
  cmd->add_option("--out", args->out, "Report folder")->capture_default_str();
  cmd->add_option("-d,--domain", args->domain, kDomainHelp)->check(CLI::Range(0, 232));
  cmd->callback([args] { throw CLI::RuntimeError(runDemo(*args)); });
}

}  // namespace farsight::cli
