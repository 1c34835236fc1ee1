#include "services/sim/core/world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace farsight::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;

double segmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

Eigen::Matrix3d rotZ(double yaw_rad) { return Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

std::uint8_t terrainCost(TerrainType t) {
  switch (t) {
    case TerrainType::Gravel:
    case TerrainType::Soil:
    case TerrainType::Grass: return kCostLow;
    case TerrainType::Sand: return kCostIntermediate;
    case TerrainType::Mud: return kCostHigh;
    // Traversable with drag: the robot pushes through it (H: terrain a naive
    // height measure calls lethal but a human deems traversable).
    case TerrainType::TallGrass: return kCostIntermediate;
  }
  return kCostLow;
}

}  // namespace

const char* toString(SemanticClass cls) {
  switch (cls) {
    case SemanticClass::Gravel: return "gravel";
    case SemanticClass::Soil: return "soil";
    case SemanticClass::Grass: return "grass";
    case SemanticClass::Sand: return "sand";
    case SemanticClass::Mud: return "mud";
    case SemanticClass::TallGrass: return "tall_grass";
    case SemanticClass::Rock: return "rock";
    case SemanticClass::HayBale: return "hay_bale";
    case SemanticClass::TreeTrunk: return "tree_trunk";
    case SemanticClass::Canopy: return "canopy";
    case SemanticClass::Bush: return "bush";
    case SemanticClass::Fence: return "fence";
    case SemanticClass::Sky: return "sky";
  }
  return "?";
}

double SlipCurve::slip(double slope_deg) const {
  if (slope_deg >= 0.0) {
    const double q = slope_deg / scale_deg;
    return base + (max - base) * (1.0 - std::exp(-q * q));
  }
  return std::max(-0.1, base * (1.0 + slope_deg / scale_deg));
}

SlipCurve slipCurveFor(TerrainType type) {
  // Shapes after J Fig. 7: loose and wet surfaces lose traction at lower slopes.
  switch (type) {
    case TerrainType::Gravel: return {0.03, 0.60, 18.0};
    case TerrainType::Soil: return {0.05, 0.75, 16.0};
    case TerrainType::Grass: return {0.06, 0.70, 15.0};
    case TerrainType::Sand: return {0.12, 0.95, 11.0};
    case TerrainType::Mud: return {0.20, 1.00, 8.0};
    case TerrainType::TallGrass: return {0.08, 0.75, 14.0};
  }
  return {};
}

Status WorldConfig::validate() const {
  if (!(grid_resolution_m > 0.01 && grid_resolution_m <= 1.0)) return makeError("world.grid_resolution_m: must be within (0.01, 1]");
  if (!(hash_cell_m >= 0.5 && hash_cell_m <= 50.0)) return makeError("world.hash_cell_m: must be within [0.5, 50]");
  if (!(max_range_m > 1.0)) return makeError("world.max_range_m: must be > 1");
  if (!(slope_intermediate_deg < slope_high_deg && slope_high_deg < slope_lethal_deg)) {
    return makeError("world.slope_*_deg: need intermediate < high < lethal");
  }
  if (!(robot_height_m > obstacle_clearance_m)) return makeError("world.robot_height_m: must exceed obstacle_clearance_m");
  return okStatus();
}

// ---------------------------------------------------------------- primitives

void Primitive::updateBounds() {
  // Half-extent of the oriented shape along each map axis.
  Eigen::Vector3d ext;
  for (int a = 0; a < 3; ++a) {
    ext[a] = R_map_local.row(a).cwiseAbs().dot(half_m);
  }
  aabb_min_map = center_map.head<2>() - ext.head<2>();
  aabb_max_map = center_map.head<2>() + ext.head<2>();
  z_max_m = center_map.z() + ext.z();
  switch (shape) {
    case Shape::Ellipsoid: bound_radius_m = half_m.maxCoeff(); break;
    case Shape::Cylinder: bound_radius_m = std::hypot(half_m.x(), half_m.z()); break;
    case Shape::Box: bound_radius_m = half_m.norm(); break;
  }
}

bool Primitive::contains(const Eigen::Vector3d& p_map) const {
  const Eigen::Vector3d q = R_map_local.transpose() * (p_map - center_map);
  switch (shape) {
    case Shape::Ellipsoid: return q.cwiseQuotient(half_m).squaredNorm() < 1.0;
    case Shape::Cylinder:
      return q.x() * q.x() + q.y() * q.y() < half_m.x() * half_m.x() && std::abs(q.z()) < half_m.z();
    case Shape::Box: return (q.cwiseAbs().array() < half_m.array()).all();
  }
  return false;
}

