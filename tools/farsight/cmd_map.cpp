// farsight map export: map.bt, costmap.png (+ costmap_legend.png) and
// costmap.yaml (ROS map_server format) from the newest valid snapshot in a
// snapshot folder. A running farsight-map writes one there every
// snapshots.interval_s, so pointing this at a live service's folder exports
// its map as of its last snapshot.
//
// farsight map plan: plans from --from to --to on a snapshot's costmap as
// farsight-planner would (its config from --planner-yaml), and when there is
// no path, what walls the start in (plan_on_map.hpp). key=value lines.

#include <cstdio>
#include <memory>
#include <vector>

#include "common/config/config_reader.hpp"

#include "services/map/core/map_config.hpp"
#include "services/map/core/map_export.hpp"
#include "services/map/core/snapshot_store.hpp"
#include "services/planner/core/planner_service_config.hpp"
#include "tools/farsight/plan_on_map.hpp"
#include "tools/farsight/commands.hpp"
#include "tools/farsight/cli_options.hpp"

namespace farsight::cli {

void addMapCommands(CLI::App& app) {
  struct Args {
    std::string snapshots = "map_snapshots";
    std::string out = "map-export";
  };
  auto args = std::make_shared<Args>();
  auto* map = app.add_subcommand("map", "Work with farsight-map's maps");
  map->require_subcommand(1);
  auto* cmd = map->add_subcommand("export", "Write map.bt, costmap.png and costmap.yaml from a snapshot folder");
  cmd->add_option("--snapshots", args->snapshots, "farsight-map's snapshot folder (snapshots.directory)")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "Output folder (created)")->capture_default_str();
  cmd->callback([args] {
    map::MapCoreConfig config;
    config.snapshots.directory = args->snapshots;
    auto store = map::SnapshotStore::open(config.snapshots);
    if (!store) {
      fail("map export: " + store.error().message);
    }
    auto restore = store->restoreNewest(config.layers, config.octree);
    std::fprintf(stderr, "%s\n", restore.report.describe().c_str());
    if (!restore.map) {
      fail("map export: no valid snapshot in " + args->snapshots);
    }
    auto info = map::exportMap(args->out, restore.map->layers, restore.map->octree, config.export_map);
    if (!info) {
      fail("map export: " + info.error().message);
    }
    std::printf("octree=%s\ncostmap_png=%s\ncostmap_yaml=%s\nlegend=%s\ncells=%zu\n", info->octree_path.c_str(),
                info->image_path.c_str(), info->yaml_path.c_str(), info->legend_path.c_str(),
                info->window.cellCount());
  });

  struct PlanArgs {
    std::string snapshots = "map_snapshots";
    std::string snapshot;
    std::vector<double> from, to;
    std::string planner_yaml;
    std::string path_csv;
  };
  auto plan_args = std::make_shared<PlanArgs>();
  auto* plan = map->add_subcommand("plan", "Plan on a snapshot's costmap as farsight-planner would; say what blocks it");
  plan->add_option("--snapshots", plan_args->snapshots, "Snapshot folder: its newest valid snapshot")->capture_default_str();
  plan->add_option("--snapshot", plan_args->snapshot, "One snapshot's .pb file instead");
  plan->add_option("--from", plan_args->from, "Start X Y [m, map frame]")->expected(2)->required();
  plan->add_option("--to", plan_args->to, "Goal X Y [m, map frame]")->expected(2)->required();
  plan->add_option("--planner-yaml", plan_args->planner_yaml,
                   "farsight-planner config as YAML (e.g. the planner.yaml of a sim-test run)");
  plan->add_option("--path-csv", plan_args->path_csv, "Write the planned path here (x_m,y_m per line)");
  plan->callback([plan_args] {
    map::MapCoreConfig config;
    std::optional<map::RestoredMap> restored;
    if (!plan_args->snapshot.empty()) {
      auto loaded = map::SnapshotStore::load(plan_args->snapshot, config.layers, config.octree);
      if (!loaded) fail(loaded.error().message);
      restored.emplace(std::move(*loaded));
    } else {
      config.snapshots.directory = plan_args->snapshots;
      auto store = map::SnapshotStore::open(config.snapshots);
      if (!store) fail(store.error().message);
      auto restore = store->restoreNewest(config.layers, config.octree);
      std::fprintf(stderr, "%s\n", restore.report.describe().c_str());
      if (!restore.map) fail("no valid snapshot in " + plan_args->snapshots);
      restored = std::move(restore.map);
    }
    planner::PlannerServiceConfig planner_config;
    auto reader = config::ConfigReader::fromString(plan_args->planner_yaml.empty() ? "{}" : plan_args->planner_yaml,
                                                   "--planner-yaml");
    if (!reader) fail(reader.error().message);
    planner_config.read(*reader);
    if (Status s = reader->finish(); !s) fail(s.error().message);
    const Eigen::Vector2d from(plan_args->from[0], plan_args->from[1]), to(plan_args->to[0], plan_args->to[1]);
    auto report = planOnMap(restored->layers, from, to, planner_config.navigator);
    if (!report) fail(report.error().message);
    std::printf("planned=%d\n", report->planned ? 1 : 0);
    if (!plan_args->path_csv.empty()) {
      std::FILE* out = std::fopen(plan_args->path_csv.c_str(), "w");
      if (!out) fail("cannot write --path-csv " + plan_args->path_csv);
      std::fprintf(out, "x_m,y_m\n");
      for (const auto& p : report->path) std::fprintf(out, "%.2f,%.2f\n", p.x(), p.y());
      std::fclose(out);
    }
    if (report->planned) {
      std::printf("escaped=%d\nlength_m=%.2f\ncost=%.2f\n", report->summary.escaped ? 1 : 0, report->summary.length_m,
                  report->summary.cost);
      if (!report->summary.escaped) return;
    } else {
      std::printf("why=\"%s\"\n", report->why.c_str());
    }
    std::printf("reachable_cells=%zu\nboundary_cells=%zu\n", report->reachable_cells, report->boundary_cells);
    for (std::size_t i = 0; i < report->boundary_lethal.size(); ++i) {
      const char* name = sourceName(static_cast<map::CellSource>(i));
      std::printf("boundary_lethal_%s=%zu\nboundary_inflated_%s=%zu\n", name, report->boundary_lethal[i], name,
                  report->boundary_inflated[i]);
    }
    std::printf("boundary_other=%zu\n", report->boundary_other);
  });
}

}  // namespace farsight::cli
