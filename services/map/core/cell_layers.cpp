#include "services/map/core/cell_layers.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>

#include "common/grid/cost.hpp"
#include "services/map/core/proto/map_snapshot.pb.h"

namespace farsight::map {

double stereoConfidence(double x_m, double r_m, double fov_rad, double fov_start_m) {
  const double width = 2.0 * (r_m - fov_start_m) * std::tan(0.5 * fov_rad);  // H eq. 8
  if (!(width > 0.0)) return 0.0;
  const double g = std::exp(-(x_m * x_m) / (width * width));            // H eq. 7
  const double u = r_m <= 2.0 ? (3.0 - r_m) * (3.0 - r_m) : (r_m - 1.0) * (r_m - 1.0);  // H eq. 6
  return g / u;                                                           // H eq. 5
}

Status DecayConfig::validate(const std::string& prefix) const {
  if (!(max_age_s >= 0.0) || !std::isfinite(max_age_s)) {
    return makeError(prefix + ".max_age_s: must be >= 0 (0 keeps cells forever)");
  }
  if (!(confidence_half_life_s >= 0.0) || !std::isfinite(confidence_half_life_s)) {
    return makeError(prefix + ".confidence_half_life_s: must be >= 0 (0 disables the decay)");
  }
  return okStatus();
}

Status LayerConfig::validate(const std::string& prefix) const {
  if (tile_size_cells < 8 || tile_size_cells > 1024 || (tile_size_cells & (tile_size_cells - 1)) != 0) {
    return makeError(prefix + ".tile_size_cells: must be a power of two within 8..1024");
  }
  if (!(height_variation_threshold_m >= 0.0) || !std::isfinite(height_variation_threshold_m)) {
    return makeError(prefix + ".height_variation_threshold_m: must be >= 0");
  }
  return decay.validate(prefix);
}

// ---------------------------------------------------------------- GridLayer

template <typename Cell>
Status GridLayer<Cell>::initialize(const LayerConfig& config) {
  if (auto st = config.validate(std::string(name())); !st) return st;
  config_ = config;
  grid_ = TiledGrid<Cell>(config.tile_size_cells);
  tile_oldest_s_.clear();
  known_count_ = 0;
  dirty_ = {};
  return okStatus();
}

template <typename Cell>
void GridLayer<Cell>::clear() {
  dirty_.include(grid_.allocatedBounds());
  grid_.clear();
  tile_oldest_s_.clear();
  known_count_ = 0;
}

template <typename Cell>
const Cell* GridLayer<Cell>::cell(CellIndex c) const {
  const Cell* v = grid_.find(c);
  return v != nullptr && v->known ? v : nullptr;
}

template <typename Cell>
void GridLayer<Cell>::store(CellIndex c, const Cell& value) {
  Cell& slot = grid_.at(c);
  if (!slot.known) ++known_count_;
  slot = value;
  slot.known = true;
  dirty_.include(c);
  const auto [it, inserted] = tile_oldest_s_.try_emplace(grid_.tileOf(c), value.stamp_s);
  if (!inserted) it->second = std::min(it->second, value.stamp_s);
}

template <typename Cell>
void GridLayer<Cell>::updateBounds(double now_s, CellBounds& bounds) {
  expire(now_s);
  bounds.include(dirty_);
  dirty_ = {};
}

template <typename Cell>
void GridLayer<Cell>::expire(double now_s) {
  if (config_.decay.max_age_s <= 0.0) return;
  const double cutoff_s = now_s - config_.decay.max_age_s;
  const int size = grid_.tileSize();
  for (auto it = tile_oldest_s_.begin(); it != tile_oldest_s_.end();) {
    if (it->second >= cutoff_s) {
      ++it;
      continue;
    }
    const CellIndex tile = it->first;
    std::vector<Cell>& cells = grid_.tileCellsFor(tile);
    double oldest_s = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < cells.size(); ++i) {
      Cell& v = cells[i];
      if (!v.known) continue;
      if (v.stamp_s < cutoff_s) {
        v = Cell{};
        --known_count_;
        dirty_.include(CellIndex{tile.ix * size + static_cast<std::int32_t>(i % static_cast<std::size_t>(size)),
                                 tile.iy * size + static_cast<std::int32_t>(i / static_cast<std::size_t>(size))});
      } else {
        oldest_s = std::min(oldest_s, v.stamp_s);
      }
    }
    if (std::isinf(oldest_s)) {
      grid_.eraseTile(tile);  // memory follows what is still known
      it = tile_oldest_s_.erase(it);
    } else {
      it->second = oldest_s;
      ++it;
    }
  }
}