bool Primitive::intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min, double t_max, double& t,
                          Eigen::Vector3d& normal_map) const {
  // Bounding-sphere rejection before the local-frame transform (d is unit).
  const Eigen::Vector3d oc = center_map - o;
  const double tca = oc.dot(d);
  const double rb = bound_radius_m;
  if (tca + rb < t_min || tca - rb > t_max || oc.squaredNorm() - tca * tca > rb * rb) return false;
  const Eigen::Vector3d ol = R_map_local.transpose() * (o - center_map);
  const Eigen::Vector3d dl = R_map_local.transpose() * d;
  switch (shape) {
    case Shape::Ellipsoid: {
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
      normal_map = (R_map_local * pl.cwiseQuotient(half_m.cwiseProduct(half_m))).normalized();
      return true;
    }
    case Shape::Cylinder: {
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
      normal_map = (R_map_local * nl).normalized();
      return true;
    }
    case Shape::Box: {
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
      Eigen::Vector3d nl = Eigen::Vector3d::Zero();
      nl[axis] = sign;
      normal_map = R_map_local * nl;
      return true;
    }
  }
  return false;
}

// --------------------------------------------------------------------- build

World::World(const Scenario& scenario, const WorldConfig& config) : scenario_(scenario), config_(config) {
  for (int i = 0; i < 6; ++i) {
    noise_.emplace_back(hashCombine(scenario.seed, 0x5eed0000ULL + static_cast<std::uint64_t>(i)));
  }
}

Result<std::shared_ptr<const World>> World::build(const Scenario& scenario, const WorldConfig& config) {
  if (Status st = config.validate(); !st.ok()) return st.error();
  if (Status st = scenario.validate(); !st.ok()) return st.error();
  const Eigen::Vector2d size = scenario.bounds_max_map - scenario.bounds_min_map;
  if (size.x() / config.grid_resolution_m * size.y() / config.grid_resolution_m > 6.0e7) {
    return makeError("bounds: world too large for world.grid_resolution_m (over 6e7 raster nodes)");
  }
  std::shared_ptr<World> w(new World(scenario, config));
  w->buildRasters();
  w->placeScatter();
  w->buildPrimitives();
  w->buildHash();
  return std::shared_ptr<const World>(std::move(w));
}

double World::closedFormGround(double x, double y) const {
  const Eigen::Vector2d p(x, y);
  // Base undulation: a few octaves of smooth noise, 7 m features.
  double h = scenario_.roughness_m * 2.0 * (noise_[0].fbm(x / 7.0, y / 7.0, 4) - 0.5);
  for (const TerrainFeature& f : scenario_.features) {
    switch (f.kind) {
      case TerrainFeature::Kind::Plane: {
        const Eigen::Vector2d dir(std::cos(f.direction_deg * kDegToRad), std::sin(f.direction_deg * kDegToRad));
        h += std::tan(f.slope_deg * kDegToRad) * (p - f.center_map).dot(dir);
        break;
      }
      case TerrainFeature::Kind::Hill: {
        const double sigma = 0.5 * f.radius_m;
        h += f.height_m * std::exp(-(p - f.center_map).squaredNorm() / (2.0 * sigma * sigma));
        break;
      }
      case TerrainFeature::Kind::Ditch: {
        const double d = segmentDistance(p, f.center_map, f.end_map);
        const double hw = 0.5 * f.width_m;
        if (d < hw) h -= f.depth_m * 0.5 * (1.0 + std::cos(kPi * d / hw));
        break;
      }
      case TerrainFeature::Kind::Rough: {
        const double r = (p - f.center_map).norm();
        const double w = std::clamp((f.radius_m - r) / (0.3 * f.radius_m), 0.0, 1.0);
        if (w > 0.0) h += f.amplitude_m * w * 2.0 * (noise_[1].fbm(x / 0.45, y / 0.45, 3) - 0.5);
        break;
      }
      case TerrainFeature::Kind::Ramp: {
        const Eigen::Vector2d dir(std::cos(f.direction_deg * kDegToRad), std::sin(f.direction_deg * kDegToRad));
        const double s = (p - f.center_map).dot(dir);
        h += std::tan(f.slope_deg * kDegToRad) * std::clamp(s, 0.0, f.length_m);
        break;
      }
    }
  }
  return h;
}

