#include "services/map/core/layered_map.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>

#include "common/grid/cost.hpp"
#include "services/map/core/proto/map_snapshot.pb.h"

namespace farsight::map {

Status LayeredMapConfig::validate() const {
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m)) return makeError("layers.resolution_m: must be > 0");
  LayerConfig common;
  common.tile_size_cells = tile_size_cells;
  common.height_variation_threshold_m = height_variation_threshold_m;
  if (auto st = common.validate("layers"); !st) return st;
  if (auto st = stereo_decay.validate("layers.stereo"); !st) return st;
  if (auto st = appearance_decay.validate("layers.appearance"); !st) return st;
  if (auto st = slip_decay.validate("layers.slip"); !st) return st;
  return lip_decay.validate("layers.lip");
}

LayeredMap::LayeredMap(const LayeredMapConfig& config) : config_(config), master_(config.tile_size_cells) {}

LayerConfig LayeredMap::layerConfig(std::string_view name) const {
  LayerConfig c;
  c.tile_size_cells = config_.tile_size_cells;
  c.height_variation_threshold_m = config_.height_variation_threshold_m;
  if (name == "stereo") c.decay = config_.stereo_decay;
  else if (name == "appearance") c.decay = config_.appearance_decay;
  else if (name == "slip") c.decay = config_.slip_decay;
  else if (name == "lip") c.decay = config_.lip_decay;
  return c;
}

Result<LayeredMap> LayeredMap::create(const LayeredMapConfig& config) {
  std::vector<std::unique_ptr<Layer>> layers;
  layers.push_back(std::make_unique<StereoLayer>());
  layers.push_back(std::make_unique<AppearanceLayer>());
  layers.push_back(std::make_unique<SlipLayer>());
  layers.push_back(std::make_unique<LipLayer>());
  return create(config, std::move(layers));
}

Result<LayeredMap> LayeredMap::create(const LayeredMapConfig& config, std::vector<std::unique_ptr<Layer>> layers) {
  if (auto st = config.validate(); !st) return st.error();
  LayeredMap map(config);
  for (auto& layer : layers) {
    if (layer == nullptr) return makeError("layered map: null layer");
    if (auto st = layer->initialize(map.layerConfig(layer->name())); !st) return st.error();
    if (auto* s = dynamic_cast<StereoLayer*>(layer.get()); s && !map.stereo_) map.stereo_ = s;
    if (auto* a = dynamic_cast<AppearanceLayer*>(layer.get()); a && !map.appearance_) map.appearance_ = a;
    if (auto* s = dynamic_cast<SlipLayer*>(layer.get()); s && !map.slip_) map.slip_ = s;
    if (auto* l = dynamic_cast<LipLayer*>(layer.get()); l && !map.lip_) map.lip_ = l;
    map.layers_.push_back(std::move(layer));
  }
  return map;
}

Result<StereoAddStats> LayeredMap::addGeometry(const GeometryFrame& frame) {
  if (stereo_ == nullptr) return makeError("layered map: no stereo layer");
  return stereo_->addFrame(frame);
}

namespace {
Result<std::size_t> addTo(CostPatchLayer* layer, const char* name, const CostPatch& patch) {
  if (layer == nullptr) return makeError(std::string("layered map: no ") + name + " layer");
  return layer->addPatch(patch);
}
}  // namespace

Result<std::size_t> LayeredMap::addAppearance(const CostPatch& patch) { return addTo(appearance_, "appearance", patch); }
Result<std::size_t> LayeredMap::addSlip(const CostPatch& patch) { return addTo(slip_, "slip", patch); }
Result<std::size_t> LayeredMap::addLip(const CostPatch& patch) { return addTo(lip_, "lip", patch); }

CellBounds LayeredMap::update(double now_s) {
  CellBounds bounds;
  for (auto& layer : layers_) layer->updateBounds(now_s, bounds);
  if (bounds.empty()) return bounds;

  // Keep the master's tiles inside the bounds as they were, to find what
  // changed, then reset those cells to unknown (nav2's resetMap).
  std::unordered_map<CellIndex, std::vector<MergedCell>, CellIndexHash> before;
  master_.forEachTileIn(bounds, [&](CellIndex tile, std::vector<MergedCell>& cells) { before.emplace(tile, cells); });
  master_.forEachIn(bounds, [](CellIndex, MergedCell& m) { m = MergedCell{}; });

  for (auto& layer : layers_) layer->updateCosts(master_, bounds);

  std::vector<CellIndex> emptied;
  master_.forEachTileIn(bounds, [&](CellIndex tile, std::vector<MergedCell>& cells) {
    const auto it = before.find(tile);
    bool changed = false;
    bool any_known = false;
    for (std::size_t i = 0; i < cells.size(); ++i) {
      any_known = any_known || cells[i].known;
      const MergedCell& old = it == before.end() ? master_.defaultValue() : it->second[i];
      changed = changed || !cells[i].sameOutput(old);
    }
    if (changed) changed_tiles_.insert(tile);
    if (!any_known) emptied.push_back(tile);
  });
  // Memory follows what is known: a tile with nothing known left goes.
  for (const CellIndex tile : emptied) master_.eraseTile(tile);
  return bounds;
}

