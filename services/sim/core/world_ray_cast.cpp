// Ray casting for the renderer: ray-primitive intersection, the terrain
// march over the max-height pyramid, tall grass as blades, the obstacle hash
// walk, castRay and occluded. One translation unit, so the hot calls inline.
#include "services/sim/core/world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace farsight::sim {

namespace {

// The ray ol + t dl in a primitive's local frame against its surface, for t
// in (t_min, t_max): on a hit, t and the local normal nl (not normalised).

bool intersectEllipsoid(const Eigen::Vector3d& ol, const Eigen::Vector3d& dl, const Eigen::Vector3d& half_m,
                        double t_min, double t_max, double& t, Eigen::Vector3d& nl) {
  // In coordinates scaled by the radii the ellipsoid is the unit sphere.
  const Eigen::Vector3d os = ol.cwiseQuotient(half_m);
  const Eigen::Vector3d ds = dl.cwiseQuotient(half_m);
  const double a = ds.squaredNorm();
  const double b = os.dot(ds);
  const double c = os.squaredNorm() - 1.0;
  const double disc = b * b - a * c;
  if (disc < 0.0) return false;
  const double sq = std::sqrt(disc);
  double tt = (-b - sq) / a;
  if (tt <= t_min) tt = (-b + sq) / a;
  if (tt <= t_min || tt >= t_max) return false;
  t = tt;
  const Eigen::Vector3d pl = ol + tt * dl;
  nl = pl.cwiseQuotient(half_m.cwiseProduct(half_m));
  return true;
}

bool intersectCylinder(const Eigen::Vector3d& ol, const Eigen::Vector3d& dl, const Eigen::Vector3d& half_m,
                       double t_min, double t_max, double& t, Eigen::Vector3d& nl_out) {
  // The side (a circle in local xy, within |z| <= h), then the two caps.
  const double r = half_m.x();
  const double h = half_m.z();
  double best = t_max;
  Eigen::Vector3d nl = Eigen::Vector3d::Zero();
  const double a = dl.x() * dl.x() + dl.y() * dl.y();
  if (a > 1e-12) {
    const double b = ol.x() * dl.x() + ol.y() * dl.y();
    const double c = ol.x() * ol.x() + ol.y() * ol.y() - r * r;
    const double disc = b * b - a * c;
    if (disc >= 0.0) {
      const double sq = std::sqrt(disc);
      for (const double tt : {(-b - sq) / a, (-b + sq) / a}) {
        if (tt > t_min && tt < best && std::abs(ol.z() + tt * dl.z()) <= h) {
          best = tt;
          nl = Eigen::Vector3d(ol.x() + tt * dl.x(), ol.y() + tt * dl.y(), 0.0);
          break;
        }
      }
    }
  }
  if (std::abs(dl.z()) > 1e-12) {
    for (const double zc : {-h, h}) {
      const double tt = (zc - ol.z()) / dl.z();
      if (tt > t_min && tt < best) {
        const double x = ol.x() + tt * dl.x();
        const double y = ol.y() + tt * dl.y();
        if (x * x + y * y <= r * r) {
          best = tt;
          nl = Eigen::Vector3d(0.0, 0.0, zc > 0.0 ? 1.0 : -1.0);
        }
      }
    }
  }
  if (best >= t_max) return false;
  t = best;
  nl_out = nl;
  return true;
}

// Slab test; nl is the unit normal of the entry face.
bool intersectBox(const Eigen::Vector3d& ol, const Eigen::Vector3d& dl, const Eigen::Vector3d& half_m, double t_min,
                  double t_max, double& t, Eigen::Vector3d& nl) {
  double t0 = t_min;
  double t1 = t_max;
  int axis = -1;
  double sign = 1.0;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(dl[k]) < 1e-12) {
      if (std::abs(ol[k]) > half_m[k]) return false;
      continue;
    }
    const double inv = 1.0 / dl[k];
    double ta = (-half_m[k] - ol[k]) * inv;
    double tb = (half_m[k] - ol[k]) * inv;
    double s = -1.0;
    if (ta > tb) {
      std::swap(ta, tb);
      s = 1.0;
    }
    if (ta > t0) {
      t0 = ta;
      axis = k;
      sign = s;
    }
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  if (axis < 0) return false;  // origin inside the box
  t = t0;
  nl = Eigen::Vector3d::Zero();
  nl[axis] = sign;
  return true;
}

}  // namespace

