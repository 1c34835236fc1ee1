#pragma once
// The map's cost layers, nav2_costmap_2d style (STYLE.md §3): LayeredMap
// holds an ordered list of layers; each update calls updateBounds() on every
// layer in order, resets the merged ("master") grid inside the union of the
// bounds to unknown, then calls updateCosts() on every layer in order, each
// folding its cells into what the layers before it wrote. A layer is set up
// by initialize() from a plain struct, so it is unit-tested without
// middleware.
//
// The merge of H §II.C is spread over the layers in their order:
//   stereo      writes its known cells (cost, lethal, height variation);
//   appearance  where stereo knows the cell, raises it to the appearance
//               cost only if stereo's height variation exceeds the threshold
//               and the appearance cost is higher; where stereo does not
//               know the cell (beyond stereo range) writes its cost;
//   slip, lip   max: raise a known cell to their cost, make an unknown one
//               known with their cost (hazards felt by the robot that the
//               cameras may miss; they never lower a cost).
// A cell no layer knows stays unknown.
//
// Staleness (DecayConfig): a cell older than max_age_s reverts to unknown
// in its layer (the layer forgets it), and the stereo layer's stored
// confidence halves every confidence_half_life_s, so a fresh but lower
// confidence view eventually replaces an old one.
//
// Layers are not thread safe.

#include <cstdint>
#include <string>
#include <string_view>

#include "common/core/result.hpp"
#include "services/map/core/tiled_grid.hpp"

namespace farsight::map {

namespace proto {
class LayerSnapshot;
}

// Which layer a merged cell's cost came from.
enum class CellSource : std::uint8_t { kNone, kStereo, kAppearance, kSlip, kLip };

// One cell of the merged grid.
struct MergedCell {
  std::uint8_t cost = 0;  // H scale, valid when known
  bool known = false;
  bool lethal = false;
  bool stereo_known = false;           // the stereo layer knows this cell
  float stereo_height_variation_m = 0;  // its height variation (H feature 0), when stereo_known
  CellSource source = CellSource::kNone;

  // Same published value (cost, known, lethal).
  bool sameOutput(const MergedCell& o) const {
    return known == o.known && (!known || (cost == o.cost && lethal == o.lethal));
  }
};
using MasterGrid = TiledGrid<MergedCell>;

struct DecayConfig {
  // A cell not updated for longer than this [s] reverts to unknown; 0 keeps
  // cells forever.
  double max_age_s = 0.0;
  // Stereo only: the stored confidence halves every this many seconds when
  // an update is compared against it; 0 disables the decay.
  double confidence_half_life_s = 0.0;

  // Errors name the key under `prefix` ("layers.stereo.max_age_s: must be >= 0 ...").
  Status validate(const std::string& prefix) const;
};

// What a layer's initialize() takes. LayeredMap fills tile_size_cells from
// its own config.
struct LayerConfig {
  int tile_size_cells = 64;
  DecayConfig decay;
  // Appearance only (H §II.C): above this stereo height variation [m] a
  // higher appearance cost replaces the stereo cost.
  double height_variation_threshold_m = 0.1;

  // Errors name the field under `prefix` ("stereo.tile_size_cells: ...").
  Status validate(const std::string& prefix) const;
};

class Layer {
 public:
  virtual ~Layer() = default;

  // Short stable name: stereo, appearance, slip, lip (snapshots key on it).
  virtual std::string_view name() const = 0;
  // Errors: an invalid config (the layer is unusable until it succeeds).
  virtual Status initialize(const LayerConfig& config) = 0;
  // Forgets cells that are stale at now_s, then grows `bounds` by every cell
  // whose value changed (new data or forgotten) since the last updateCosts().
  virtual void updateBounds(double now_s, CellBounds& bounds) = 0;
  // Folds this layer's cells inside `bounds` into master (see the file
  // comment); master holds the layers before this one there.
  virtual void updateCosts(MasterGrid& master, const CellBounds& bounds) = 0;

  // Known cells and heap bytes of the layer's grid.
  virtual std::size_t knownCellCount() const = 0;
  virtual std::size_t bytesUsed() const = 0;
  virtual void clear() = 0;

  // Persistence: the known cells, and back. readSnapshot replaces the
  // layer's content and marks every cell changed; errors (inconsistent
  // arrays, wrong name) leave the layer unchanged.
  virtual void writeSnapshot(proto::LayerSnapshot& out) const = 0;
  virtual Status readSnapshot(const proto::LayerSnapshot& in) = 0;
};

}  // namespace farsight::map
