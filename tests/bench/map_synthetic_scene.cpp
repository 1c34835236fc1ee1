#include "tests/bench/map_synthetic_scene.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include <Eigen/Geometry>

namespace farsight::map::bench {
namespace {

struct Box {
  Eigen::Vector3d lo, hi;
};

// Nearest t > 0 where origin + t * dir enters the box, or +inf.
double hitBox(const Box& b, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) {
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    if (std::abs(dir[i]) < 1e-12) {
      if (origin[i] < b.lo[i] || origin[i] > b.hi[i]) return std::numeric_limits<double>::infinity();
      continue;
    }
    double a = (b.lo[i] - origin[i]) / dir[i];
    double c = (b.hi[i] - origin[i]) / dir[i];
    if (a > c) std::swap(a, c);
    t0 = std::max(t0, a);
    t1 = std::min(t1, c);
    if (t0 > t1) return std::numeric_limits<double>::infinity();
  }
  return t0 > 0.0 ? t0 : std::numeric_limits<double>::infinity();
}

}  // namespace

Scene makeGroundPlaneScene(const SceneConfig& config) {
  const std::array<Box, 4> boxes{{
      {{3.0, -0.8, 0.0}, {3.5, -0.2, 0.6}},    // rock
      {{5.0, 0.5, 0.0}, {6.2, 1.7, 1.2}},      // hay bale
      {{8.0, -2.5, 0.0}, {8.4, -2.1, 2.5}},    // tree trunk
      {{11.0, -1.0, 0.0}, {12.5, 2.0, 0.8}},   // far bale row
  }};
  Scene scene;
  const Eigen::Vector3d origin(0.0, 0.0, config.height_m);
  scene.sensor_origin_map = origin.cast<float>();
  const double fx = 0.5 * config.width_px / std::tan(0.5 * config.hfov_deg * std::numbers::pi / 180.0);
  const double cx = 0.5 * (config.width_px - 1), cy = 0.5 * (config.height_px - 1);
  // Optical (x right, y down, z forward) -> body (x forward, y left, z up),
  // then pitched down about body y (REP-103: positive pitch points x down).
  Eigen::Matrix3d R_body_optical;
  R_body_optical << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(config.pitch_down_deg * std::numbers::pi / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix() *
      R_body_optical;
  std::mt19937 rng(config.seed);
  std::normal_distribution<double> unit_noise(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  scene.points_map.reserve(static_cast<std::size_t>(config.width_px) * static_cast<std::size_t>(config.height_px));
  for (int v = 0; v < config.height_px; ++v) {
    for (int u = 0; u < config.width_px; ++u) {
      const Eigen::Vector3d dir = (R * Eigen::Vector3d((u - cx) / fx, (v - cy) / fx, 1.0)).normalized();
      double t = dir.z() < 0.0 ? -origin.z() / dir.z() : std::numeric_limits<double>::infinity();
      for (const Box& b : boxes) t = std::min(t, hitBox(b, origin, dir));
      // Draw both numbers for every pixel so the cloud does not depend on
      // which pixels hit.
      const double noise = unit_noise(rng);
      const bool dropped = uniform(rng) < config.dropout;
      if (!(t <= config.max_hit_range_m) || dropped) continue;
      const double r = t + config.noise_per_range2 * t * t * noise;
      scene.points_map.push_back((origin + r * dir).cast<float>());
    }
  }
  return scene;
}

}  // namespace farsight::map::bench
