#pragma once
// Cell indices of the odom- (or map-) aligned 2-D grids shared by geometry,
// appearance, slip and map fusion. A cell (ix, iy) at resolution r covers
// [ix*r, (ix+1)*r) x [iy*r, (iy+1)*r); its centre is ((ix+0.5)*r, (iy+0.5)*r),
// as CellFeatures_/CostGrid_ document on the wire.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>

#include <Eigen/Core>

namespace farsight::grid {

struct CellIndex {
  std::int32_t ix = 0;
  std::int32_t iy = 0;
  friend bool operator==(const CellIndex&, const CellIndex&) = default;
};

// The cell holding world point (x, y) [m]. Callers reject non-finite input
// first: a NaN coordinate has no cell.
inline CellIndex cellOf(double x_m, double y_m, double resolution_m) {
  return {static_cast<std::int32_t>(std::floor(x_m / resolution_m)),
          static_cast<std::int32_t>(std::floor(y_m / resolution_m))};
}
inline CellIndex cellOf(const Eigen::Vector2d& p, double resolution_m) {
  return cellOf(p.x(), p.y(), resolution_m);
}

// Centre of a cell [m].
inline Eigen::Vector2d cellCenter(CellIndex c, double resolution_m) {
  return {(c.ix + 0.5) * resolution_m, (c.iy + 0.5) * resolution_m};
}

// Row-major order (iy, then ix): how cell lists are sorted for the wire.
inline bool rowMajorLess(CellIndex a, CellIndex b) { return a.iy != b.iy ? a.iy < b.iy : a.ix < b.ix; }

struct CellIndexHash {
  std::size_t operator()(CellIndex c) const noexcept {
    // Two 32-bit halves into one 64-bit key, then a multiplicative mix.
    const std::uint64_t key = (static_cast<std::uint64_t>(static_cast<std::uint32_t>(c.ix)) << 32) |
                              static_cast<std::uint32_t>(c.iy);
    return static_cast<std::size_t>(key * 0x9E3779B97F4A7C15ull);
  }
};

}  // namespace farsight::grid
