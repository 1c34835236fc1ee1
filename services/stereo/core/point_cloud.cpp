#include "services/stereo/core/point_cloud.hpp"

#include <cmath>

namespace farsight::stereo {

void ColoredPointCloud::clear() {
  points_base.clear();
  colours.clear();
  pixel_index.clear();
}

void ColoredPointCloud::reserve(std::size_t n) {
  points_base.reserve(n);
  colours.reserve(n);
  pixel_index.reserve(n);
}

Status PointCloudConfig::validate() const {
  if (!(max_range_m > 0.0)) return makeError("point_cloud.max_range_m: must be > 0");
  if (!std::isfinite(min_disparity_px) || min_disparity_px < 0.0) {
    return makeError("point_cloud.min_disparity_px: must be finite and >= 0");
  }
  if (stride_px < 1) return makeError("point_cloud.stride_px: must be >= 1");
  return okStatus();
}

Eigen::Isometry3f headPoseFromRpy(const Eigen::Vector3f& position_base_m, float roll_rad, float pitch_rad,
                                  float yaw_rad) {
  // Optical (x right, y down, z forward) -> body (x forward, y left, z up).
  Eigen::Matrix3f R_body_optical;
  R_body_optical << 0, 0, 1,  //
      -1, 0, 0,               //
      0, -1, 0;
  const Eigen::Matrix3f R_base_body = (Eigen::AngleAxisf(yaw_rad, Eigen::Vector3f::UnitZ()) *
                                       Eigen::AngleAxisf(pitch_rad, Eigen::Vector3f::UnitY()) *
                                       Eigen::AngleAxisf(roll_rad, Eigen::Vector3f::UnitX()))
                                          .toRotationMatrix();
  Eigen::Isometry3f T = Eigen::Isometry3f::Identity();
  T.linear() = R_base_body * R_body_optical;
  T.translation() = position_base_m;
  return T;
}

Result<StereoPointClouds> disparityToPointClouds(const cv::Mat& disparity_px, const cv::Mat& colour_image,
                                                 const StereoCalibration& calibration,
                                                 const Eigen::Isometry3f& T_base_camera,
                                                 const PointCloudConfig& config) {
  if (auto st = config.validate(); !st) return st.error();
  if (auto st = calibration.validate(); !st) return st.error();
  if (disparity_px.empty()) return makeError("point cloud: empty disparity image");
  if (disparity_px.type() != CV_32FC1) return makeError("point cloud: disparity must be CV_32FC1");
  if (colour_image.size() != disparity_px.size()) return makeError("point cloud: colour image size differs from disparity");
  const int type = colour_image.type();
  if (type != CV_8UC1 && type != CV_8UC3 && type != CV_8UC4) {
    return makeError("point cloud: unsupported colour type " + cv::typeToString(type));
  }
  if (!T_base_camera.matrix().allFinite()) return makeError("point cloud: T_base_camera is not finite");

  const int channels = colour_image.channels();
  const auto fx = static_cast<float>(calibration.fx_px);
  const auto fy = static_cast<float>(calibration.fy_px);
  const auto cx = static_cast<float>(calibration.cx_px);
  const auto cy = static_cast<float>(calibration.cy_px);
  const auto doffs = static_cast<float>(calibration.doffs_px);
  const auto fx_baseline = static_cast<float>(calibration.fx_px * calibration.baseline_m);
  const auto min_disp = static_cast<float>(config.min_disparity_px);
  const auto max_range_sq = static_cast<float>(config.max_range_m * config.max_range_m);
  const Eigen::Matrix3f R = T_base_camera.linear();
  const Eigen::Vector3f t = T_base_camera.translation();
  // Folding 1/fx and 1/fy into the rotation columns saves two multiplies per point.
  const Eigen::Vector3f col_x = R.col(0) / fx;
  const Eigen::Vector3f col_y = R.col(1) / fy;
  const Eigen::Vector3f col_z = R.col(2);

  StereoPointClouds out;
  const auto approx = static_cast<std::size_t>(disparity_px.total()) /
                      static_cast<std::size_t>(config.stride_px * config.stride_px);
  if (config.build_full) out.full_base.reserve(approx);
  out.in_range_base.reserve(approx);
  for (int v = 0; v < disparity_px.rows; v += config.stride_px) {
    const auto* drow = disparity_px.ptr<float>(v);
    const auto* crow = colour_image.ptr<std::uint8_t>(v);
    const float vy = static_cast<float>(v) - cy;
    for (int u = 0; u < disparity_px.cols; u += config.stride_px) {
      const float d = drow[u] + doffs;
      if (!(d > min_disp) || !std::isfinite(d)) continue;  // NaN, inf and too small all skip
      const float z = fx_baseline / d;
      const float ux = static_cast<float>(u) - cx;
      // p_base = R * (ux * z / fx, vy * z / fy, z) + t
      const Eigen::Vector3f p = z * (ux * col_x + vy * col_y + col_z) + t;
      const std::uint8_t* c = crow + static_cast<std::ptrdiff_t>(u) * channels;
      const Rgb8 rgb = channels == 1 ? Rgb8{c[0], c[0], c[0]} : Rgb8{c[2], c[1], c[0]};  // OpenCV stores BGR
      const auto index = static_cast<std::uint32_t>(v * disparity_px.cols + u);
      if (config.build_full) {
        out.full_base.points_base.push_back(p);
        out.full_base.colours.push_back(rgb);
        out.full_base.pixel_index.push_back(index);
      }
      if (p.squaredNorm() <= max_range_sq) {
        out.in_range_base.points_base.push_back(p);
        out.in_range_base.colours.push_back(rgb);
        out.in_range_base.pixel_index.push_back(index);
      }
    }
  }
  return out;
}

}  // namespace farsight::stereo
