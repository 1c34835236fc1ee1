#pragma once
// Per-pixel ground truth of a simulated camera: the first surface along each
// pixel's ray, by ray casting into the world. The truth both appearance
// evaluations score pixels against (`farsight eval appearance --sim` offline,
// `farsight sim-test` on the live service's cost images).
//
// A pixel is an obstacle when its ray hits a solid object, or ground whose
// truth cost is not traversable on the appearance scale (a ditch, a steep
// slope); traversable when it hits other ground; unlabelled when it sees the
// sky or a canopy (neither ground nor obstacle at its pixel).

#include <cstdint>
#include <optional>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "services/appearance/core/near_range_labeler.hpp"
#include "services/sim/core/camera.hpp"
#include "services/sim/core/world.hpp"

namespace farsight::cli {

struct PixelTruth {
  cv::Mat cls;      // CV_8U appearance::HeightClass, kNone where unlabelled
  cv::Mat depth_m;  // CV_32F depth along the optical axis of the surface hit, NaN where unlabelled
};

// The first surface along one ray (origin and unit direction in map), as
// pixelTruth labels a pixel by it: nullopt for the sky or a canopy.
struct RayTruth {
  appearance::HeightClass cls = appearance::HeightClass::kTraversable;
  Eigen::Vector3d point_map = Eigen::Vector3d::Zero();
  double range_m = 0.0;  // along the ray
  std::uint8_t cost = 0;  // the world's truth cost there (H scale): lethal on a solid, the ground's otherwise
};
std::optional<RayTruth> truthAlongRay(const sim::World& world, const Eigen::Vector3d& origin_map,
                                      const Eigen::Vector3d& direction_map, double max_range_m = 400.0);

// Every stride-th pixel in u and v is cast (stride 1: every pixel); the
// others stay unlabelled, which is how a scorer subsamples a frame cheaply.
PixelTruth pixelTruth(const sim::World& world, const sim::CameraModel& camera, const Eigen::Isometry3d& T_map_camera,
                      int stride = 1);

}  // namespace farsight::cli
