// World's value types (semantic classes, slip curves, config) and the
// primitives' bounds and solid tests; building, queries and ray casting
// (Primitive::intersect included) live in world_build.cpp,
// world_queries.cpp and world_ray_cast.cpp.
#include "services/sim/core/world.hpp"

#include <algorithm>
#include <cmath>

namespace farsight::sim {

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

}  // namespace farsight::sim
