#include "services/geometry/core/confidence.hpp"

#include <cmath>
#include <numbers>

namespace farsight::geometry {

double stereoConfidence(double lateral_m, double forward_m, double range_m, const ConfidenceConfig& config) {
  if (!std::isfinite(lateral_m) || !std::isfinite(forward_m) || !std::isfinite(range_m)) return 0.0;
  const double half_fov_rad = 0.5 * config.fov_deg * std::numbers::pi / 180.0;
  const double width_m = 2.0 * (forward_m - config.fov_start_m) * std::tan(half_fov_rad);  // H eq. 8
  if (!(width_m > 0.0)) return 0.0;
  const double g = std::exp(-(lateral_m * lateral_m) / (width_m * width_m));  // H eq. 7
  const double u_root = 1.0 + std::fabs(range_m - config.peak_range_m);    // H eq. 6
  return g / (u_root * u_root);                                             // H eq. 5
}

double cellConfidence(const Eigen::Vector2d& cell_center_odom, const Eigen::Isometry3f& T_odom_camera,
                      const ConfidenceConfig& config) {
  const Eigen::Vector3d origin = T_odom_camera.translation().cast<double>();
  const Eigen::Vector2d offset = cell_center_odom - origin.head<2>();
  const double range_m = offset.norm();
  const Eigen::Vector3d axis = T_odom_camera.linear().col(2).cast<double>();
  const Eigen::Vector2d axis_xy = axis.head<2>();
  if (axis_xy.norm() < 1e-6) return stereoConfidence(0.0, range_m, range_m, config);
  const Eigen::Vector2d forward_dir = axis_xy.normalized();
  const double forward_m = offset.dot(forward_dir);
  const double lateral_m = forward_dir.x() * offset.y() - forward_dir.y() * offset.x();
  return stereoConfidence(lateral_m, forward_m, range_m, config);
}

}  // namespace farsight::geometry