CellBounds LayeredMap::knownBounds() const {
  CellBounds b;
  master_.forEach([&](CellIndex c, const MergedCell& m) {
    if (m.known) b.include(c);
  });
  return b;
}

Eigen::Vector2d LayeredMap::windowOrigin(const CellBounds& window) const {
  return {window.min_ix * config_.resolution_m, window.min_iy * config_.resolution_m};
}

std::vector<std::int8_t> LayeredMap::occupancyGrid(const CellBounds& window) const {
  std::vector<std::int8_t> data(window.cellCount(), -1);
  const auto w = static_cast<std::size_t>(window.width());
  master_.forEachIn(window, [&](CellIndex c, const MergedCell& m) {
    data[static_cast<std::size_t>(c.iy - window.min_iy) * w + static_cast<std::size_t>(c.ix - window.min_ix)] =
        grid::toOccupancy(m.cost, m.known, m.lethal);
  });
  return data;
}

std::vector<std::uint8_t> LayeredMap::nav2Costmap(const CellBounds& window) const {
  std::vector<std::uint8_t> data(window.cellCount(), grid::kNav2Unknown);
  const auto w = static_cast<std::size_t>(window.width());
  master_.forEachIn(window, [&](CellIndex c, const MergedCell& m) {
    data[static_cast<std::size_t>(c.iy - window.min_iy) * w + static_cast<std::size_t>(c.ix - window.min_ix)] =
        grid::toNav2Cost(m.cost, m.known, m.lethal);
  });
  return data;
}

std::vector<CostTile> LayeredMap::takeChangedTiles() {
  std::vector<CellIndex> tiles(changed_tiles_.begin(), changed_tiles_.end());
  changed_tiles_.clear();
  std::sort(tiles.begin(), tiles.end(), [](CellIndex a, CellIndex b) { return a.iy != b.iy ? a.iy < b.iy : a.ix < b.ix; });
  std::vector<CostTile> out;
  out.reserve(tiles.size());
  const int size = master_.tileSize();
  const std::size_t n = static_cast<std::size_t>(size) * static_cast<std::size_t>(size);
  for (const CellIndex tile : tiles) {
    CostTile t;
    const CellBounds b = master_.tileBounds(tile);
    t.origin = {b.min_ix, b.min_iy};
    t.width = size;
    t.height = size;
    t.cost.assign(n, 0);
    t.flags.assign(n, 0);
    // A tile freed since (nothing known) goes out all unknown.
    if (const std::vector<MergedCell>* cells = master_.tileCells(tile)) {
      for (std::size_t i = 0; i < n; ++i) {
        const MergedCell& m = (*cells)[i];
        if (!m.known) continue;
        t.cost[i] = m.cost;
        t.flags[i] = static_cast<std::uint8_t>(kPatchKnown | (m.lethal ? kPatchLethal : 0));
      }
    }
    out.push_back(std::move(t));
  }
  return out;
}

std::size_t LayeredMap::bytesUsed() const {
  std::size_t bytes = master_.bytesUsed();
  for (const auto& layer : layers_) bytes += layer->bytesUsed();
  return bytes;
}

void LayeredMap::writeSnapshot(proto::MapSnapshot& out) const {
  out.set_frame_id("map");
  out.set_resolution_m(config_.resolution_m);
  out.set_tile_size_cells(config_.tile_size_cells);
  out.clear_layers();
  for (const auto& layer : layers_) layer->writeSnapshot(*out.add_layers());
}

Result<LayeredMap> LayeredMap::fromSnapshot(const proto::MapSnapshot& snapshot, const LayeredMapConfig& config) {
  if (std::abs(snapshot.resolution_m() - config.resolution_m) > 1e-9) {
    return makeError("map snapshot: cost grid resolution " + std::to_string(snapshot.resolution_m()) +
                     " m differs from the configured " + std::to_string(config.resolution_m) + " m");
  }
  auto map = create(config);
  if (!map) return map.error();
  for (const proto::LayerSnapshot& ls : snapshot.layers()) {
    const auto it = std::find_if(map->layers_.begin(), map->layers_.end(),
                                 [&](const auto& layer) { return layer->name() == ls.name(); });
    if (it == map->layers_.end()) return makeError("map snapshot: unknown layer '" + ls.name() + "'");
    if (auto st = (*it)->readSnapshot(ls); !st) return st.error();
  }
  // Rebuild the master from the restored layers. Its tiles count as
  // changed: tile subscribers held a newer map than the snapshot.
  map->update(snapshot.stamp_s());
  return map;
}

}  // namespace farsight::map
