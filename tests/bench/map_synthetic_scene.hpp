#pragma once
// A stereo-like cloud with closed-form geometry for the map benchmark: a
// pinhole camera at 1 m above a flat ground plane, pitched down, looking at
// a few box obstacles; one point per pixel where the ray hits something,
// with range noise growing as range^2 (stereo's depth error) and random
// dropouts, all from a seeded generator.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace farsight::map::bench {

struct SceneConfig {
  int width_px = 320;
  int height_px = 240;
  double hfov_deg = 60.0;       // one LAGR head
  double height_m = 1.0;        // camera above the ground
  double pitch_down_deg = 25.0;
  double max_hit_range_m = 60.0;  // rays reaching no surface within this give no point
  double noise_per_range2 = 0.002;  // depth sigma [m] = this * range^2
  double dropout = 0.02;            // fraction of pixels without a match
  std::uint32_t seed = 7;
};

struct Scene {
  std::vector<Eigen::Vector3f> points_map;
  Eigen::Vector3f sensor_origin_map = Eigen::Vector3f::Zero();
};

// Camera at (x, y) = (0, 0) looking along +x.
Scene makeGroundPlaneScene(const SceneConfig& config = {});

}  // namespace farsight::map::bench