void World::buildRasters() {
  const double res = config_.grid_resolution_m;
  const Eigen::Vector2d mn = scenario_.bounds_min_map;
  const Eigen::Vector2d size = scenario_.bounds_max_map - mn;
  nx_ = static_cast<int>(std::floor(size.x() / res)) + 1;
  ny_ = static_cast<int>(std::floor(size.y() / res)) + 1;
  const std::size_t n = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  min_x_ = mn.x();
  min_y_ = mn.y();
  inv_res_ = 1.0 / res;
  max_fx_ = nx_ - 1;
  max_fy_ = ny_ - 1;
  ground_.assign(n, 0.0F);
  surface_.assign(n, 0.0F);
  region_.assign(n, -1);
  for (int j = 0; j < ny_; ++j) {
    for (int i = 0; i < nx_; ++i) {
      ground_[static_cast<std::size_t>(j) * nx_ + i] = static_cast<float>(closedFormGround(mn.x() + i * res, mn.y() + j * res));
    }
  }
  // Region boundaries are domain-warped by smooth noise so paths and patches
  // have ragged natural edges; the raster is the truth, so the warp is too.
  auto warped = [&](double x, double y) {
    return Eigen::Vector2d(x + 0.8 * (noise_[3].sample(x / 1.7, y / 1.7) - 0.5),
                           y + 0.8 * (noise_[3].sample(x / 1.7 + 40.0, y / 1.7 + 40.0) - 0.5));
  };
  std::vector<float> grass_sd(n, 0.0F);
  for (std::size_t k = 0; k < scenario_.regions.size(); ++k) {
    const Region& reg = scenario_.regions[k];
    // Bounding box of the shape, padded by the warp amplitude.
    Eigen::Vector2d lo, hi;
    const Shape& s = reg.shape;
    if (s.kind == Shape::Kind::Circle) {
      lo = s.center_map.array() - s.radius_m;
      hi = s.center_map.array() + s.radius_m;
    } else if (s.kind == Shape::Kind::Rect) {
      const double r = 0.5 * s.size_m.norm();
      lo = s.center_map.array() - r;
      hi = s.center_map.array() + r;
    } else {
      lo = hi = s.points_map.front();
      for (const auto& q : s.points_map) {
        lo = lo.cwiseMin(q);
        hi = hi.cwiseMax(q);
      }
      lo.array() -= 0.5 * s.width_m;
      hi.array() += 0.5 * s.width_m;
    }
    lo.array() -= 0.6;
    hi.array() += 0.6;
    const int i0 = std::max(0, static_cast<int>(std::floor((lo.x() - mn.x()) / res)));
    const int i1 = std::min(nx_ - 1, static_cast<int>(std::ceil((hi.x() - mn.x()) / res)));
    const int j0 = std::max(0, static_cast<int>(std::floor((lo.y() - mn.y()) / res)));
    const int j1 = std::min(ny_ - 1, static_cast<int>(std::ceil((hi.y() - mn.y()) / res)));
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        const double sd = s.signedDistance(warped(mn.x() + i * res, mn.y() + j * res));
        if (sd <= 0.0) {
          const std::size_t idx = static_cast<std::size_t>(j) * nx_ + i;
          region_[idx] = static_cast<std::int16_t>(k);
          grass_sd[idx] = static_cast<float>(sd);
        }
      }
    }
  }
  max_surface_m_ = -1e30;
  min_surface_m_ = 1e30;
  for (int j = 0; j < ny_; ++j) {
    for (int i = 0; i < nx_; ++i) {
      const std::size_t idx = static_cast<std::size_t>(j) * nx_ + i;
      double top = ground_[idx];
      const int r = region_[idx];
      if (r >= 0 && scenario_.regions[static_cast<std::size_t>(r)].terrain == TerrainType::TallGrass) {
        const double x = mn.x() + i * res;
        const double y = mn.y() + j * res;
        // Clumpy canopy height, tapering to the ground over 0.5 m at the edge.
        const double clump = 0.65 + 0.7 * noise_[2].fbm(x / 0.5, y / 0.5, 2);
        const double taper = std::clamp(-static_cast<double>(grass_sd[idx]) / 0.5, 0.0, 1.0);
        top += scenario_.regions[static_cast<std::size_t>(r)].grass_height_m * clump * std::sqrt(taper);
      }
      surface_[idx] = static_cast<float>(top);
      max_surface_m_ = std::max(max_surface_m_, top);
      min_surface_m_ = std::min(min_surface_m_, top);
    }
  }
  levels_.clear();
  for (int cell_nodes = kCoarseNodes; ; cell_nodes *= 8) {
    MaxLevel lv;
    lv.cell_nodes = cell_nodes;
    lv.cell_m = cell_nodes * res;
    lv.inv_cell_m = 1.0 / lv.cell_m;
    lv.nx = (nx_ - 1 + cell_nodes - 1) / cell_nodes;
    lv.ny = (ny_ - 1 + cell_nodes - 1) / cell_nodes;
    lv.max.assign(static_cast<std::size_t>(lv.nx) * static_cast<std::size_t>(lv.ny), -1e30F);
    for (int j = 0; j < ny_; ++j) {
      for (int i = 0; i < nx_; ++i) {
        const float hgt = surface_[static_cast<std::size_t>(j) * nx_ + i];
        // A node on a cell border belongs to both cells.
        for (int cj = std::max(0, (j - 1) / cell_nodes); cj <= std::min(lv.ny - 1, j / cell_nodes); ++cj)
          for (int ci = std::max(0, (i - 1) / cell_nodes); ci <= std::min(lv.nx - 1, i / cell_nodes); ++ci) {
            float& m = lv.max[static_cast<std::size_t>(cj) * lv.nx + ci];
            m = std::max(m, hgt);
          }
      }
    }
    const bool last = lv.nx <= 2 && lv.ny <= 2;
    levels_.push_back(std::move(lv));
    if (last || levels_.size() >= 4) break;
  }
  double border = 0.0;
  int count = 0;
  for (int i = 0; i < nx_; ++i) {
    border += ground_[static_cast<std::size_t>(i)] + ground_[static_cast<std::size_t>(ny_ - 1) * nx_ + i];
    count += 2;
  }
  for (int j = 0; j < ny_; ++j) {
    border += ground_[static_cast<std::size_t>(j) * nx_] + ground_[static_cast<std::size_t>(j) * nx_ + nx_ - 1];
    count += 2;
  }
  far_height_m_ = border / count;
}

