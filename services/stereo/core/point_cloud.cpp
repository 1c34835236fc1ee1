#include "services/stereo/core/point_cloud.hpp"

#include <cmath>

#include "common/disparity/disparity_points.hpp"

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
                                                 const PointCloudConfig& config, const cv::Mat& use_mask) {
  StereoPointClouds out;
  if (auto st = disparityToPointClouds(disparity_px, colour_image, calibration, T_base_camera, config, out, use_mask);
      !st) {
    return st.error();
  }
  return out;
}

Status disparityToPointClouds(const cv::Mat& disparity_px, const cv::Mat& colour_image,
                              const StereoCalibration& calibration, const Eigen::Isometry3f& T_base_camera,
                              const PointCloudConfig& config, StereoPointClouds& out, const cv::Mat& use_mask) {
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
  if (!use_mask.empty() && (use_mask.type() != CV_8UC1 || use_mask.size() != disparity_px.size())) {
    return makeError("point cloud: use_mask must be CV_8UC1 of the disparity's size");
  }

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

  // Sized for the worst case and trimmed at the end: indexed writes instead
  // of push_back keep the loop free of capacity checks, and a reused `out`
  // keeps its capacity (fresh multi-MB buffers cost more in page faults than
  // the projection itself).
  const auto max_points = static_cast<std::size_t>(((disparity_px.rows + config.stride_px - 1) / config.stride_px) *
                                                   ((disparity_px.cols + config.stride_px - 1) / config.stride_px));
  auto sizeFor = [max_points](ColoredPointCloud& cloud) {
    cloud.points_base.resize(max_points);
    cloud.colours.resize(max_points);
    cloud.pixel_index.resize(max_points);
  };
  if (config.build_full) {
    sizeFor(out.full_base);
  } else {
    out.full_base.clear();
  }
  sizeFor(out.in_range_base);
  Eigen::Vector3f* full_p = out.full_base.points_base.data();
  Rgb8* full_c = out.full_base.colours.data();
  std::uint32_t* full_i = out.full_base.pixel_index.data();
  Eigen::Vector3f* near_p = out.in_range_base.points_base.data();
  Rgb8* near_c = out.in_range_base.colours.data();
  std::uint32_t* near_i = out.in_range_base.pixel_index.data();
  std::size_t n_full = 0;
  std::size_t n_near = 0;
  const bool build_full = config.build_full;
  for (int v = 0; v < disparity_px.rows; v += config.stride_px) {
    const auto* drow = disparity_px.ptr<float>(v);
    const auto* crow = colour_image.ptr<std::uint8_t>(v);
    const std::uint8_t* mrow = use_mask.empty() ? nullptr : use_mask.ptr<std::uint8_t>(v);
    const float vy = static_cast<float>(v) - cy;
    const Eigen::Vector3f row_dir = vy * col_y + col_z;
    for (int u = 0; u < disparity_px.cols; u += config.stride_px) {
      float z = 0.0F;
      if (!disparity::depthFromDisparity(drow[u], doffs, min_disp, fx_baseline, z)) continue;
      if (mrow != nullptr && mrow[u] == 0) continue;
      // p_base = R * (ux * z / fx, vy * z / fy, z) + t
      const Eigen::Vector3f p = z * ((static_cast<float>(u) - cx) * col_x + row_dir) + t;
      const std::uint8_t* c = crow + static_cast<std::ptrdiff_t>(u) * channels;
      const Rgb8 rgb = channels == 1 ? Rgb8{c[0], c[0], c[0]} : Rgb8{c[2], c[1], c[0]};  // OpenCV stores BGR
      const auto index = static_cast<std::uint32_t>(v * disparity_px.cols + u);
      if (build_full) {
        full_p[n_full] = p;
        full_c[n_full] = rgb;
        full_i[n_full] = index;
        ++n_full;
      }
      if (p.squaredNorm() <= max_range_sq) {
        near_p[n_near] = p;
        near_c[n_near] = rgb;
        near_i[n_near] = index;
        ++n_near;
      }
    }
  }
  auto trim = [](ColoredPointCloud& cloud, std::size_t n) {
    cloud.points_base.resize(n);
    cloud.colours.resize(n);
    cloud.pixel_index.resize(n);
  };
  trim(out.full_base, n_full);
  trim(out.in_range_base, n_near);
  return okStatus();
}

}  // namespace farsight::stereo
