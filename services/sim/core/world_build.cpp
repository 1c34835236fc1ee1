// World construction (World::build): the height and region rasters, the
// scattered objects, their primitives and the obstacle hash grid.
#include "services/sim/core/world.hpp"

#include <algorithm>
#include <cmath>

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


// Axis-aligned bounding box of a shape; a path's polyline is padded by
// path_pad_m (its half width where the raster is painted, more for scatter).
void shapeBox(const Shape& s, double path_pad_m, Eigen::Vector2d& lo, Eigen::Vector2d& hi) {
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
    lo.array() -= path_pad_m;
    hi.array() += path_pad_m;
  }
}

// Each object type's primitives (World::buildPrimitives): p comes with the
// object's id and variant set, g is the ground height under the object, yaw
// its heading [rad]; add(p) finishes one primitive and stores it. The Rng
// draws are the object's own, in a fixed order (the world is deterministic).

template <typename Add>
void addRock(const ObjectSpec& o, Primitive p, double g, double yaw, Rng& rng, Add&& add) {
  p.shape = Primitive::Shape::Ellipsoid;
  p.cls = SemanticClass::Rock;
  p.half_m = 0.5 * o.size_m;
  // Partly buried (40% of the vertical half-axis) and slightly tilted.
  p.center_map = Eigen::Vector3d(o.position_map.x(), o.position_map.y(), g + 0.6 * p.half_m.z());
  p.R_map_local = rotZ(yaw) * Eigen::AngleAxisd(rng.uniform(-0.2, 0.2), Eigen::Vector3d::UnitX()).toRotationMatrix();
  add(p);
}

template <typename Add>
void addHayBale(const ObjectSpec& o, Primitive p, double g, double yaw, Add&& add) {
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
}

template <typename Add>
void addTree(const ObjectSpec& o, Primitive p, double g, Rng& rng, Add&& add) {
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
}

template <typename Add>
void addBush(const ObjectSpec& o, Primitive p, double g, double yaw, Rng& rng, Add&& add) {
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
}

// Posts every 2.5 m at most, each standing on the ground where it is.
template <typename Ground, typename Add>
void addFence(const ObjectSpec& o, Primitive p, Ground&& ground_height, Add&& add) {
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
    const double gq = ground_height(q.x(), q.y());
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
}

}  // namespace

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
  allocateRasters();
  rasterGround();
  const std::vector<float> region_sd = paintRegions();
  rasterSurface(region_sd);
  buildMaxLevels();
  far_height_m_ = meanBorderGround();
}

void World::allocateRasters() {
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
}

void World::rasterGround() {
  const double res = config_.grid_resolution_m;
  const Eigen::Vector2d mn = scenario_.bounds_min_map;
  for (int j = 0; j < ny_; ++j) {
    for (int i = 0; i < nx_; ++i) {
      ground_[static_cast<std::size_t>(j) * nx_ + i] = static_cast<float>(closedFormGround(mn.x() + i * res, mn.y() + j * res));
    }
  }
}

std::vector<float> World::paintRegions() {
  const double res = config_.grid_resolution_m;
  const Eigen::Vector2d mn = scenario_.bounds_min_map;
  // Region boundaries are domain-warped by smooth noise so paths and patches
  // have ragged natural edges; the raster is the truth, so the warp is too.
  auto warped = [&](double x, double y) {
    return Eigen::Vector2d(x + 0.8 * (noise_[3].sample(x / 1.7, y / 1.7) - 0.5),
                           y + 0.8 * (noise_[3].sample(x / 1.7 + 40.0, y / 1.7 + 40.0) - 0.5));
  };
  std::vector<float> region_sd(region_.size(), 0.0F);
  for (std::size_t k = 0; k < scenario_.regions.size(); ++k) {
    const Region& reg = scenario_.regions[k];
    // Bounding box of the shape, padded by the warp amplitude.
    Eigen::Vector2d lo, hi;
    const Shape& s = reg.shape;
    shapeBox(s, 0.5 * s.width_m, lo, hi);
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
          region_sd[idx] = static_cast<float>(sd);
        }
      }
    }
  }
  return region_sd;
}

void World::rasterSurface(const std::vector<float>& region_sd) {
  const double res = config_.grid_resolution_m;
  const Eigen::Vector2d mn = scenario_.bounds_min_map;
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
        const double taper = std::clamp(-static_cast<double>(region_sd[idx]) / 0.5, 0.0, 1.0);
        top += scenario_.regions[static_cast<std::size_t>(r)].grass_height_m * clump * std::sqrt(taper);
      }
      surface_[idx] = static_cast<float>(top);
      max_surface_m_ = std::max(max_surface_m_, top);
      min_surface_m_ = std::min(min_surface_m_, top);
    }
  }
}

void World::buildMaxLevels() {
  const double res = config_.grid_resolution_m;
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
}

double World::meanBorderGround() const {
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
  return border / count;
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
    shapeBox(sp.area, sp.area.width_m, lo, hi);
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
  const auto ground_height = [this](double x, double y) { return groundHeight(x, y); };
  for (std::size_t id = 0; id < objects_.size(); ++id) {
    const ObjectSpec& o = objects_[id];
    Rng rng(hashCombine(scenario_.seed, 0x0b1ec700ULL + id));
    const double g = groundHeight(o.position_map.x(), o.position_map.y());
    const double yaw = o.yaw_deg * kDegToRad;
    Primitive p;
    p.object_id = static_cast<int>(id);
    p.variant = o.variant;
    switch (o.type) {
      case ObjectType::Rock: addRock(o, p, g, yaw, rng, add); break;
      case ObjectType::HayBale: addHayBale(o, p, g, yaw, add); break;
      case ObjectType::Tree: addTree(o, p, g, rng, add); break;
      case ObjectType::Bush: addBush(o, p, g, yaw, rng, add); break;
      case ObjectType::Fence: addFence(o, p, ground_height, add); break;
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

}  // namespace farsight::sim