void World::placeScatter() {
  objects_ = scenario_.objects;
  std::vector<const Shape*> paths;
  for (const Region& r : scenario_.regions) {
    if (r.shape.kind == Shape::Kind::Path) paths.push_back(&r.shape);
  }
  for (std::size_t k = 0; k < scenario_.scatter.size(); ++k) {
    const ScatterSpec& sp = scenario_.scatter[k];
    Rng rng(hashCombine(scenario_.seed, 0xca77e400ULL + k));
    Eigen::Vector2d lo, hi;
    if (sp.area.kind == Shape::Kind::Circle) {
      lo = sp.area.center_map.array() - sp.area.radius_m;
      hi = sp.area.center_map.array() + sp.area.radius_m;
    } else if (sp.area.kind == Shape::Kind::Rect) {
      const double r = 0.5 * sp.area.size_m.norm();
      lo = sp.area.center_map.array() - r;
      hi = sp.area.center_map.array() + r;
    } else {
      lo = hi = sp.area.points_map.front();
      for (const auto& q : sp.area.points_map) {
        lo = lo.cwiseMin(q);
        hi = hi.cwiseMax(q);
      }
      lo.array() -= sp.area.width_m;
      hi.array() += sp.area.width_m;
    }
    lo = lo.cwiseMax(scenario_.bounds_min_map);
    hi = hi.cwiseMin(scenario_.bounds_max_map);
    const std::size_t first = objects_.size();
    int placed = 0;
    for (int attempt = 0; attempt < sp.count * 40 && placed < sp.count; ++attempt) {
      const Eigen::Vector2d p(rng.uniform(lo.x(), hi.x()), rng.uniform(lo.y(), hi.y()));
      const double scale = rng.uniform(sp.scale_min, sp.scale_max);
      const double yaw = rng.uniform(0.0, 360.0);
      if (!sp.area.contains(p)) continue;
      if ((p - scenario_.start_map).norm() < sp.start_clearance_m) continue;
      bool ok = true;
      for (const Shape* path : paths) {
        if (path->signedDistance(p) < sp.path_clearance_m) ok = false;
      }
      for (std::size_t i = first; ok && i < objects_.size(); ++i) {
        if ((objects_[i].position_map - p).norm() < sp.min_spacing_m) ok = false;
      }
      if (!ok) continue;
      ObjectSpec o = sp.object;
      o.position_map = p;
      o.yaw_deg = yaw;
      o.size_m *= scale;
      o.radius_m *= scale;
      o.length_m *= scale;
      o.height_m *= scale;
      o.trunk_radius_m *= scale;
      o.canopy_radius_m *= scale;
      if (o.type == ObjectType::Fence) {
        o.end_map = p + 3.0 * scale * Eigen::Vector2d(std::cos(yaw * kDegToRad), std::sin(yaw * kDegToRad));
      }
      objects_.push_back(o);
      ++placed;
    }
  }
}