template <typename Cell>
void GridLayer<Cell>::writeSnapshot(proto::LayerSnapshot& out) const {
  out.Clear();
  out.set_name(std::string(name()));
  out.set_tile_size_cells(grid_.tileSize());
  std::vector<CellIndex> tiles = grid_.tiles();
  // Deterministic files: tiles in index order.
  std::sort(tiles.begin(), tiles.end(), [](CellIndex a, CellIndex b) { return a.iy != b.iy ? a.iy < b.iy : a.ix < b.ix; });
  for (const CellIndex tile : tiles) {
    const std::vector<Cell>* cells = grid_.tileCells(tile);
    if (cells == nullptr) continue;
    proto::LayerTile* t = nullptr;
    for (std::size_t i = 0; i < cells->size(); ++i) {
      const Cell& v = (*cells)[i];
      if (!v.known) continue;
      if (t == nullptr) {
        t = out.add_tiles();
        t->set_tile_ix(tile.ix);
        t->set_tile_iy(tile.iy);
      }
      t->add_offsets(static_cast<std::uint32_t>(i));
      t->mutable_cost()->push_back(static_cast<char>(v.cost));
      t->mutable_flags()->push_back(static_cast<char>(v.lethal ? 1 : 0));
      t->add_stamp_s(v.stamp_s);
      if constexpr (std::is_same_v<Cell, StereoCell>) {
        t->add_height_variation_m(v.height_variation_m);
        t->add_confidence(v.confidence);
      }
    }
  }
}

template <typename Cell>
Status GridLayer<Cell>::readSnapshot(const proto::LayerSnapshot& in) {
  const std::string where = "layer " + std::string(name()) + " snapshot";
  if (in.name() != name()) return makeError(where + ": holds layer '" + in.name() + "'");
  const int size = in.tile_size_cells();
  if (size < 8 || size > 1024 || (size & (size - 1)) != 0) return makeError(where + ": bad tile_size_cells");
  TiledGrid<Cell> grid(config_.tile_size_cells);
  std::unordered_map<CellIndex, double, CellIndexHash> oldest;
  std::size_t known = 0;
  const std::size_t cells_per_tile = static_cast<std::size_t>(size) * static_cast<std::size_t>(size);
  for (const proto::LayerTile& t : in.tiles()) {
    const auto n = static_cast<std::size_t>(t.offsets_size());
    bool consistent = t.cost().size() == n && t.flags().size() == n && static_cast<std::size_t>(t.stamp_s_size()) == n;
    if constexpr (std::is_same_v<Cell, StereoCell>) {
      consistent = consistent && static_cast<std::size_t>(t.height_variation_m_size()) == n &&
                   static_cast<std::size_t>(t.confidence_size()) == n;
    }
    if (!consistent) return makeError(where + ": tile arrays of different lengths");
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint32_t offset = t.offsets(static_cast<int>(k));
      if (offset >= cells_per_tile) return makeError(where + ": cell offset outside its tile");
      Cell v;
      v.known = true;
      v.cost = static_cast<std::uint8_t>(t.cost()[k]);
      v.lethal = (static_cast<std::uint8_t>(t.flags()[k]) & 1u) != 0;
      v.stamp_s = t.stamp_s(static_cast<int>(k));
      if (!std::isfinite(v.stamp_s)) return makeError(where + ": non-finite stamp");
      if constexpr (std::is_same_v<Cell, StereoCell>) {
        v.height_variation_m = t.height_variation_m(static_cast<int>(k));
        v.confidence = t.confidence(static_cast<int>(k));
        if (!std::isfinite(v.height_variation_m) || !(v.confidence >= 0.0f && v.confidence <= 1.0f)) {
          return makeError(where + ": bad height variation or confidence");
        }
      }
      const CellIndex c{t.tile_ix() * size + static_cast<std::int32_t>(offset % static_cast<std::uint32_t>(size)),
                        t.tile_iy() * size + static_cast<std::int32_t>(offset / static_cast<std::uint32_t>(size))};
      Cell& slot = grid.at(c);
      if (!slot.known) ++known;
      slot = v;
      const auto [it, inserted] = oldest.try_emplace(grid.tileOf(c), v.stamp_s);
      if (!inserted) it->second = std::min(it->second, v.stamp_s);
    }
  }
  dirty_.include(grid_.allocatedBounds());
  dirty_.include(grid.allocatedBounds());
  grid_ = std::move(grid);
  tile_oldest_s_ = std::move(oldest);
  known_count_ = known;
  return okStatus();
}

template class GridLayer<StereoCell>;
template class GridLayer<CostCell>;

// -------------------------------------------------------------- StereoLayer

