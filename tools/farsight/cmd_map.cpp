// farsight map export: map.bt, costmap.png (+ costmap_legend.png) and
// costmap.yaml (ROS map_server format) from the newest valid snapshot in a
// snapshot folder. A running farsight-map writes one there every
// snapshots.interval_s, so pointing this at a live service's folder exports
// its map as of its last snapshot.

#include <cstdio>
#include <memory>

#include "services/map/core/map_config.hpp"
#include "services/map/core/map_export.hpp"
#include "services/map/core/snapshot_store.hpp"
#include "tools/farsight/commands.hpp"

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
      std::fprintf(stderr, "farsight map export: %s\n", store.error().message.c_str());
      throw CLI::RuntimeError(1);
    }
    auto restore = store->restoreNewest(config.layers, config.octree);
    std::fprintf(stderr, "%s\n", restore.report.describe().c_str());
    if (!restore.map) {
      std::fprintf(stderr, "farsight map export: no valid snapshot in %s\n", args->snapshots.c_str());
      throw CLI::RuntimeError(1);
    }
    auto info = map::exportMap(args->out, restore.map->layers, restore.map->octree, config.export_map);
    if (!info) {
      std::fprintf(stderr, "farsight map export: %s\n", info.error().message.c_str());
      throw CLI::RuntimeError(1);
    }
    std::printf("octree=%s\ncostmap_png=%s\ncostmap_yaml=%s\nlegend=%s\ncells=%zu\n", info->octree_path.c_str(),
                info->image_path.c_str(), info->yaml_path.c_str(), info->legend_path.c_str(),
                info->window.cellCount());
  });
}

}  // namespace farsight::cli