void World::buildPrimitives() {
  primitives_.clear();
  auto add = [&](Primitive p) {
    p.updateBounds();
    primitives_.push_back(p);
  };
  for (std::size_t id = 0; id < objects_.size(); ++id) {
    const ObjectSpec& o = objects_[id];
    Rng rng(hashCombine(scenario_.seed, 0x0b1ec700ULL + id));
    const double g = groundHeight(o.position_map.x(), o.position_map.y());
    const double yaw = o.yaw_deg * kDegToRad;
    Primitive p;
    p.object_id = static_cast<int>(id);
    p.variant = o.variant;
    switch (o.type) {
      case ObjectType::Rock: {
        p.shape = Primitive::Shape::Ellipsoid;
        p.cls = SemanticClass::Rock;
        p.half_m = 0.5 * o.size_m;
        // Partly buried (40% of the vertical half-axis) and slightly tilted.
        p.center_map = Eigen::Vector3d(o.position_map.x(), o.position_map.y(), g + 0.6 * p.half_m.z());
        p.R_map_local = rotZ(yaw) * Eigen::AngleAxisd(rng.uniform(-0.2, 0.2), Eigen::Vector3d::UnitX()).toRotationMatrix();
        add(p);
        break;
      }
      case ObjectType::HayBale: {
        p.shape = Primitive::Shape::Cylinder;
        p.cls = SemanticClass::HayBale;
        p.half_m = Eigen::Vector3d(o.radius_m, o.radius_m, 0.5 * o.length_m);
        if (o.standing) {
          p.R_map_local = rotZ(yaw);
          p.center_map = Eigen::Vector3d(o.position_map.x(), o.position_map.y(), g + 0.5 * o.length_m);
        } else {
          // Lying: the bale axis is horizontal along yaw.
          p.R_map_local = rotZ(yaw) * Eigen::AngleAxisd(kPi / 2.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
          p.center_map = Eigen::Vector3d(o.position_map.x(), o.position_map.y(), g + o.radius_m);
        }
        add(p);
        break;
      }
      case ObjectType::Tree: {
        p.shape = Primitive::Shape::Cylinder;
        p.cls = SemanticClass::TreeTrunk;
        const double trunk_top = 0.8 * o.height_m;
        const double half = 0.5 * (trunk_top + 0.3);
        p.half_m = Eigen::Vector3d(o.trunk_radius_m, o.trunk_radius_m, half);
        p.center_map = Eigen::Vector3d(o.position_map.x(), o.position_map.y(), g - 0.3 + half);
        add(p);
        // Canopy: a main lobe and three side lobes, never below 2.2 m so the
        // robot's mast passes under it.
        Primitive c;
        c.object_id = p.object_id;
        c.shape = Primitive::Shape::Ellipsoid;
        c.cls = SemanticClass::Canopy;
        c.solid = false;
        const double rc = o.canopy_radius_m;
        double cz = g + o.height_m - 0.85 * rc;
        cz = std::max(cz, g + 2.2 + 0.85 * rc);
        c.half_m = Eigen::Vector3d(rc, rc, 0.85 * rc);
        c.center_map = Eigen::Vector3d(o.position_map.x(), o.position_map.y(), cz);
        add(c);
        for (int l = 0; l < 3; ++l) {
          const double a = rng.uniform(0.0, 2.0 * kPi);
          const double rl = rc * rng.uniform(0.5, 0.7);
          Primitive lobe = c;
          lobe.half_m = Eigen::Vector3d(rl, rl, 0.8 * rl);
          lobe.center_map = c.center_map + Eigen::Vector3d(0.6 * rc * std::cos(a), 0.6 * rc * std::sin(a),
                                                          rng.uniform(-0.35, 0.1) * rc);
          lobe.center_map.z() = std::max(lobe.center_map.z(), g + 2.2 + 0.8 * rl);
          add(lobe);
        }
        break;
      }
      case ObjectType::Bush: {
        p.shape = Primitive::Shape::Ellipsoid;
        p.cls = SemanticClass::Bush;
        p.half_m = Eigen::Vector3d(o.radius_m, o.radius_m * 0.9, 0.5 * o.height_m);
        p.R_map_local = rotZ(yaw);
        p.center_map = Eigen::Vector3d(o.position_map.x(), o.position_map.y(), g + 0.45 * o.height_m);
        add(p);
        for (int l = 0; l < 2; ++l) {
          const double a = rng.uniform(0.0, 2.0 * kPi);
          Primitive lobe = p;
          lobe.half_m = Eigen::Vector3d(0.65 * o.radius_m, 0.6 * o.radius_m, 0.35 * o.height_m);
          lobe.center_map += Eigen::Vector3d(0.5 * o.radius_m * std::cos(a), 0.5 * o.radius_m * std::sin(a),
                                             -0.1 * o.height_m);
          add(lobe);
        }
        break;
      }
      case ObjectType::Fence: {
        const Eigen::Vector2d a = o.position_map;
        const Eigen::Vector2d b = o.end_map;
        const double len = (b - a).norm();
        const Eigen::Vector2d dir = (b - a) / len;
        const double fyaw = std::atan2(dir.y(), dir.x());
        const int posts = std::max(2, static_cast<int>(std::ceil(len / 2.5)) + 1);
        p.shape = Primitive::Shape::Box;
        p.cls = SemanticClass::Fence;
        p.R_map_local = rotZ(fyaw);
        std::vector<Eigen::Vector3d> post_base;
        for (int k = 0; k < posts; ++k) {
          const Eigen::Vector2d q = a + dir * (len * k / (posts - 1));
          const double gq = groundHeight(q.x(), q.y());
          post_base.emplace_back(q.x(), q.y(), gq);
          Primitive post = p;
          post.half_m = Eigen::Vector3d(0.06, 0.06, 0.5 * o.height_m + 0.1);
          post.center_map = Eigen::Vector3d(q.x(), q.y(), gq + 0.5 * o.height_m - 0.1);
          add(post);
        }
        // Two 0.18 m planks per bay: wide enough that the collision samples
        // (0.15 m apart vertically) always catch them.
        for (int k = 0; k + 1 < posts; ++k) {
          const Eigen::Vector3d mid = 0.5 * (post_base[static_cast<std::size_t>(k)] + post_base[static_cast<std::size_t>(k) + 1]);
          const double bay = (post_base[static_cast<std::size_t>(k) + 1] - post_base[static_cast<std::size_t>(k)]).head<2>().norm();
          for (const double frac : {0.35, 0.8}) {
            Primitive plank = p;
            plank.half_m = Eigen::Vector3d(0.5 * bay, 0.025, 0.09);
            plank.center_map = Eigen::Vector3d(mid.x(), mid.y(), mid.z() + frac * o.height_m);
            add(plank);
          }
        }
        break;
      }
    }
  }
  max_object_top_m_ = -1e30;
  for (const Primitive& p : primitives_) max_object_top_m_ = std::max(max_object_top_m_, p.z_max_m);
}

void World::buildHash() {
  const Eigen::Vector2d mn = scenario_.bounds_min_map;
  const Eigen::Vector2d size = scenario_.bounds_max_map - mn;
  const double cs = config_.hash_cell_m;
  hx_ = std::max(1, static_cast<int>(std::ceil(size.x() / cs)));
  hy_ = std::max(1, static_cast<int>(std::ceil(size.y() / cs)));
  const std::size_t cells = static_cast<std::size_t>(hx_) * static_cast<std::size_t>(hy_);
  std::vector<std::uint32_t> counts(cells + 1, 0);
  auto range = [&](const Primitive& p, int& i0, int& i1, int& j0, int& j1) {
    i0 = std::clamp(static_cast<int>(std::floor((p.aabb_min_map.x() - mn.x()) / cs)), 0, hx_ - 1);
    i1 = std::clamp(static_cast<int>(std::floor((p.aabb_max_map.x() - mn.x()) / cs)), 0, hx_ - 1);
    j0 = std::clamp(static_cast<int>(std::floor((p.aabb_min_map.y() - mn.y()) / cs)), 0, hy_ - 1);
    j1 = std::clamp(static_cast<int>(std::floor((p.aabb_max_map.y() - mn.y()) / cs)), 0, hy_ - 1);
  };
  for (const Primitive& p : primitives_) {
    int i0, i1, j0, j1;
    range(p, i0, i1, j0, j1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) ++counts[static_cast<std::size_t>(j) * hx_ + i + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) counts[c + 1] += counts[c];
  cell_start_ = counts;
  cell_items_.assign(counts[cells], 0);
  std::vector<std::uint32_t> fill(counts.begin(), counts.end() - 1);
  for (std::size_t k = 0; k < primitives_.size(); ++k) {
    int i0, i1, j0, j1;
    range(primitives_[k], i0, i1, j0, j1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) cell_items_[fill[static_cast<std::size_t>(j) * hx_ + i]++] = static_cast<std::uint32_t>(k);
  }
  cell_bounds_.resize(cell_items_.size());
  for (std::size_t k = 0; k < cell_items_.size(); ++k) {
    const Primitive& p = primitives_[cell_items_[k]];
    cell_bounds_[k] = ItemBound{static_cast<float>(p.center_map.x()), static_cast<float>(p.center_map.y()),
                                static_cast<float>(p.center_map.z()), static_cast<float>(p.bound_radius_m * 1.0001 + 1e-4),
                                static_cast<float>(2.0 * p.center_map.z() - p.z_max_m), static_cast<float>(p.z_max_m)};
  }
  sx_ = (hx_ + kSuperCells - 1) / kSuperCells;
  sy_ = (hy_ + kSuperCells - 1) / kSuperCells;
  super_top_.assign(static_cast<std::size_t>(sx_) * static_cast<std::size_t>(sy_), -1e30F);
  for (int j = 0; j < hy_; ++j) {
    for (int i = 0; i < hx_; ++i) {
      const std::size_t c = static_cast<std::size_t>(j) * hx_ + i;
      float& top = super_top_[static_cast<std::size_t>(j / kSuperCells) * sx_ + i / kSuperCells];
      for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
        top = std::max(top, static_cast<float>(primitives_[cell_items_[k]].z_max_m));
      }
    }
  }
}

// ------------------------------------------------------------------- queries

Eigen::Vector2d World::groundGradient(double x, double y) const {
  const double e = config_.grid_resolution_m;
  return {(groundHeight(x + e, y) - groundHeight(x - e, y)) / (2.0 * e),
          (groundHeight(x, y + e) - groundHeight(x, y - e)) / (2.0 * e)};
}

Eigen::Vector2d World::surfaceGradient(double x, double y) const {
  const double e = config_.grid_resolution_m;
  return {(surfaceHeight(x + e, y) - surfaceHeight(x - e, y)) / (2.0 * e),
          (surfaceHeight(x, y + e) - surfaceHeight(x, y - e)) / (2.0 * e)};
}

int World::regionAt(double x, double y) const {
  // Nearest node; coordinates below the bounds clamp to node 0.
  const int i = std::clamp(static_cast<int>((x - min_x_) * inv_res_ + 0.5), 0, nx_ - 1);
  const int j = std::clamp(static_cast<int>((y - min_y_) * inv_res_ + 0.5), 0, ny_ - 1);
  return region_[static_cast<std::size_t>(j) * nx_ + i];
}

TerrainType World::terrainAt(double x, double y) const {
  const int r = regionAt(x, y);
  return r < 0 ? scenario_.base_terrain : scenario_.regions[static_cast<std::size_t>(r)].terrain;
}

int World::variantAt(double x, double y) const {
  const int r = regionAt(x, y);
  return r < 0 ? scenario_.base_variant : scenario_.regions[static_cast<std::size_t>(r)].variant;
}

std::uint8_t World::slopeCost(double slope_deg) const {
  if (slope_deg >= config_.slope_lethal_deg) return kCostLethal;
  if (slope_deg >= config_.slope_high_deg) return kCostHigh;
  if (slope_deg >= config_.slope_intermediate_deg) return kCostIntermediate;
  return kCostLow;
}

GroundTruth World::groundTruth(double x, double y) const {
  GroundTruth gt;
  const int r = regionAt(x, y);
  gt.terrain = r < 0 ? scenario_.base_terrain : scenario_.regions[static_cast<std::size_t>(r)].terrain;
  gt.variant = r < 0 ? scenario_.base_variant : scenario_.regions[static_cast<std::size_t>(r)].variant;
  gt.drag = (r >= 0 && gt.terrain == TerrainType::TallGrass) ? scenario_.regions[static_cast<std::size_t>(r)].drag : 0.0;
  gt.cls = static_cast<SemanticClass>(gt.terrain);
  gt.height_m = groundHeight(x, y);
  gt.slope_deg = std::atan(groundGradient(x, y).norm()) / kDegToRad;
  gt.slip = slipCurveFor(gt.terrain);
  gt.cost = std::max(terrainCost(gt.terrain), slopeCost(gt.slope_deg));
  gt.geometric_cost = std::max(gt.terrain == TerrainType::TallGrass ? kCostIntermediate : kCostLow,
                               slopeCost(gt.slope_deg));
  // A solid crossing the vertical band the robot body sweeps makes the point lethal.
  const double cs = config_.hash_cell_m;
  const int i = static_cast<int>(std::floor((x - scenario_.bounds_min_map.x()) / cs));
  const int j = static_cast<int>(std::floor((y - scenario_.bounds_min_map.y()) / cs));
  if (i < 0 || j < 0 || i >= hx_ || j >= hy_) return gt;
  const std::size_t c = static_cast<std::size_t>(j) * hx_ + i;
  const Eigen::Vector3d o(x, y, gt.height_m + config_.obstacle_clearance_m);
  const double band = config_.robot_height_m - config_.obstacle_clearance_m;
  for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
    const Primitive& p = primitives_[cell_items_[k]];
    if (!p.solid) continue;
    if (x < p.aabb_min_map.x() || x > p.aabb_max_map.x() || y < p.aabb_min_map.y() || y > p.aabb_max_map.y()) continue;
    double t;
    Eigen::Vector3d n;
    if (p.contains(o) || p.intersect(o, Eigen::Vector3d::UnitZ(), 0.0, band, t, n)) {
      gt.cls = p.cls;
      gt.cost = kCostLethal;
      gt.geometric_cost = kCostLethal;
      break;
    }
  }
  return gt;
}

