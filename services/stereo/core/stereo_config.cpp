#include "services/stereo/core/stereo_config.hpp"

#include <yaml-cpp/yaml.h>

#include "services/stereo/core/yaml_read.hpp"

namespace farsight::stereo {

using detail::checkKeys;
using detail::readEnum;
using detail::readScalar;

Status StereoCoreConfig::validate() const {
  if (auto st = disparity.validate(); !st) return makeError("disparity." + st.error().message);
  if (auto st = point_cloud.validate(); !st) return st;  // already says "point_cloud."
  if (auto st = ground_plane.validate(); !st) return st;  // "ground_plane."
  return okStatus();
}

Result<PointCloudConfig> pointCloudConfigFromYaml(const YAML::Node& node, PointCloudConfig c) {
  if (!node || node.IsNull()) return c;
  const std::string p = "point_cloud.";
  FARSIGHT_TRY(checkKeys(node, p, {"max_range_m", "min_disparity_px", "build_full", "stride_px"}));
  FARSIGHT_TRY(readScalar(node, "max_range_m", p, c.max_range_m));
  FARSIGHT_TRY(readScalar(node, "min_disparity_px", p, c.min_disparity_px));
  FARSIGHT_TRY(readScalar(node, "build_full", p, c.build_full));
  FARSIGHT_TRY(readScalar(node, "stride_px", p, c.stride_px));
  FARSIGHT_TRY(c.validate());
  return c;
}

Result<GroundPlaneConfig> groundPlaneConfigFromYaml(const YAML::Node& node, GroundPlaneConfig c) {
  if (!node || node.IsNull()) return c;
  const std::string p = "ground_plane.";
  FARSIGHT_TRY(checkKeys(node, p,
                         {"method", "max_range_m", "max_points", "min_inliers", "min_inlier_ratio", "max_tilt_deg",
                          "inlier_threshold_m", "wedge", "hough"}));
  FARSIGHT_TRY(readEnum(node, "method", p,
                        std::map<std::string, GroundPlaneMethod>{{"ransac_wedge", GroundPlaneMethod::kRansacWedge},
                                                                 {"hough", GroundPlaneMethod::kHough}},
                        c.method));
  FARSIGHT_TRY(readScalar(node, "max_range_m", p, c.max_range_m));
  FARSIGHT_TRY(readScalar(node, "max_points", p, c.max_points));
  FARSIGHT_TRY(readScalar(node, "min_inliers", p, c.min_inliers));
  FARSIGHT_TRY(readScalar(node, "min_inlier_ratio", p, c.min_inlier_ratio));
  FARSIGHT_TRY(readScalar(node, "max_tilt_deg", p, c.max_tilt_deg));
  FARSIGHT_TRY(readScalar(node, "inlier_threshold_m", p, c.inlier_threshold_m));
  if (const YAML::Node w = node["wedge"]) {
    const std::string pw = p + "wedge.";
    FARSIGHT_TRY(checkKeys(w, pw, {"control_point", "half_angle_deg", "iterations", "seed"}));
    if (const YAML::Node cp = w["control_point"]) {
      if (!cp.IsSequence() || cp.size() != 3) return makeError(pw + "control_point: must be [x, y, z] in metres");
      try {
        c.wedge.control_point_base = Eigen::Vector3f(cp[0].as<float>(), cp[1].as<float>(), cp[2].as<float>());
      } catch (const YAML::Exception&) {
        return makeError(pw + "control_point: must be three numbers");
      }
    }
    FARSIGHT_TRY(readScalar(w, "half_angle_deg", pw, c.wedge.half_angle_deg));
    FARSIGHT_TRY(readScalar(w, "iterations", pw, c.wedge.iterations));
    FARSIGHT_TRY(readScalar(w, "max_score_points", pw, c.wedge.max_score_points));
    FARSIGHT_TRY(readScalar(w, "seed", pw, c.wedge.seed));
  }
  if (const YAML::Node h = node["hough"]) {
    const std::string ph = p + "hough.";
    FARSIGHT_TRY(checkKeys(h, ph,
                           {"max_angle_deg", "angle_step_deg", "min_height_m", "max_height_m", "height_step_m",
                            "refine_iterations", "max_vote_points"}));
    FARSIGHT_TRY(readScalar(h, "max_angle_deg", ph, c.hough.max_angle_deg));
    FARSIGHT_TRY(readScalar(h, "angle_step_deg", ph, c.hough.angle_step_deg));
    FARSIGHT_TRY(readScalar(h, "min_height_m", ph, c.hough.min_height_m));
    FARSIGHT_TRY(readScalar(h, "max_height_m", ph, c.hough.max_height_m));
    FARSIGHT_TRY(readScalar(h, "height_step_m", ph, c.hough.height_step_m));
    FARSIGHT_TRY(readScalar(h, "refine_iterations", ph, c.hough.refine_iterations));
    FARSIGHT_TRY(readScalar(h, "max_vote_points", ph, c.hough.max_vote_points));
  }
  FARSIGHT_TRY(c.validate());
  return c;
}

Result<StereoCoreConfig> stereoCoreConfigFromYaml(const YAML::Node& node) {
  StereoCoreConfig c;
  if (!node || node.IsNull()) return c;
  FARSIGHT_TRY(checkKeys(node, "", {"disparity", "point_cloud", "point_cloud_measured_only", "ground_plane"}));
  auto disparity = detail::withPrefix(pipelineConfigFromYaml(node["disparity"]), "disparity.");
  if (!disparity) return disparity.error();
  c.disparity = *disparity;
  auto cloud = pointCloudConfigFromYaml(node["point_cloud"]);
  if (!cloud) return cloud.error();
  c.point_cloud = *cloud;
  FARSIGHT_TRY(readScalar(node, "point_cloud_measured_only", "", c.point_cloud_measured_only));
  auto plane = groundPlaneConfigFromYaml(node["ground_plane"]);
  if (!plane) return plane.error();
  c.ground_plane = *plane;
  return c;
}

Result<StereoCoreConfig> loadStereoCoreConfigFile(const std::string& path) {
  YAML::Node node;
  try {
    node = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    return makeError("stereo config '" + path + "': " + e.what());
  }
  return detail::withPrefix(stereoCoreConfigFromYaml(node), "stereo config '" + path + "': ");
}

}  // namespace farsight::stereo
