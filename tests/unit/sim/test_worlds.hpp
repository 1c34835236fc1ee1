#pragma once
// Small closed-form scenarios shared by the simulator tests.
#include "services/sim/core/scenario.hpp"

namespace farsight::sim::test {

// Flat (or uniformly tilted) ground of one terrain type, no objects.
inline Scenario flatWorld(TerrainType terrain = TerrainType::Soil, double slope_deg = 0.0,
                          double slope_direction_deg = 0.0) {
  Scenario s;
  s.name = "flat";
  s.seed = 7;
  s.bounds_min_map = {-30.0, -30.0};
  s.bounds_max_map = {60.0, 30.0};
  s.base_terrain = terrain;
  s.roughness_m = 0.0;
  if (slope_deg != 0.0) {
    TerrainFeature f;
    f.kind = TerrainFeature::Kind::Plane;
    f.slope_deg = slope_deg;
    f.direction_deg = slope_direction_deg;
    s.features.push_back(f);
  }
  s.start_map = {0.0, 0.0};
  s.goal_map = {20.0, 0.0};
  return s;
}

}  // namespace farsight::sim::test
