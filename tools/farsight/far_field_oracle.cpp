#include "tools/farsight/far_field_oracle.hpp"

#include <algorithm>
#include <unordered_map>

#include "common/grid/cost.hpp"
#include "services/sim/core/noise.hpp"
#include "tools/farsight/pixel_truth.hpp"

namespace farsight::cli {

std::vector<convert::GridCell> farFieldOracleCells(const sim::World& world, const sim::CameraModel& head,
                                                   const Eigen::Isometry3d& T_map_base_truth,
                                                   const Eigen::Isometry3d& T_map_base_estimate,
                                                   const FarFieldOracleConfig& config) {
  const int stride = std::max(1, config.stride);
  const Eigen::Isometry3d T_map_camera = T_map_base_truth * head.T_base_camera;
  const Eigen::Isometry3d T_camera_map = T_map_camera.inverse();
  // Truth map -> where the robot believes it is: the hit in base_link, then the estimate.
  const Eigen::Isometry3d T_estimate_truth = T_map_base_estimate * T_map_base_truth.inverse();
  const Eigen::Vector2d camera_xy = T_map_camera.translation().head<2>();
  const double max_range_sq = config.max_range_m * config.max_range_m;
  // A ray that climbs 1 m while reaching max_range_m still ends there; past
  // that its hit is out of range anyway.
  const double max_ray_m = 1.5 * config.max_range_m + 5.0;
  const double focal_baseline = head.fx * head.baseline_m;
  sim::Rng noise(config.noise_seed);
  std::unordered_map<grid::CellIndex, std::uint8_t, grid::CellIndexHash> cost_of;
  for (int v = 0; v < head.height; v += stride) {
    for (int u = 0; u < head.width; u += stride) {
      const auto hit = truthAlongRay(world, T_map_camera.translation(), T_map_camera.linear() * head.pixelRay(u, v), max_ray_m);
      if (!hit || (hit->point_map.head<2>() - camera_xy).squaredNorm() > max_range_sq) continue;
      if (config.surfaces != FarFieldOracleConfig::Surfaces::kAll &&
          (config.surfaces == FarFieldOracleConfig::Surfaces::kObstacles) != (hit->cls == appearance::HeightClass::kObstacle)) {
        continue;
      }
      Eigen::Vector3d seen = hit->point_map;
      if (config.disparity_noise_px > 0.0) {
        const Eigen::Vector3d ray = seen - T_map_camera.translation();
        const double z = (T_camera_map * seen).z();  // depth along the optical axis
        const double disparity = focal_baseline / z + config.disparity_noise_px * noise.normal();
        if (!(z > 0.0) || disparity <= 0.0) continue;
        seen = T_map_camera.translation() + ray * (focal_baseline / disparity / z);
        // A disparity near zero throws the hit arbitrarily far: keep only
        // what lands within range, as the service keeps only its range.
        if ((seen.head<2>() - camera_xy).squaredNorm() > max_range_sq) continue;
      }
      const Eigen::Vector3d placed = T_estimate_truth * seen;
      std::uint8_t& cell = cost_of[grid::cellOf(placed.x(), placed.y(), config.cell_size_m)];
      cell = std::max(cell, hit->cost);
    }
  }
  std::vector<convert::GridCell> cells;
  cells.reserve(cost_of.size());
  for (const auto& [index, cost] : cost_of) {
    cells.push_back({index, cost, 0, cost >= grid::kCostLethal});  // 255 is the only lethal cost, as the service sends it
  }
  std::sort(cells.begin(), cells.end(),
            [](const convert::GridCell& a, const convert::GridCell& b) { return grid::rowMajorLess(a.index, b.index); });
  return cells;
}

}  // namespace farsight::cli