bool Primitive::intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min, double t_max, double& t,
                          Eigen::Vector3d& normal_map) const {
  // Bounding-sphere rejection before the local-frame transform (d is unit).
  const Eigen::Vector3d oc = center_map - o;
  const double tca = oc.dot(d);
  const double rb = bound_radius_m;
  if (tca + rb < t_min || tca - rb > t_max || oc.squaredNorm() - tca * tca > rb * rb) return false;
  const Eigen::Vector3d ol = R_map_local.transpose() * (o - center_map);
  const Eigen::Vector3d dl = R_map_local.transpose() * d;
  Eigen::Vector3d nl;
  switch (shape) {
    case Shape::Ellipsoid:
      if (!intersectEllipsoid(ol, dl, half_m, t_min, t_max, t, nl)) return false;
      normal_map = (R_map_local * nl).normalized();
      return true;
    case Shape::Cylinder:
      if (!intersectCylinder(ol, dl, half_m, t_min, t_max, t, nl)) return false;
      normal_map = (R_map_local * nl).normalized();
      return true;
    case Shape::Box:
      if (!intersectBox(ol, dl, half_m, t_min, t_max, t, nl)) return false;
      normal_map = R_map_local * nl;  // a rotated unit axis: already unit
      return true;
  }
  return false;
}