CostGrid World::groundTruthCostGrid(const Eigen::Vector2d& center_map, double extent_m, double resolution_m) const {
  CostGrid g;
  g.resolution_m = resolution_m;
  const int n = std::max(1, static_cast<int>(std::lround(extent_m / resolution_m)));
  g.origin_map = center_map - 0.5 * n * resolution_m * Eigen::Vector2d::Ones();
  g.cost = cv::Mat(n, n, CV_8UC1);
  g.cls = cv::Mat(n, n, CV_8UC1);
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) {
      std::uint8_t best = 0;
      SemanticClass cls = SemanticClass::Grass;
      for (int sy = 0; sy < 3; ++sy) {
        for (int sx = 0; sx < 3; ++sx) {
          const double x = g.origin_map.x() + (c + (sx + 0.5) / 3.0) * resolution_m;
          const double y = g.origin_map.y() + (r + (sy + 0.5) / 3.0) * resolution_m;
          const GroundTruth gt = groundTruth(x, y);
          if (gt.cost > best || (sx == 0 && sy == 0)) {
            if (gt.cost >= best) cls = gt.cls;
            best = std::max(best, gt.cost);
          }
        }
      }
      g.cost.at<std::uint8_t>(r, c) = best;
      g.cls.at<std::uint8_t>(r, c) = static_cast<std::uint8_t>(cls);
    }
  }
  return g;
}

