// World queries on the built rasters and primitives: heights, gradients,
// regions, ground truth and the solid-point and footprint look-ups.
#include "services/sim/core/world.hpp"

#include <algorithm>
#include <cmath>

namespace farsight::sim {

namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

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
