#include "tools/farsight/pixel_truth.hpp"

#include <algorithm>
#include <limits>

#include "services/appearance/core/appearance_learner.hpp"
#include "services/appearance/core/near_range_labeler.hpp"

namespace farsight::cli {

PixelTruth pixelTruth(const sim::World& world, const sim::CameraModel& camera, const Eigen::Isometry3d& T_map_camera,
                      int stride) {
  stride = std::max(1, stride);
  PixelTruth out{cv::Mat(camera.height, camera.width, CV_8UC1, cv::Scalar(0)),
                 cv::Mat(camera.height, camera.width, CV_32FC1, cv::Scalar(std::numeric_limits<float>::quiet_NaN()))};
  for (int v = 0; v < camera.height; v += stride) {
    for (int u = 0; u < camera.width; u += stride) {
      const Eigen::Vector3d ray = camera.pixelRay(u, v);
      const sim::RayHit hit = world.castRay(T_map_camera.translation(), T_map_camera.linear() * ray, 400.0);
      if (hit.kind == sim::RayHit::Kind::Sky) continue;
      auto cls = appearance::HeightClass::kTraversable;
      if (hit.kind == sim::RayHit::Kind::Object) {
        if (!world.primitives()[static_cast<std::size_t>(hit.primitive)].solid) continue;
        cls = appearance::HeightClass::kObstacle;
      } else if (world.groundTruth(hit.point_map.x(), hit.point_map.y()).cost >= appearance::kTraversableBelow) {
        cls = appearance::HeightClass::kObstacle;
      }
      out.cls.at<std::uint8_t>(v, u) = static_cast<std::uint8_t>(cls);
      out.depth_m.at<float>(v, u) = static_cast<float>(hit.t * ray.z());
    }
  }
  return out;
}

}  // namespace farsight::cli
