#pragma once
// The map's four layers (see layer.hpp for the merge they implement):
//   StereoLayer      geometry cells merged by H's confidence rule (§II.C):
//                    an update overwrites a cell when its confidence is >=
//                    the stored one (decayed by age, DecayConfig);
//   AppearanceLayer  colour-predicted costs, the latest known value wins;
//   SlipLayer        slip-predicted costs, the latest known value wins;
//   LipLayer         learned-from-proprioception costs, likewise.
// Inputs are in the map grid (cell indices at the map's resolution); use
// toMapGrid() for cells or patches produced in another grid (odom, another
// resolution). Not thread safe.

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <unordered_map>
#include <vector>

#include <Eigen/Geometry>

#include "common/core/result.hpp"
#include "services/map/core/layer.hpp"

namespace farsight::map {

// H eq. 5-8: confidence of a stereo measurement at lateral offset x_m from
// the centre of the stereo field of view and range r_m from the camera,
// for a field of view of fov_rad starting fov_start_m from the camera:
//   Confidence = G(F(r), x) / U(r), U(a) = (3 - a)^2 for a <= 2 else
//   (a - 1)^2, G(a, b) = exp(-b^2 / a^2), F(a) = 2 (a - p) tan(fov / 2).
// It peaks at 1 at r = 2 m on the axis. Ranges at or before the start of the
// field of view have no confidence (0).
double stereoConfidence(double x_m, double r_m, double fov_rad, double fov_start_m);

struct StereoCell {
  std::uint8_t cost = 0;  // H scale
  bool known = false;
  bool lethal = false;
  float height_variation_m = 0.0f;  // H feature 0
  float confidence = 0.0f;          // H eq. 5, 0-1, as measured
  double stamp_s = 0.0;
};

struct CostCell {
  std::uint8_t cost = 0;  // H scale
  bool known = false;
  bool lethal = false;
  double stamp_s = 0.0;
};

// Common storage of a layer: a tiled grid of cells, the cells changed since
// the last updateBounds(), and expiry of stale cells (tiles left without a
// known cell are freed). Cell is StereoCell or CostCell.
template <typename Cell>
class GridLayer : public Layer {
 public:
  Status initialize(const LayerConfig& config) override;
  void updateBounds(double now_s, CellBounds& bounds) override;
  std::size_t knownCellCount() const override { return known_count_; }
  std::size_t bytesUsed() const override { return grid_.bytesUsed(); }
  void clear() override;
  void writeSnapshot(proto::LayerSnapshot& out) const override;
  Status readSnapshot(const proto::LayerSnapshot& in) override;

  // The known cell, or nullptr.
  const Cell* cell(CellIndex c) const;
  const LayerConfig& config() const { return config_; }
  // Calls f(CellIndex, const Cell&) for every known cell inside bounds.
  template <typename F>
  void forEachKnown(const CellBounds& bounds, F&& f) const {
    grid_.forEachIn(bounds, [&](CellIndex c, const Cell& v) {
      if (v.known) f(c, v);
    });
  }

 protected:
  // Writes a known cell and records the change.
  void store(CellIndex c, const Cell& value);

 private:
  void expire(double now_s);

  LayerConfig config_;
  TiledGrid<Cell> grid_{64};
  CellBounds dirty_;
  std::size_t known_count_ = 0;
  // Per allocated tile, a lower bound of its known cells' stamps: a tile is
  // scanned for stale cells only when this says one may be stale.
  std::unordered_map<CellIndex, double, CellIndexHash> tile_oldest_s_;
};

// One geometry cell (farsight CellFeatures_ Cell_) in the map grid.
struct GeometryCell {
  CellIndex cell;
  std::uint8_t cost = 0;  // H scale
  bool lethal = false;
  float height_variation_m = 0.0f;  // H feature 0 [m]
  float confidence = 0.0f;          // H eq. 5, 0-1
};
struct GeometryFrame {
  double stamp_s = 0.0;
  std::vector<GeometryCell> cells;
};

struct StereoAddStats {
  std::size_t applied = 0;   // overwrote (or filled) a cell
  std::size_t kept = 0;      // the stored cell's confidence was higher
  std::size_t rejected = 0;  // non-finite values or confidence outside 0-1
};

class StereoLayer final : public GridLayer<StereoCell> {
 public:
  std::string_view name() const override { return "stereo"; }
  // Applies the frame's cells in order (a later cell of the same frame
  // competes with an earlier one like any update).
  StereoAddStats addFrame(const GeometryFrame& frame);
  void updateCosts(MasterGrid& master, const CellBounds& bounds) override;
  // The stored confidence of `cell` as an update at now_s sees it: halved
  // every confidence_half_life_s of age (H's rule with decay).
  double decayedConfidence(const StereoCell& cell, double now_s) const;
};

// CostGrid_-like rectangle of costs in the map grid: row-major, data[0] at
// cell `origin`, rows along +iy. Entries without kPatchKnown carry no
// information and leave the layer's cell as it was.
inline constexpr std::uint8_t kPatchKnown = 1;   // CostGrid_Constants::FLAG_KNOWN
inline constexpr std::uint8_t kPatchLethal = 2;  // CostGrid_Constants::FLAG_LETHAL
struct CostPatch {
  double stamp_s = 0.0;
  CellIndex origin;
  std::int32_t width = 0;
  std::int32_t height = 0;
  std::vector<std::uint8_t> cost;   // H scale
  std::vector<std::uint8_t> flags;  // kPatchKnown | kPatchLethal
};

// A layer fed with CostPatches, the latest known value winning.
class CostPatchLayer : public GridLayer<CostCell> {
 public:
  // Returns the number of cells written. Errors: width or height negative,
  // or cost / flags not width * height long (nothing is written).
  Result<std::size_t> addPatch(const CostPatch& patch);
};

class AppearanceLayer final : public CostPatchLayer {
 public:
  std::string_view name() const override { return "appearance"; }
  void updateCosts(MasterGrid& master, const CellBounds& bounds) override;
};

class SlipLayer final : public CostPatchLayer {
 public:
  std::string_view name() const override { return "slip"; }
  void updateCosts(MasterGrid& master, const CellBounds& bounds) override;
};

class LipLayer final : public CostPatchLayer {
 public:
  std::string_view name() const override { return "lip"; }
  void updateCosts(MasterGrid& master, const CellBounds& bounds) override;
};

// The cells whose centres lie within radius_m of centre_map (at least the
// cell under it), as a known, lethal patch of cost 255: what the bumper felt.
CostPatch lethalDisc(const Eigen::Vector2d& centre_map, double radius_m, double resolution_m, double stamp_s);

// Re-indexes cells of another 2-D grid (e.g. geometry's odom grid at
// source_resolution_m) into the map grid: each cell centre is moved by
// T_map_source and takes the map cell it lands in. Order is kept.
GeometryFrame toMapGrid(const GeometryFrame& frame, double source_resolution_m, const Eigen::Isometry2d& T_map_source,
                        double map_resolution_m);
// Resamples a patch of another grid into the map grid: every map cell whose
// centre falls inside the moved patch takes the source cell under it
// (nearest). Errors: an inconsistent patch.
Result<CostPatch> toMapGrid(const CostPatch& patch, double source_resolution_m, const Eigen::Isometry2d& T_map_source,
                            double map_resolution_m);

}  // namespace farsight::map
