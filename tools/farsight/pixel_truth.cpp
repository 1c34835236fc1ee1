#include "tools/farsight/pixel_truth.hpp"

#include <algorithm>
#include <limits>

#include "common/grid/cost.hpp"
#include "services/appearance/core/appearance_learner.hpp"

namespace farsight::cli {

std::optional<RayTruth> truthAlongRay(const sim::World& world, const Eigen::Vector3d& origin_map,
                                      const Eigen::Vector3d& direction_map, double max_range_m) {
  const sim::RayHit hit = world.castRay(origin_map, direction_map, max_range_m);
  if (hit.kind == sim::RayHit::Kind::Sky) return std::nullopt;
  RayTruth out{appearance::HeightClass::kTraversable, hit.point_map, hit.t, grid::kCostLethal};
  if (hit.kind == sim::RayHit::Kind::Object) {
    if (!world.primitives()[static_cast<std::size_t>(hit.primitive)].solid) return std::nullopt;
  } else {
    out.cost = world.groundTruth(hit.point_map.x(), hit.point_map.y()).cost;
  }
  if (out.cost >= appearance::kTraversableBelow) out.cls = appearance::HeightClass::kObstacle;
  return out;
}

PixelTruth pixelTruth(const sim::World& world, const sim::CameraModel& camera, const Eigen::Isometry3d& T_map_camera,
                      int stride) {
  stride = std::max(1, stride);
  PixelTruth out{cv::Mat(camera.height, camera.width, CV_8UC1, cv::Scalar(0)),
                 cv::Mat(camera.height, camera.width, CV_32FC1, cv::Scalar(std::numeric_limits<float>::quiet_NaN()))};
  for (int v = 0; v < camera.height; v += stride) {
    for (int u = 0; u < camera.width; u += stride) {
      const Eigen::Vector3d ray = camera.pixelRay(u, v);
      const auto truth = truthAlongRay(world, T_map_camera.translation(), T_map_camera.linear() * ray);
      if (!truth) continue;
      out.cls.at<std::uint8_t>(v, u) = static_cast<std::uint8_t>(truth->cls);
      out.depth_m.at<float>(v, u) = static_cast<float>(truth->range_m * ray.z());
    }
  }
  return out;
}

}  // namespace farsight::cli
