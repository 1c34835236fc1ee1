#pragma once
// TiledGrid<T>: an unbounded 2-D grid aligned to the `map` frame, cells
// addressed by common/grid CellIndex, stored in square tiles allocated on
// first write, so memory follows the explored area (a 64x64 tile of 0.2 m
// cells covers 12.8 m x 12.8 m). Cells of unallocated tiles read as the
// grid's default value.
//
// CellBounds is a half-open rectangle of cells [min, max).
//
// Not thread safe.

#include <algorithm>
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <unordered_map>
#include <vector>

#include "common/grid/cell_index.hpp"

namespace farsight::map {

using grid::CellIndex;
using grid::CellIndexHash;

struct CellBounds {
  std::int32_t min_ix = std::numeric_limits<std::int32_t>::max();
  std::int32_t min_iy = std::numeric_limits<std::int32_t>::max();
  std::int32_t max_ix = std::numeric_limits<std::int32_t>::min();  // exclusive
  std::int32_t max_iy = std::numeric_limits<std::int32_t>::min();  // exclusive

  static CellBounds of(CellIndex origin, std::int32_t width, std::int32_t height) {
    return {origin.ix, origin.iy, origin.ix + width, origin.iy + height};
  }
  bool empty() const { return min_ix >= max_ix || min_iy >= max_iy; }
  std::int32_t width() const { return empty() ? 0 : max_ix - min_ix; }
  std::int32_t height() const { return empty() ? 0 : max_iy - min_iy; }
  std::size_t cellCount() const { return static_cast<std::size_t>(width()) * static_cast<std::size_t>(height()); }
  bool contains(CellIndex c) const { return c.ix >= min_ix && c.ix < max_ix && c.iy >= min_iy && c.iy < max_iy; }
  void include(CellIndex c) {
    min_ix = std::min(min_ix, c.ix);
    min_iy = std::min(min_iy, c.iy);
    max_ix = std::max(max_ix, c.ix + 1);
    max_iy = std::max(max_iy, c.iy + 1);
  }
  void include(const CellBounds& b) {
    if (b.empty()) return;
    min_ix = std::min(min_ix, b.min_ix);
    min_iy = std::min(min_iy, b.min_iy);
    max_ix = std::max(max_ix, b.max_ix);
    max_iy = std::max(max_iy, b.max_iy);
  }
  CellBounds intersect(const CellBounds& b) const {
    return {std::max(min_ix, b.min_ix), std::max(min_iy, b.min_iy), std::min(max_ix, b.max_ix),
            std::min(max_iy, b.max_iy)};
  }
  friend bool operator==(const CellBounds&, const CellBounds&) = default;
};

template <typename T>
class TiledGrid {
 public:
  // tile_size_cells: tile edge in cells, a power of two (8..1024).
  explicit TiledGrid(int tile_size_cells = 64, T default_value = T{})
      : tile_shift_(shiftOf(tile_size_cells)), tile_size_(tile_size_cells), default_(default_value) {
    assert(tile_size_cells >= 8 && tile_size_cells <= 1024 && (tile_size_cells & (tile_size_cells - 1)) == 0);
  }

  int tileSize() const { return tile_size_; }
  const T& defaultValue() const { return default_; }

  // The tile holding a cell, as the index of its lower-left cell / tile size.
  CellIndex tileOf(CellIndex c) const { return {c.ix >> tile_shift_, c.iy >> tile_shift_}; }
  CellBounds tileBounds(CellIndex tile) const {
    return CellBounds::of({tile.ix * tile_size_, tile.iy * tile_size_}, tile_size_, tile_size_);
  }

  // The cell's value, the default where no tile is allocated.
  const T& get(CellIndex c) const {
    const Tile* t = findTile(tileOf(c));
    return t == nullptr ? default_ : t->cells[offset(c)];
  }
  // nullptr where no tile is allocated.
  const T* find(CellIndex c) const {
    const Tile* t = findTile(tileOf(c));
    return t == nullptr ? nullptr : &t->cells[offset(c)];
  }
  T* find(CellIndex c) {
    Tile* t = findTile(tileOf(c));
    return t == nullptr ? nullptr : &t->cells[offset(c)];
  }
  // Allocates the tile if needed.
  T& at(CellIndex c) { return tileFor(tileOf(c)).cells[offset(c)]; }

  // f(CellIndex, T&) for every cell of allocated tiles inside bounds, tile
  // by tile, rows of a tile in ascending iy.
  template <typename F>
  void forEachIn(const CellBounds& bounds, F&& f) {
    forEachTileIn(bounds, [&](CellIndex tile, std::vector<T>& cells) {
      visitTileCells(tile, bounds, [&](CellIndex c, std::size_t i) { f(c, cells[i]); });
    });
  }
  template <typename F>
  void forEachIn(const CellBounds& bounds, F&& f) const {
    forEachTileIn(bounds, [&](CellIndex tile, const std::vector<T>& cells) {
      visitTileCells(tile, bounds, [&](CellIndex c, std::size_t i) { f(c, cells[i]); });
    });
  }
  // f(CellIndex, T&) for every cell of every allocated tile.
  template <typename F>
  void forEach(F&& f) {
    for (auto& [tile, t] : tiles_) visitTileCells(tile, tileBounds(tile), [&](CellIndex c, std::size_t i) { f(c, t->cells[i]); });
  }
  template <typename F>
  void forEach(F&& f) const {
    for (const auto& [tile, t] : tiles_) {
      visitTileCells(tile, tileBounds(tile), [&](CellIndex c, std::size_t i) { f(c, t->cells[i]); });
    }
  }

