#pragma once
// Amanatides-Woo traversal ("A fast voxel traversal algorithm", 1987) of the
// cells a 2-D segment crosses, in a square window of n x n unit cells.
// Coordinates are window-local in cell units: cell (i, j) covers
// [i, i+1) x [j, j+1); the segment is clipped to a box of cells
// [x0, x1) x [y0, y1). The geometry core uses it
// for H's ray traces (cells of infinite height: the XY projection of the
// camera-to-point ray) and, with the ray's height along each crossing, for
// J's voxel columns. Header-only so the visitor inlines; stateless.

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace farsight::geometry {

struct CellBox {
  int x0 = 0, y0 = 0;  // first cell
  int x1 = 0, y1 = 0;  // one past the last cell
  static CellBox square(int n) { return {0, 0, n, n}; }
};

// Visits, in order from a to b, every cell of the box the segment a -> b
// crosses, clipped to the box: visit(ix, iy, t_in, t_out, ends_at_b) with
// the segment parameter t in [0, 1] (point = a + t (b - a)); consecutive
// calls share their boundary t and together cover the clipped part.
// ends_at_b is true only for the last call and only when b lies inside the
// box; b's cell is then exactly (floor(bx), floor(by)), the cell a caller
// binning b by flooring its coordinates puts it in. Returns false, visiting
// nothing, when the segment misses the box. Inputs must be finite.
template <typename Visit>
inline bool traverseCells(float ax, float ay, float bx, float by, const CellBox& box, Visit&& visit) {
  const float lo_x = static_cast<float>(box.x0), hi_x = static_cast<float>(box.x1);
  const float lo_y = static_cast<float>(box.y0), hi_y = static_cast<float>(box.y1);
  const float dx = bx - ax;
  const float dy = by - ay;
  float t0 = 0.0f;
  float t1 = 1.0f;
  // Slab clipping against [lo, hi] on each axis.
  const auto clip = [&](float o, float d, float lo, float hi) {
    if (d == 0.0f) return o >= lo && o < hi;
    float ta = (lo - o) / d;
    float tb = (hi - o) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    return true;
  };
  if (!clip(ax, dx, lo_x, hi_x) || !clip(ay, dy, lo_y, hi_y)) return false;
  const bool ends_inside = bx >= lo_x && bx < hi_x && by >= lo_y && by < hi_y;
  if (ends_inside) t1 = 1.0f;
  if (!(t0 < t1) && !(ends_inside && t0 <= t1)) return false;

  // Points on the box's far edge (an exit at x = x1) belong to the last cell.
  const auto cellX = [&box](float v) { return std::clamp(static_cast<int>(std::floor(v)), box.x0, box.x1 - 1); };
  const auto cellY = [&box](float v) { return std::clamp(static_cast<int>(std::floor(v)), box.y0, box.y1 - 1); };
  int cx = cellX(ax + dx * t0);
  int cy = cellY(ay + dy * t0);
  const int ex = ends_inside ? static_cast<int>(std::floor(bx)) : cellX(ax + dx * t1);
  const int ey = ends_inside ? static_cast<int>(std::floor(by)) : cellY(ay + dy * t1);

  constexpr float kInf = std::numeric_limits<float>::infinity();
  const int sx = dx > 0.0f ? 1 : -1;
  const int sy = dy > 0.0f ? 1 : -1;
  // t at which the segment crosses the next vertical / horizontal cell edge.
  float t_max_x = dx != 0.0f ? (static_cast<float>(dx > 0.0f ? cx + 1 : cx) - ax) / dx : kInf;
  float t_max_y = dy != 0.0f ? (static_cast<float>(dy > 0.0f ? cy + 1 : cy) - ay) / dy : kInf;
  const float t_delta_x = dx != 0.0f ? 1.0f / std::fabs(dx) : kInf;
  const float t_delta_y = dy != 0.0f ? 1.0f / std::fabs(dy) : kInf;

  // Exactly |ex - cx| + |ey - cy| steps, so rounding can never walk past b's
  // cell: once one axis has arrived, only the other one steps.
  float t = t0;
  for (int steps = std::abs(ex - cx) + std::abs(ey - cy); steps > 0; --steps) {
    const bool step_x = cy == ey || (cx != ex && t_max_x < t_max_y);
    const float t_next = std::clamp(step_x ? t_max_x : t_max_y, t, t1);
    visit(cx, cy, t, t_next, false);
    t = t_next;
    if (step_x) {
      cx += sx;
      t_max_x += t_delta_x;
    } else {
      cy += sy;
      t_max_y += t_delta_y;
    }
  }
  visit(cx, cy, t, t1, ends_inside);
  return true;
}

}  // namespace farsight::geometry
