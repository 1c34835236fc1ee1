#pragma once
// The map core's whole configuration, the shape the map service's YAML
// takes (every key optional, defaults in the code):
//
//   layers:    {resolution_m: 0.2, tile_size_cells: 64, height_variation_threshold_m: 0.1,
//               stereo: {max_age_s: 0, confidence_half_life_s: 30}, appearance: {max_age_s: 120, ...},
//               slip: {...}, lip: {...}}
//   octree:    {resolution_m: 0.1, max_range_m: 12, ray_cast_free_space: true,
//               prob_hit: 0.7, prob_miss: 0.4, clamp_min: 0.1192, clamp_max: 0.971}
//   snapshots: {directory: map_snapshots, interval_s: 30, keep: 3}
//   export:    {occupied_thresh: 0.65, free_thresh: 0.196}
//
// Stateless; thread safe.

#include "common/config/config_reader.hpp"
#include "common/core/result.hpp"
#include "services/map/core/global_map.hpp"
#include "services/map/core/layered_map.hpp"
#include "services/map/core/map_export.hpp"
#include "services/map/core/snapshot_store.hpp"

namespace farsight::map {

struct MapCoreConfig {
  LayeredMapConfig layers;
  GlobalMapConfig octree;
  SnapshotConfig snapshots;
  ExportConfig export_map;

  Status validate() const;
};

// Reads the sections above from `reader` (the map service's section of its
// file) into config. Wrong types, unknown keys (at reader.finish()) and
// invalid values are recorded in the reader, each naming its key
// ("layers.stereo.max_age_s: must be >= 0 ...").
void readMapCoreConfig(const config::ConfigReader& reader, MapCoreConfig& config);

}  // namespace farsight::map