  // f(CellIndex tile, std::vector<T>& cells) for allocated tiles meeting
  // bounds; cells row-major from the tile's lower-left cell.
  template <typename F>
  void forEachTileIn(const CellBounds& bounds, F&& f) {
    visitTiles(*this, bounds, f);
  }
  template <typename F>
  void forEachTileIn(const CellBounds& bounds, F&& f) const {
    visitTiles(*this, bounds, f);
  }

  std::vector<CellIndex> tiles() const {
    std::vector<CellIndex> out;
    out.reserve(tiles_.size());
    for (const auto& [tile, t] : tiles_) out.push_back(tile);
    return out;
  }
  const std::vector<T>* tileCells(CellIndex tile) const {
    const Tile* t = findTile(tile);
    return t == nullptr ? nullptr : &t->cells;
  }
  std::vector<T>& tileCellsFor(CellIndex tile) { return tileFor(tile).cells; }
  void eraseTile(CellIndex tile) {
    tiles_.erase(tile);
    last_tile_key_valid_ = false;
  }

  std::size_t tileCount() const { return tiles_.size(); }
  // Heap bytes of the cell storage and the tile index.
  std::size_t bytesUsed() const {
    const std::size_t per_tile = sizeof(Tile) + static_cast<std::size_t>(tile_size_) * tile_size_ * sizeof(T);
    const std::size_t index = tiles_.bucket_count() * sizeof(void*) +
                              tiles_.size() * (sizeof(CellIndex) + sizeof(std::unique_ptr<Tile>) + 2 * sizeof(void*));
    return tiles_.size() * per_tile + index;
  }
  // Cells of all allocated tiles (empty if none).
  CellBounds allocatedBounds() const {
    CellBounds b;
    for (const auto& [tile, t] : tiles_) b.include(tileBounds(tile));
    return b;
  }
  void clear() {
    tiles_.clear();
    last_tile_key_valid_ = false;
  }

 private:
  struct Tile {
    std::vector<T> cells;
  };

  static int shiftOf(int size) {
    int s = 0;
    while ((1 << s) < size) ++s;
    return s;
  }
  std::size_t offset(CellIndex c) const {
    const std::int32_t mask = tile_size_ - 1;
    return static_cast<std::size_t>(c.iy & mask) * static_cast<std::size_t>(tile_size_) +
           static_cast<std::size_t>(c.ix & mask);
  }
  const Tile* findTile(CellIndex tile) const {
    const auto it = tiles_.find(tile);
    return it == tiles_.end() ? nullptr : it->second.get();
  }
  Tile* findTile(CellIndex tile) {
    if (last_tile_key_valid_ && last_tile_key_ == tile) return last_tile_;
    const auto it = tiles_.find(tile);
    if (it == tiles_.end()) return nullptr;
    last_tile_key_ = tile;
    last_tile_ = it->second.get();
    last_tile_key_valid_ = true;
    return last_tile_;
  }
  Tile& tileFor(CellIndex tile) {
    if (Tile* t = findTile(tile)) return *t;
    auto t = std::make_unique<Tile>();
    t->cells.assign(static_cast<std::size_t>(tile_size_) * static_cast<std::size_t>(tile_size_), default_);
    Tile* raw = t.get();
    tiles_.emplace(tile, std::move(t));
    last_tile_key_ = tile;
    last_tile_ = raw;
    last_tile_key_valid_ = true;
    return *raw;
  }

  // Calls f(cell, index in tile) for the tile's cells inside bounds.
  template <typename F>
  void visitTileCells(CellIndex tile, const CellBounds& bounds, F&& f) const {
    const CellBounds b = tileBounds(tile).intersect(bounds);
    if (b.empty()) return;
    for (std::int32_t iy = b.min_iy; iy < b.max_iy; ++iy) {
      for (std::int32_t ix = b.min_ix; ix < b.max_ix; ++ix) f(CellIndex{ix, iy}, offset({ix, iy}));
    }
  }

  // Visits allocated tiles meeting bounds: by lookup when the bounds span
  // fewer tiles than are allocated, else by scanning the allocated ones.
  template <typename Self, typename F>
  static void visitTiles(Self& self, const CellBounds& bounds, F& f) {
    if (bounds.empty()) return;
    const CellIndex lo = self.tileOf({bounds.min_ix, bounds.min_iy});
    const CellIndex hi = self.tileOf({bounds.max_ix - 1, bounds.max_iy - 1});
    const std::size_t spanned = static_cast<std::size_t>(hi.ix - lo.ix + 1) * static_cast<std::size_t>(hi.iy - lo.iy + 1);
    if (spanned <= self.tiles_.size()) {
      for (std::int32_t ty = lo.iy; ty <= hi.iy; ++ty) {
        for (std::int32_t tx = lo.ix; tx <= hi.ix; ++tx) {
          const auto it = self.tiles_.find(CellIndex{tx, ty});
          if (it != self.tiles_.end()) f(CellIndex{tx, ty}, it->second->cells);
        }
      }
    } else {
      for (auto& [tile, t] : self.tiles_) {
        if (tile.ix >= lo.ix && tile.ix <= hi.ix && tile.iy >= lo.iy && tile.iy <= hi.iy) f(tile, t->cells);
      }
    }
  }

  int tile_shift_;
  int tile_size_;
  T default_;
  std::unordered_map<CellIndex, std::unique_ptr<Tile>, CellIndexHash> tiles_;
  // One-entry cache: consecutive writes mostly land in the same tile.
  CellIndex last_tile_key_{};
  Tile* last_tile_ = nullptr;
  bool last_tile_key_valid_ = false;
};

}  // namespace farsight::map