double StereoLayer::decayedConfidence(const StereoCell& cell, double now_s) const {
  const double half_life_s = config().decay.confidence_half_life_s;
  if (half_life_s <= 0.0) return cell.confidence;
  const double age_s = std::max(0.0, now_s - cell.stamp_s);
  return cell.confidence * std::exp2(-age_s / half_life_s);
}

StereoAddStats StereoLayer::addFrame(const GeometryFrame& frame) {
  StereoAddStats stats;
  for (const GeometryCell& g : frame.cells) {
    if (!std::isfinite(g.confidence) || g.confidence < 0.0f || g.confidence > 1.0f ||
        !std::isfinite(g.height_variation_m) || !std::isfinite(frame.stamp_s)) {
      ++stats.rejected;
      continue;
    }
    // H §II.C: an update overwrites the cell when its confidence is >= the
    // stored one's.
    if (const StereoCell* stored = cell(g.cell); stored != nullptr && g.confidence < decayedConfidence(*stored, frame.stamp_s)) {
      ++stats.kept;
      continue;
    }
    StereoCell v;
    v.cost = g.cost;
    v.lethal = g.lethal || g.cost == grid::kCostLethal;
    v.height_variation_m = g.height_variation_m;
    v.confidence = g.confidence;
    v.stamp_s = frame.stamp_s;
    store(g.cell, v);
    ++stats.applied;
  }
  return stats;
}

void StereoLayer::updateCosts(MasterGrid& master, const CellBounds& bounds) {
  forEachKnown(bounds, [&](CellIndex c, const StereoCell& v) {
    MergedCell& m = master.at(c);
    m.cost = v.cost;
    m.known = true;
    m.lethal = v.lethal;
    m.stereo_known = true;
    m.stereo_height_variation_m = v.height_variation_m;
    m.source = CellSource::kStereo;
  });
}

// ----------------------------------------------------------- CostPatchLayer

Result<std::size_t> CostPatchLayer::addPatch(const CostPatch& patch) {
  const std::string where = std::string(name()) + " patch";
  if (patch.width < 0 || patch.height < 0) return makeError(where + ": negative width or height");
  const std::size_t n = static_cast<std::size_t>(patch.width) * static_cast<std::size_t>(patch.height);
  if (patch.cost.size() != n || patch.flags.size() != n) {
    return makeError(where + ": cost and flags must hold width * height = " + std::to_string(n) + " entries");
  }
  if (!std::isfinite(patch.stamp_s)) return makeError(where + ": non-finite stamp");
  std::size_t written = 0;
  for (std::int32_t row = 0; row < patch.height; ++row) {
    for (std::int32_t col = 0; col < patch.width; ++col) {
      const std::size_t i = static_cast<std::size_t>(row) * static_cast<std::size_t>(patch.width) + static_cast<std::size_t>(col);
      if ((patch.flags[i] & kPatchKnown) == 0) continue;
      CostCell v;
      v.cost = patch.cost[i];
      v.lethal = (patch.flags[i] & kPatchLethal) != 0 || v.cost == grid::kCostLethal;
      v.stamp_s = patch.stamp_s;
      store({patch.origin.ix + col, patch.origin.iy + row}, v);
      ++written;
    }
  }
  return written;
}

void AppearanceLayer::updateCosts(MasterGrid& master, const CellBounds& bounds) {
  const auto threshold_m = static_cast<float>(config().height_variation_threshold_m);
  forEachKnown(bounds, [&](CellIndex c, const CostCell& v) {
    MergedCell& m = master.at(c);
    if (m.stereo_known) {
      // H §II.C: enhance only where stereo saw something obstacle-like.
      if (m.stereo_height_variation_m > threshold_m && v.cost > m.cost) {
        m.cost = v.cost;
        m.lethal = m.lethal || v.lethal;
        m.source = CellSource::kAppearance;
      }
      return;
    }
    // Beyond stereo: the colour-predicted cost as it is.
    m.cost = v.cost;
    m.known = true;
    m.lethal = v.lethal;
    m.source = CellSource::kAppearance;
  });
}

namespace {

void foldMax(const GridLayer<CostCell>& layer, MasterGrid& master, const CellBounds& bounds, CellSource source) {
  layer.forEachKnown(bounds, [&](CellIndex c, const CostCell& v) {
    MergedCell& m = master.at(c);
    if (!m.known || v.cost > m.cost) {
      m.cost = v.cost;
      m.source = source;
    }
    m.known = true;
    m.lethal = m.lethal || v.lethal;
  });
}

}  // namespace

void SlipLayer::updateCosts(MasterGrid& master, const CellBounds& bounds) {
  foldMax(*this, master, bounds, CellSource::kSlip);
}

void LipLayer::updateCosts(MasterGrid& master, const CellBounds& bounds) {
  foldMax(*this, master, bounds, CellSource::kLip);
}

