#pragma once
// The stereo core's whole configuration as one YAML document, the shape the
// service's config file takes (DESIGN.md: one YAML per service, defaults in
// the code, errors naming the key):
//
//   disparity:    {preset: default, sgbm: {...}, hole_fill: {...}, median: {...}}
//   point_cloud:  {max_range_m: 12, min_disparity_px: 0.5, build_full: true, stride_px: 1}
//   point_cloud_measured_only: false
//   ground_plane: {method: ransac_wedge | hough, max_range_m: 12, ...,
//                  wedge: {control_point: [x, y, z], half_angle_deg: 15, ...},
//                  hough: {max_angle_deg: 15, angle_step_deg: 1, ...}}
//
// Every section and key is optional. Stateless; thread safe.

#include <string>

#include "common/core/result.hpp"
#include "services/stereo/core/ground_plane.hpp"
#include "services/stereo/core/point_cloud.hpp"
#include "services/stereo/core/stereo_pipeline.hpp"

namespace YAML {
class Node;
}

namespace farsight::stereo {

struct StereoCoreConfig {
  StereoPipelineConfig disparity;
  PointCloudConfig point_cloud;
  // Build clouds only from matched pixels (DisparityImage::measured_mask),
  // leaving hole-filled disparities out of the 3-D data.
  bool point_cloud_measured_only = false;
  GroundPlaneConfig ground_plane;

  Status validate() const;
};

// Errors carry the section: "point_cloud.max_range_m: must be > 0".
Result<PointCloudConfig> pointCloudConfigFromYaml(const YAML::Node& node, PointCloudConfig base = {});
Result<GroundPlaneConfig> groundPlaneConfigFromYaml(const YAML::Node& node, GroundPlaneConfig base = {});
Result<StereoCoreConfig> stereoCoreConfigFromYaml(const YAML::Node& node);
Result<StereoCoreConfig> loadStereoCoreConfigFile(const std::string& path);

}  // namespace farsight::stereo