// --------------------------------------------------------------- ray casting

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
  // Ray span inside the bounds (xy slab test).
  double t_in = 0.0, t_out = t_max;
  {
    const double lo[2] = {min_x_, min_y_};
    const double hi[2] = {max_x, max_y};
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
  double g = o.z() + t * d.z() - surfaceHeight(o.x() + t * d.x(), o.y() + t * d.y());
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
      const MaxLevel& lv = levels_[static_cast<std::size_t>(lvl)];
      const double tp = t + 1e-4;
      const int ci = std::clamp(static_cast<int>((o.x() + tp * d.x() - min_x_) * lv.inv_cell_m), 0, lv.nx - 1);
      const int cj = std::clamp(static_cast<int>((o.y() + tp * d.y() - min_y_) * lv.inv_cell_m), 0, lv.ny - 1);
      double t_cell = t_out;
      if (inv_dx != 0.0) t_cell = std::min(t_cell, (min_x_ + (ci + (d.x() > 0.0 ? 1 : 0)) * lv.cell_m - o.x()) * inv_dx);
      if (inv_dy != 0.0) t_cell = std::min(t_cell, (min_y_ + (cj + (d.y() > 0.0 ? 1 : 0)) * lv.cell_m - o.y()) * inv_dy);
      t_cell = std::max(t_cell, tp);
      const double cmax = lv.max[static_cast<std::size_t>(cj) * static_cast<std::size_t>(lv.nx) + static_cast<std::size_t>(ci)];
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
      g = o.z() + t * d.z() - surfaceHeight(o.x() + t * d.x(), o.y() + t * d.y());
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
      double lo = t, hi = tn, glo = g, ghi = gn;
      for (int b = 0; b < 3; ++b) {
        const double mid = 0.5 * (lo + hi);
        const double gm = o.z() + mid * d.z() - surfaceHeight(o.x() + mid * d.x(), o.y() + mid * d.y());
        if (gm > 0.0) {
          lo = mid;
          glo = gm;
        } else {
          hi = mid;
          ghi = gm;
        }
      }
      // Secant on the final bracket: exact for locally planar ground.
      t_hit = lo + (hi - lo) * glo / (glo - ghi);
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
      const double za = o.z() + t_enter * d.z(), zb = o.z() + t_exit * d.z();
      const double z_lo = std::min(za, zb), z_hi = std::max(za, zb);
      for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
        const ItemBound& b = cell_bounds_[k];
        if (z_lo > b.z_max || z_hi < b.z_min) continue;
        const double ocx = b.cx - o.x(), ocy = b.cy - o.y(), ocz = b.cz - o.z();
        const double tca = ocx * d.x() + ocy * d.y() + ocz * d.z();
        if (tca - b.r > best || tca + b.r < 0.0 || ocx * ocx + ocy * ocy + ocz * ocz - tca * tca > b.r * b.r) continue;
        const Primitive& p = primitives_[cell_items_[k]];
        double t;
        Eigen::Vector3d n;
        if (p.intersect(o, d, 1e-4, best, t, n)) {
          best = t;
          best_prim = static_cast<int>(cell_items_[k]);
          best_n = n;
        }
      }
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
    const double za = o.z() + t_enter * d.z(), zb = o.z() + t_exit * d.z();
    const double z_lo = std::min(za, zb), z_hi = std::max(za, zb);
    for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
      const ItemBound& b = cell_bounds_[k];
      if (z_lo > b.z_max || z_hi < b.z_min) continue;
      const double ocx = b.cx - o.x(), ocy = b.cy - o.y(), ocz = b.cz - o.z();
      const double tca = ocx * d.x() + ocy * d.y() + ocz * d.z();
      if (tca - b.r > t_max || tca + b.r < t_min || ocx * ocx + ocy * ocy + ocz * ocz - tca * tca > b.r * b.r) continue;
      const Primitive& p = primitives_[cell_items_[k]];
      double t;
      Eigen::Vector3d n;
      if (p.intersect(o, d, t_min, t_max, t, n)) {
        blocked = true;
        return true;
      }
    }
    return false;
  });
  return blocked;
}

