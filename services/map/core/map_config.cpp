#include "services/map/core/map_config.hpp"

#include <string>

namespace farsight::map {
namespace {

// validate() messages read "<key path>: <what is wrong>"; recorded under the
// reader's prefix so the user sees the key's full path.
void recordInvalid(const config::ConfigReader& reader, const Status& status) {
  if (status) return;
  const std::string& m = status.error().message;
  const auto colon = m.find(": ");
  if (colon == std::string::npos) {
    reader.fail("map", m);
  } else {
    reader.fail(m.substr(0, colon), m.substr(colon + 2));
  }
}

void readDecay(const config::ConfigReader& section, DecayConfig& decay) {
  section.read("max_age_s", decay.max_age_s);
  section.read("confidence_half_life_s", decay.confidence_half_life_s);
}

}  // namespace

Status MapCoreConfig::validate() const {
  if (auto st = layers.validate(); !st) return st;
  if (auto st = octree.validate(); !st) return st;
  if (auto st = snapshots.validate(); !st) return st;
  return export_map.validate();
}

void readMapCoreConfig(const config::ConfigReader& reader, MapCoreConfig& config) {
  const auto layers = reader.section("layers");
  layers.read("resolution_m", config.layers.resolution_m);
  layers.read("tile_size_cells", config.layers.tile_size_cells);
  layers.read("height_variation_threshold_m", config.layers.height_variation_threshold_m);
  readDecay(layers.section("stereo"), config.layers.stereo_decay);
  readDecay(layers.section("appearance"), config.layers.appearance_decay);
  readDecay(layers.section("slip"), config.layers.slip_decay);
  readDecay(layers.section("lip"), config.layers.lip_decay);

  const auto octree = reader.section("octree");
  octree.read("resolution_m", config.octree.resolution_m);
  octree.read("max_range_m", config.octree.max_range_m);
  octree.read("ray_cast_free_space", config.octree.ray_cast_free_space);
  octree.read("prob_hit", config.octree.prob_hit);
  octree.read("prob_miss", config.octree.prob_miss);
  octree.read("clamp_min", config.octree.clamp_min);
  octree.read("clamp_max", config.octree.clamp_max);

  const auto snapshots = reader.section("snapshots");
  snapshots.read("directory", config.snapshots.directory);
  snapshots.read("interval_s", config.snapshots.interval_s);
  snapshots.read("keep", config.snapshots.keep);

  const auto export_map = reader.section("export");
  export_map.read("occupied_thresh", config.export_map.occupied_thresh);
  export_map.read("free_thresh", config.export_map.free_thresh);

  recordInvalid(reader, config.validate());
}

}  // namespace farsight::map