// ---------------------------------------------------------------- lethalDisc

CostPatch lethalDisc(const Eigen::Vector2d& centre_map, double radius_m, double resolution_m, double stamp_s) {
  const CellIndex centre = grid::cellOf(centre_map.x(), centre_map.y(), resolution_m);
  const auto reach = static_cast<std::int32_t>(std::ceil(radius_m / resolution_m));
  CostPatch patch;
  patch.stamp_s = stamp_s;
  patch.origin = {centre.ix - reach, centre.iy - reach};
  patch.width = patch.height = 2 * reach + 1;
  const auto cells = static_cast<std::size_t>(patch.width) * static_cast<std::size_t>(patch.height);
  patch.cost.assign(cells, 0);
  patch.flags.assign(cells, 0);
  for (std::int32_t y = 0; y < patch.height; ++y) {
    for (std::int32_t x = 0; x < patch.width; ++x) {
      const CellIndex c{patch.origin.ix + x, patch.origin.iy + y};
      if (c != centre && (grid::cellCenter(c, resolution_m) - centre_map).norm() > radius_m) continue;
      const auto i = static_cast<std::size_t>(y) * static_cast<std::size_t>(patch.width) + static_cast<std::size_t>(x);
      patch.cost[i] = 255;
      patch.flags[i] = kPatchKnown | kPatchLethal;
    }
  }
  return patch;
}

// ---------------------------------------------------------------- toMapGrid

GeometryFrame toMapGrid(const GeometryFrame& frame, double source_resolution_m, const Eigen::Isometry2d& T_map_source,
                        double map_resolution_m) {
  GeometryFrame out;
  out.stamp_s = frame.stamp_s;
  out.cells.reserve(frame.cells.size());
  for (const GeometryCell& g : frame.cells) {
    GeometryCell m = g;
    m.cell = grid::cellOf(T_map_source * grid::cellCenter(g.cell, source_resolution_m), map_resolution_m);
    out.cells.push_back(m);
  }
  return out;
}

Result<CostPatch> toMapGrid(const CostPatch& patch, double source_resolution_m, const Eigen::Isometry2d& T_map_source,
                            double map_resolution_m) {
  const std::size_t n = static_cast<std::size_t>(std::max(0, patch.width)) * static_cast<std::size_t>(std::max(0, patch.height));
  if (patch.width < 0 || patch.height < 0 || patch.cost.size() != n || patch.flags.size() != n) {
    return makeError("cost patch: cost and flags must hold width * height entries");
  }
  if (!(source_resolution_m > 0.0) || !(map_resolution_m > 0.0) || !T_map_source.matrix().allFinite()) {
    return makeError("cost patch: resolutions must be > 0 and the transform finite");
  }
  CostPatch out;
  out.stamp_s = patch.stamp_s;
  if (n == 0) return out;
  // Map cells covering the moved patch's corners.
  CellBounds box;
  const double x0 = patch.origin.ix * source_resolution_m, y0 = patch.origin.iy * source_resolution_m;
  const double x1 = x0 + patch.width * source_resolution_m, y1 = y0 + patch.height * source_resolution_m;
  for (const Eigen::Vector2d& corner : {Eigen::Vector2d(x0, y0), Eigen::Vector2d(x1, y0), Eigen::Vector2d(x0, y1),
                                       Eigen::Vector2d(x1, y1)}) {
    box.include(grid::cellOf(T_map_source * corner, map_resolution_m));
  }
  out.origin = {box.min_ix, box.min_iy};
  out.width = box.width();
  out.height = box.height();
  out.cost.assign(box.cellCount(), 0);
  out.flags.assign(box.cellCount(), 0);
  const Eigen::Isometry2d T_source_map = T_map_source.inverse();
  for (std::int32_t row = 0; row < out.height; ++row) {
    for (std::int32_t col = 0; col < out.width; ++col) {
      const Eigen::Vector2d p_source =
          T_source_map * grid::cellCenter({box.min_ix + col, box.min_iy + row}, map_resolution_m);
      const CellIndex s = grid::cellOf(p_source, source_resolution_m);
      const std::int32_t sc = s.ix - patch.origin.ix, sr = s.iy - patch.origin.iy;
      if (sc < 0 || sr < 0 || sc >= patch.width || sr >= patch.height) continue;
      const std::size_t si = static_cast<std::size_t>(sr) * static_cast<std::size_t>(patch.width) + static_cast<std::size_t>(sc);
      const std::size_t oi = static_cast<std::size_t>(row) * static_cast<std::size_t>(out.width) + static_cast<std::size_t>(col);
      out.cost[oi] = patch.cost[si];
      out.flags[oi] = patch.flags[si];
    }
  }
  return out;
}

}  // namespace farsight::map