int World::solidAt(const Eigen::Vector3d& p_map) const {
  const double cs = config_.hash_cell_m;
  const int i = static_cast<int>(std::floor((p_map.x() - scenario_.bounds_min_map.x()) / cs));
  const int j = static_cast<int>(std::floor((p_map.y() - scenario_.bounds_min_map.y()) / cs));
  if (i < 0 || j < 0 || i >= hx_ || j >= hy_) return -1;
  const std::size_t c = static_cast<std::size_t>(j) * hx_ + i;
  for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
    const Primitive& p = primitives_[cell_items_[k]];
    if (p.solid && p.contains(p_map)) return static_cast<int>(cell_items_[k]);
  }
  return -1;
}

void World::solidsNear(const Eigen::Vector2d& c_map, double radius_m, std::vector<int>& out) const {
  const double cs = config_.hash_cell_m;
  const Eigen::Vector2d mn = scenario_.bounds_min_map;
  const int i0 = std::max(0, static_cast<int>(std::floor((c_map.x() - radius_m - mn.x()) / cs)));
  const int i1 = std::min(hx_ - 1, static_cast<int>(std::floor((c_map.x() + radius_m - mn.x()) / cs)));
  const int j0 = std::max(0, static_cast<int>(std::floor((c_map.y() - radius_m - mn.y()) / cs)));
  const int j1 = std::min(hy_ - 1, static_cast<int>(std::floor((c_map.y() + radius_m - mn.y()) / cs)));
  const std::size_t first = out.size();
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) {
      const std::size_t c = static_cast<std::size_t>(j) * hx_ + i;
      for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
        const Primitive& p = primitives_[cell_items_[k]];
        if (!p.solid) continue;
        if (p.aabb_max_map.x() < c_map.x() - radius_m || p.aabb_min_map.x() > c_map.x() + radius_m ||
            p.aabb_max_map.y() < c_map.y() - radius_m || p.aabb_min_map.y() > c_map.y() + radius_m) continue;
        out.push_back(static_cast<int>(cell_items_[k]));
      }
    }
  }
  std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());
  out.erase(std::unique(out.begin() + static_cast<std::ptrdiff_t>(first), out.end()), out.end());
}

}  // namespace farsight::sim
