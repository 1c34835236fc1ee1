#pragma once
// LayeredMap: the global 2-D cost map in the `map` frame, merged from an
// ordered list of layers (layer.hpp: nav2-style updateBounds / updateCosts,
// and the H §II.C merge rule) into a tiled master grid, with the outputs the
// service publishes: OccupancyGrid and Nav2 costmap data for a window, and
// the tiles whose merged cells changed since the last call (CostGrid tiles).
//
// Typical use per frame: addGeometry / addAppearance / addSlip / addLip
// with what arrived, then update(now_s), then read the outputs.
// Not thread safe.

#include <cstdint>
#include <memory>
#include <string_view>
#include <unordered_set>
#include <vector>

#include <Eigen/Core>

#include "common/core/result.hpp"
#include "services/map/core/cell_layers.hpp"
#include "services/map/core/layer.hpp"

namespace farsight::map {

namespace proto {
class MapSnapshot;
}

struct LayeredMapConfig {
  double resolution_m = 0.2;  // cell edge [m] (H: 0.2 m)
  int tile_size_cells = 64;   // tiles of the master and the layers
  // H §II.C threshold on stereo height variation [m] above which a higher
  // appearance cost replaces the stereo cost.
  double height_variation_threshold_m = 0.1;
  // Staleness per layer (layer.hpp). Defaults: stereo confidence halves
  // every 30 s so fresh views replace old ones, and nothing seen by stereo is
  // forgotten (a remembered cul-de-sac must stay marked); appearance
  // predictions are forgotten after 120 s, as the learner has moved on;
  // slip and LiP labels are kept.
  DecayConfig stereo_decay{0.0, 30.0};
  DecayConfig appearance_decay{120.0, 0.0};
  DecayConfig slip_decay{};
  DecayConfig lip_decay{};

  Status validate() const;  // errors name the field: "layers.resolution_m: must be > 0"
};

// A master tile for the CostGrid tile output: row-major from `origin`,
// width = height = the tile size; flags as CostGrid_ (kPatchKnown,
// kPatchLethal), cost on H's scale.
struct CostTile {
  CellIndex origin;
  std::int32_t width = 0;
  std::int32_t height = 0;
  std::vector<std::uint8_t> cost;
  std::vector<std::uint8_t> flags;
};

class LayeredMap {
 public:
  // The standard layers in order: stereo, appearance, slip, lip.
  static Result<LayeredMap> create(const LayeredMapConfig& config = {});
  // Any layers in the given order, each initialised from the config (tests,
  // experiments). Errors: invalid config, a layer's initialize() failing.
  static Result<LayeredMap> create(const LayeredMapConfig& config, std::vector<std::unique_ptr<Layer>> layers);
  // The standard layers filled from a snapshot. Errors: a resolution other
  // than config's, an unknown layer, inconsistent layer data.
  static Result<LayeredMap> fromSnapshot(const proto::MapSnapshot& snapshot, const LayeredMapConfig& config);

  // Inputs, in the map grid (toMapGrid() converts). Errors: the map has no
  // such layer, or (patches) inconsistent sizes.
  Result<StereoAddStats> addGeometry(const GeometryFrame& frame);
  Result<std::size_t> addAppearance(const CostPatch& patch);
  Result<std::size_t> addSlip(const CostPatch& patch);
  Result<std::size_t> addLip(const CostPatch& patch);

  // updateBounds(now_s) of every layer in order, reset of the master inside
  // the union of the bounds, updateCosts() of every layer in order. Returns
  // the bounds recomputed (empty when nothing changed).
  CellBounds update(double now_s);

  // The merged cell (unknown where no layer knows it).
  const MergedCell& cell(CellIndex c) const { return master_.get(c); }
  // Exact bounds of the known merged cells (scans the master's tiles).
  CellBounds knownBounds() const;
  double resolution() const { return config_.resolution_m; }
  // Lower-left corner of a window's first cell in `map` [m]: the origin of
  // OccupancyGrid / Costmap messages built from that window.
  Eigen::Vector2d windowOrigin(const CellBounds& window) const;

  // Row-major window data, data[0] at (window.min_ix, window.min_iy), rows
  // along +y (the OccupancyGrid / Costmap layout): 0-100 / -1 unknown, and
  // Nav2 costs 0-252 / 254 lethal / 255 unknown (common/grid/cost.hpp).
  std::vector<std::int8_t> occupancyGrid(const CellBounds& window) const;
  std::vector<std::uint8_t> nav2Costmap(const CellBounds& window) const;

  // Master tiles whose published value (cost, known, lethal) changed in the
  // update() calls since the last call, in tile-index order.
  std::vector<CostTile> takeChangedTiles();

  // The layers, in order; typed access to the standard ones (nullptr when
  // the map was built without them).
  const std::vector<std::unique_ptr<Layer>>& layers() const { return layers_; }
  StereoLayer* stereo() const { return stereo_; }
  AppearanceLayer* appearance() const { return appearance_; }
  SlipLayer* slip() const { return slip_; }
  LipLayer* lip() const { return lip_; }

  std::size_t bytesUsed() const;  // master and layers
  const LayeredMapConfig& config() const { return config_; }

  // The layers and grid metadata into a snapshot (octree fields untouched).
  void writeSnapshot(proto::MapSnapshot& out) const;

 private:
  explicit LayeredMap(const LayeredMapConfig& config);
  LayerConfig layerConfig(std::string_view name) const;

  LayeredMapConfig config_;
  std::vector<std::unique_ptr<Layer>> layers_;
  StereoLayer* stereo_ = nullptr;
  AppearanceLayer* appearance_ = nullptr;
  SlipLayer* slip_ = nullptr;
  LipLayer* lip_ = nullptr;
  MasterGrid master_;
  std::unordered_set<CellIndex, CellIndexHash> changed_tiles_;
};

}  // namespace farsight::map