namespace {

// Clips [t_in, t_out] to the span of the ray o + t d over the xy box [lo, hi]
// (slab test); t_out becomes -1 when the ray runs parallel outside the box.
void clipToBox(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi,
               double& t_in, double& t_out) {
  for (int a = 0; a < 2; ++a) {
    if (std::abs(d[a]) < 1e-12) {
      if (o[a] < lo[a] || o[a] > hi[a]) t_out = -1.0;
      continue;
    }
    double ta = (lo[a] - o[a]) / d[a];
    double tb = (hi[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t_in = std::max(t_in, ta);
    t_out = std::min(t_out, tb);
  }
}

// The crossing in a bracket [lo, hi] where gap(t) changes sign (glo > 0 >=
// ghi): three bisections, then a secant on the final bracket, which is exact
// for locally planar ground.
template <typename Gap>
double refineCrossing(Gap&& gap, double lo, double hi, double glo, double ghi) {
  for (int b = 0; b < 3; ++b) {
    const double mid = 0.5 * (lo + hi);
    const double gm = gap(mid);
    if (gm > 0.0) {
      lo = mid;
      glo = gm;
    } else {
      hi = mid;
      ghi = gm;
    }
  }
  return lo + (hi - lo) * glo / (glo - ghi);
}

}  // namespace

// inline: marchTerrain calls it in its innermost loop (defined and used only here).
inline double World::pyramidCellMax(const MaxLevel& lv, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t,
                             double t_out, double inv_dx, double inv_dy, double& t_cell) const {
  // The cell is looked up just after t, so a ray on a cell border is in the
  // cell it enters.
  const double tp = t + 1e-4;
  const int ci = std::clamp(static_cast<int>((o.x() + tp * d.x() - min_x_) * lv.inv_cell_m), 0, lv.nx - 1);
  const int cj = std::clamp(static_cast<int>((o.y() + tp * d.y() - min_y_) * lv.inv_cell_m), 0, lv.ny - 1);
  t_cell = t_out;
  if (inv_dx != 0.0) t_cell = std::min(t_cell, (min_x_ + (ci + (d.x() > 0.0 ? 1 : 0)) * lv.cell_m - o.x()) * inv_dx);
  if (inv_dy != 0.0) t_cell = std::min(t_cell, (min_y_ + (cj + (d.y() > 0.0 ? 1 : 0)) * lv.cell_m - o.y()) * inv_dy);
  t_cell = std::max(t_cell, tp);
  return lv.max[static_cast<std::size_t>(cj) * static_cast<std::size_t>(lv.nx) + static_cast<std::size_t>(ci)];
}

bool World::marchTerrain(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max, double& t_hit) const {
  // Inside the bounds: adaptive steps, where the step is the height gap
  // divided by a (relaxed) bound on how fast the gap can close, never below a
  // floor that grows with range (the pixel footprint), and coarse cells whose
  // max height is below the ray are skipped in one jump. A sign change is
  // refined by bisection and a final secant step. Beyond the bounds the
  // ground is the plane z = far_height_m_ (analytic).
  constexpr double kSlopeBound = 0.45;
  const double res = config_.grid_resolution_m;
  const double max_x = min_x_ + (nx_ - 1) * res;
  const double max_y = min_y_ + (ny_ - 1) * res;
  // Ray span inside the bounds.
  double t_in = 0.0, t_out = t_max;
  clipToBox(o, d, {min_x_, min_y_}, {max_x, max_y}, t_in, t_out);
  auto farPlane = [&](double t_from) {
    if (d.z() >= -1e-9) return false;
    const double t = (far_height_m_ - o.z()) / d.z();
    if (t < t_from || t > t_max) return false;
    t_hit = t;
    return true;
  };
  if (t_in > 0.0 || t_out <= t_in) {
    // Origin outside the bounds: only the far plane is handled.
    return farPlane(0.0);
  }
  const double dxy = std::sqrt(d.x() * d.x() + d.y() * d.y());
  const double closing = kSlopeBound * dxy + std::max(-d.z(), 0.0);
  const double inv_closing = 1.0 / std::max(closing, 1e-3);
  const double inv_dx = std::abs(d.x()) > 1e-12 ? 1.0 / d.x() : 0.0;
  const double inv_dy = std::abs(d.y()) > 1e-12 ? 1.0 / d.y() : 0.0;
  double t = 0.02;
  // Height of the ray above the visible surface at t (< 0 below it).
  const auto gap = [&](double tt) { return o.z() + tt * d.z() - surfaceHeight(o.x() + tt * d.x(), o.y() + tt * d.y()); };
  double g = gap(t);
  if (g <= 0.0) {
    t_hit = t;
    return true;
  }
  bool g_valid = true;
  const int top = static_cast<int>(levels_.size()) - 1;
  int lvl = top;
  double fine_until = -1.0;  // inside this level-0 cell the check already failed
  for (int it = 0; it < 800; ++it) {
    // Max-pyramid descent: try to skip the cell of the current level; on
    // success climb a level, on failure descend; at level 0 take a fine step.
    if (lvl > 0 || t >= fine_until) {
      double t_cell = 0.0;
      const double cmax = pyramidCellMax(levels_[static_cast<std::size_t>(lvl)], o, d, t, t_out, inv_dx, inv_dy, t_cell);
      if (std::min(o.z() + t * d.z(), o.z() + t_cell * d.z()) > cmax) {
        if (t_cell >= t_out) return t_out < t_max && farPlane(t_out);
        t = t_cell;
        g_valid = false;
        lvl = std::min(lvl + 1, top);
        continue;
      }
      // The ray cannot meet the ground in this cell before it has dropped to
      // the cell's max height: jump there (exact and safe).
      const double z_now = o.z() + t * d.z();
      if (d.z() < 0.0 && z_now > cmax) {
        t += (z_now - cmax) / -d.z();
        g_valid = false;
      }
      if (lvl > 0) {
        --lvl;
        continue;
      }
      fine_until = t_cell;
    }
    if (!g_valid) {
      g = gap(t);
      g_valid = true;
    }
    const double step = std::max(g * inv_closing, 0.03 + 0.006 * t);
    double tn = t + step;
    bool last = false;
    if (tn >= t_out) {
      tn = t_out;
      last = true;
    }
    const double zn = o.z() + tn * d.z();
    const double gn = zn - surfaceHeight(o.x() + tn * d.x(), o.y() + tn * d.y());
    if (gn <= 0.0) {
      t_hit = refineCrossing(gap, t, tn, g, gn);
      return true;
    }
    if (last) return t_out < t_max && farPlane(t_out);
    if (d.z() >= 0.0 && zn > max_surface_m_) return false;
    t = tn;
    g = gn;
  }
  return false;
}

namespace {

// 2-D DDA (Amanatides & Woo) over a grid of nx x ny cells of size cs with
// lower corner mn, for t in [t0, t1] (already clipped to the grid); visit(i,
// j, t_enter, t_exit) returns true to stop. Returns true if stopped.
template <typename Fn>
bool dda2d(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t0, double t1, const Eigen::Vector2d& mn,
           double cs, int nx, int ny, Fn&& visit) {
  const double tp = t0 + 1e-9;
  int i = std::clamp(static_cast<int>(std::floor((o.x() + tp * d.x() - mn.x()) / cs)), 0, nx - 1);
  int j = std::clamp(static_cast<int>(std::floor((o.y() + tp * d.y() - mn.y()) / cs)), 0, ny - 1);
  const int si = d.x() > 0.0 ? 1 : -1;
  const int sj = d.y() > 0.0 ? 1 : -1;
  const double inf = std::numeric_limits<double>::infinity();
  double tmx = std::abs(d.x()) < 1e-12 ? inf : (mn.x() + (i + (si > 0 ? 1 : 0)) * cs - o.x()) / d.x();
  double tmy = std::abs(d.y()) < 1e-12 ? inf : (mn.y() + (j + (sj > 0 ? 1 : 0)) * cs - o.y()) / d.y();
  const double tdx = std::abs(d.x()) < 1e-12 ? inf : cs / std::abs(d.x());
  const double tdy = std::abs(d.y()) < 1e-12 ? inf : cs / std::abs(d.y());
  double t = t0;
  while (t <= t1) {
    const double t_exit = std::min({tmx, tmy, t1});
    if (visit(i, j, t, t_exit)) return true;
    if (t_exit >= t1) return false;
    if (tmx < tmy) {
      i += si;
      t = tmx;
      tmx += tdx;
      if (i < 0 || i >= nx) return false;
    } else {
      j += sj;
      t = tmy;
      tmy += tdy;
      if (j < 0 || j >= ny) return false;
    }
  }
  return false;
}

}  // namespace

template <typename Fn>
void World::traverseHash(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max, Fn&& visit) const {
  const Eigen::Vector2d mn = scenario_.bounds_min_map;
  const double cs = config_.hash_cell_m;
  const Eigen::Vector2d mx = mn + Eigen::Vector2d(hx_ * cs, hy_ * cs);
  double t0 = 0.0, t1 = t_max;
  for (int a = 0; a < 2; ++a) {
    if (std::abs(d[a]) < 1e-12) {
      if (o[a] < mn[a] || o[a] > mx[a]) return;
      continue;
    }
    double ta = (mn[a] - o[a]) / d[a];
    double tb = (mx[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (t0 > t1) return;
  // Nothing visible is left once the ray is above every object and climbing,
  // or below all ground and descending: clip [t0, t1] to that band.
  if (std::abs(d.z()) > 1e-12) {
    const double t_top = (max_object_top_m_ - o.z()) / d.z();
    const double t_bottom = (min_surface_m_ - 0.05 - o.z()) / d.z();
    t1 = std::min(t1, std::max(t_top, t_bottom));
    t0 = std::max(t0, std::min(t_top, t_bottom));
    if (t0 > t1) return;
  }
  const double scs = cs * kSuperCells;
  dda2d(o, d, t0, t1, mn, scs, sx_, sy_, [&](int si, int sj, double ts0, double ts1) {
    const float top = super_top_[static_cast<std::size_t>(sj) * static_cast<std::size_t>(sx_) + static_cast<std::size_t>(si)];
    if (std::min(o.z() + ts0 * d.z(), o.z() + ts1 * d.z()) > top) return false;  // empty or passed over
    return dda2d(o, d, ts0, ts1, mn, cs, hx_, hy_, [&](int i, int j, double te, double tx) {
      const std::size_t c = static_cast<std::size_t>(j) * static_cast<std::size_t>(hx_) + static_cast<std::size_t>(i);
      return cell_start_[c] != cell_start_[c + 1] && visit(c, te, tx);
    });
  });
}

template <typename Fn>
bool World::forEachCandidate(std::size_t c, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_enter,
                             double t_exit, double t_lo, const double& t_hi, Fn&& visit) const {
  // Two cheap tests on the 24-byte ItemBound before a Primitive is touched:
  // the ray's z band over the cell against the item's z extent, then the
  // ray against its bounding sphere.
  const double za = o.z() + t_enter * d.z(), zb = o.z() + t_exit * d.z();
  const double z_lo = std::min(za, zb), z_hi = std::max(za, zb);
  for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
    const ItemBound& b = cell_bounds_[k];
    if (z_lo > b.z_max || z_hi < b.z_min) continue;
    const double ocx = b.cx - o.x(), ocy = b.cy - o.y(), ocz = b.cz - o.z();
    const double tca = ocx * d.x() + ocy * d.y() + ocz * d.z();
    if (tca - b.r > t_hi || tca + b.r < t_lo || ocx * ocx + ocy * ocy + ocz * ocz - tca * tca > b.r * b.r) continue;
    if (visit(cell_items_[k])) return true;
  }
  return false;
}

namespace {
// Tall grass as blades: a grid of kBladeSpacingM cells, a share kBladeCover
// of which holds a vertical blade reaching 75-100 % of the canopy height
// there. Stereo then sees a mix of blade faces at many depths and, nearby,
// the ground between them: the penetrable vegetation H's density feature
// (points / (points + pass-throughs)) is for. Blades are a pure function of
// world position, so both cameras of a head see the same ones.
constexpr double kBladeSpacingM = 0.04;
constexpr double kBladeCover = 0.08;
constexpr double kMinCanopyM = 0.05;   // thinner canopy (the tapered edge) is surface, not blades
constexpr int kMaxBladeSteps = 600;    // 24 m of canopy at most; then the ray stops where it is
}  // namespace

bool World::inCanopy(const Eigen::Vector3d& p_map) const {
  if (terrainAt(p_map.x(), p_map.y()) != TerrainType::TallGrass) return false;
  return surfaceHeight(p_map.x(), p_map.y()) - groundHeight(p_map.x(), p_map.y()) > kMinCanopyM;
}

std::optional<double> World::bladeTop(std::int64_t i, std::int64_t j) const {
  const std::uint64_t h = hashCombine(hashCombine(scenario_.seed ^ 0xb1ade5ULL, static_cast<std::uint64_t>(i)),
                                      static_cast<std::uint64_t>(j));
  if (hashToUnit(h) >= kBladeCover) return std::nullopt;
  const double x = (static_cast<double>(i) + 0.5) * kBladeSpacingM;
  const double y = (static_cast<double>(j) + 0.5) * kBladeSpacingM;
  if (terrainAt(x, y) != TerrainType::TallGrass) return std::nullopt;
  const double ground = groundHeight(x, y);
  const double canopy = surfaceHeight(x, y) - ground;
  if (canopy <= kMinCanopyM) return std::nullopt;
  return ground + canopy * (0.75 + 0.25 * hashToUnit(mix64(h)));
}

bool World::terrainHit(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max, double& t_hit,
                       Eigen::Vector3d& n_map) const {
  double t_start = 0.0;
  for (int entries = 0; entries < 8; ++entries) {
    double t_rel = 0.0;
    const Eigen::Vector3d o_seg = o + t_start * d;
    if (!marchTerrain(o_seg, d, t_max - t_start, t_rel)) return false;
    double t = t_start + t_rel;
    Eigen::Vector3d p = o + t * d;
    if (!inCanopy(p)) {
      t_hit = t;
      const Eigen::Vector2d gr = surfaceGradient(p.x(), p.y());
      n_map = Eigen::Vector3d(-gr.x(), -gr.y(), 1.0).normalized();
      return true;
    }
    // Inside the canopy envelope: walk the blade cells (2-D DDA) until the
    // ray meets a blade below its top, the ground, or leaves the envelope.
    std::int64_t i = static_cast<std::int64_t>(std::floor(p.x() / kBladeSpacingM));
    std::int64_t j = static_cast<std::int64_t>(std::floor(p.y() / kBladeSpacingM));
    const int si = d.x() >= 0.0 ? 1 : -1, sj = d.y() >= 0.0 ? 1 : -1;
    const double inf = std::numeric_limits<double>::infinity();
    const double dti = std::abs(d.x()) > 1e-12 ? kBladeSpacingM / std::abs(d.x()) : inf;
    const double dtj = std::abs(d.y()) > 1e-12 ? kBladeSpacingM / std::abs(d.y()) : inf;
    double ti = std::abs(d.x()) > 1e-12 ? t + ((static_cast<double>(i + (si > 0 ? 1 : 0)) * kBladeSpacingM) - p.x()) / d.x() : inf;
    double tj = std::abs(d.y()) > 1e-12 ? t + ((static_cast<double>(j + (sj > 0 ? 1 : 0)) * kBladeSpacingM) - p.y()) / d.y() : inf;
    const Eigen::Vector3d horizontal(d.x(), d.y(), 0.0);
    Eigen::Vector3d face = horizontal.norm() > 1e-9 ? Eigen::Vector3d(-horizontal.normalized()) : Eigen::Vector3d::UnitZ();
    bool left_envelope = false;
    for (int step = 0; step < kMaxBladeSteps; ++step) {
      if (const auto top = bladeTop(i, j); top && o.z() + t * d.z() <= *top) {
        t_hit = t;
        n_map = face;
        return true;
      }
      const double t_next = std::min({ti, tj, t_max});
      const Eigen::Vector3d q = o + t_next * d;
      const double g = groundHeight(q.x(), q.y());
      if (q.z() <= g) {
        // The ground between the blades; the crossing by linear interpolation.
        const Eigen::Vector3d a = o + t * d;
        const double ga = a.z() - groundHeight(a.x(), a.y());
        const double gb = q.z() - g;
        t_hit = t + (t_next - t) * std::clamp(ga / std::max(ga - gb, 1e-12), 0.0, 1.0);
        const Eigen::Vector3d h = o + t_hit * d;
        const Eigen::Vector2d gr = groundGradient(h.x(), h.y());
        n_map = Eigen::Vector3d(-gr.x(), -gr.y(), 1.0).normalized();
        return true;
      }
      if (t_next >= t_max) return false;
      if (q.z() > surfaceHeight(q.x(), q.y()) || !inCanopy(q)) {
        left_envelope = true;  // over a lower clump or out of the field: march on from here
        t_start = t_next + 1e-4;
        break;
      }
      t = t_next;
      if (ti < tj) {
        i += si;
        ti += dti;
        face = Eigen::Vector3d(-si, 0.0, 0.0);
      } else {
        j += sj;
        tj += dtj;
        face = Eigen::Vector3d(0.0, -sj, 0.0);
      }
    }
    if (!left_envelope) {
      t_hit = t;  // a very long path through grass: it stops here
      n_map = face;
      return true;
    }
  }
  return false;
}

RayHit World::castRay(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max) const {
  // Objects first (the hash walk stops once a descending ray is below all
  // ground), then the terrain march only up to the nearest object hit: in a
  // forest most rays end on a trunk or crown and never march far.
  RayHit hit;
  double best = t_max;
  int best_prim = -1;
  Eigen::Vector3d best_n = Eigen::Vector3d::UnitZ();
  // Steeply descending rays meet the ground soon: march first and walk the
  // objects only up to that hit.
  double t_terrain = 0.0;
  Eigen::Vector3d n_terrain = Eigen::Vector3d::UnitZ();
  const bool terrain_first = d.z() < -0.08;
  bool terrain = false;
  if (terrain_first) {
    terrain = terrainHit(o, d, t_max, t_terrain, n_terrain);
    if (terrain) best = t_terrain;
  }
  if (!primitives_.empty()) {
    traverseHash(o, d, best, [&](std::size_t c, double t_enter, double t_exit) {
      // Culled against the nearest hit so far: best shrinks as hits are found.
      forEachCandidate(c, o, d, t_enter, t_exit, 0.0, best, [&](std::uint32_t item) {
        double t;
        Eigen::Vector3d n;
        if (primitives_[item].intersect(o, d, 1e-4, best, t, n)) {
          best = t;
          best_prim = static_cast<int>(item);
          best_n = n;
        }
        return false;
      });
      return best <= t_exit;
    });
  }
  if (terrain_first) {
    terrain = terrain && best_prim < 0;
  } else {
    terrain = terrainHit(o, d, best, t_terrain, n_terrain) && t_terrain < best;
  }
  if (terrain) {
    hit.kind = RayHit::Kind::Terrain;
    best = t_terrain;
    hit.normal_map = n_terrain;
  } else if (best_prim >= 0) {
    hit.kind = RayHit::Kind::Object;
    hit.primitive = best_prim;
    hit.normal_map = best_n;
  } else {
    hit.kind = RayHit::Kind::Sky;
    hit.t = t_max;
    return hit;
  }
  hit.t = best;
  hit.point_map = o + best * d;
  return hit;
}

bool World::occluded(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min, double t_max) const {
  bool blocked = false;
  if (primitives_.empty()) return false;
  traverseHash(o, d, t_max, [&](std::size_t c, double t_enter, double t_exit) {
    return forEachCandidate(c, o, d, t_enter, t_exit, t_min, t_max, [&](std::uint32_t item) {
      double t;
      Eigen::Vector3d n;
      blocked = primitives_[item].intersect(o, d, t_min, t_max, t, n);
      return blocked;
    });
  });
  return blocked;
}

}  // namespace farsight::sim
