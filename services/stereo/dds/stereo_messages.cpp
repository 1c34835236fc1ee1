#include "services/stereo/dds/stereo_messages.hpp"

#include <cmath>

#include "common/bus/sequence.hpp"
#include "common/disparity/disparity_points.hpp"

namespace farsight::stereo {

Result<StereoCalibration> calibrationFromCameras(const convert::RectifiedCamera& left,
                                                 const convert::RectifiedCamera& right, double min_depth_m) {
  if (left.width != right.width || left.height != right.height) {
    return makeError("left and right camera_info sizes differ (" + std::to_string(left.width) + "x" +
                     std::to_string(left.height) + " vs " + std::to_string(right.width) + "x" +
                     std::to_string(right.height) + ")");
  }
  StereoCalibration c;
  c.fx_px = left.fx;
  c.fy_px = left.fy;
  c.cx_px = left.cx;
  c.cy_px = left.cy;
  if (!(c.fx_px > 0.0) || !(c.fy_px > 0.0)) return makeError("camera_info P has a non-positive focal length");
  c.baseline_m = -right.tx / right.fx;
  if (!(c.baseline_m > 0.0) || !std::isfinite(c.baseline_m)) {
    return makeError("right camera_info P[3] gives baseline " + std::to_string(c.baseline_m) +
                     " m: expected Tx = -fx * baseline < 0");
  }
  c.doffs_px = right.cx - left.cx;
  c.min_disparity_px = 0;
  c.max_disparity_px = static_cast<int>(std::ceil(disparity::disparityAtDepth(c.fx_px, c.baseline_m, min_depth_m, c.doffs_px)));
  if (Status s = c.validate(); !s) return s.error();
  return c;
}

msg::DisparityImage toMsg(const cv::Mat& disparity_px, const StereoCalibration& calibration,
                          const msg::Header& header) {
  static const std::string kEncoding = "32FC1";
  msg::DisparityImage m{};
  m.header = header;
  m.image.header = header;
  m.image.height = static_cast<std::uint32_t>(disparity_px.rows);
  m.image.width = static_cast<std::uint32_t>(disparity_px.cols);
  m.image.encoding = bus::borrow(kEncoding);
  m.image.step = static_cast<std::uint32_t>(disparity_px.step[0]);
  bus::borrow(m.image.data, disparity_px.data, disparity_px.total() * disparity_px.elemSize());
  m.f = static_cast<float>(calibration.fx_px);
  m.t = static_cast<float>(calibration.baseline_m);
  m.valid_window.width = m.image.width;
  m.valid_window.height = m.image.height;
  m.min_disparity = static_cast<float>(calibration.min_disparity_px);
  m.max_disparity = static_cast<float>(calibration.max_disparity_px);
  m.delta_d = 1.0F / 16.0F;  // SGBM's sub-pixel step
  return m;
}

void toCloud(const ColoredPointCloud& cloud, const std::string& frame_id, msg::Time stamp, convert::OutgoingCloud& out) {
  static_assert(sizeof(Rgb8) == 3, "Rgb8 must be three packed bytes");
  out.assign(cloud.size(), cloud.points_base.data(), reinterpret_cast<const std::uint8_t*>(cloud.colours.data()),
             frame_id, stamp);
}

msg::GroundPlane toMsg(const GroundPlaneResult& result, GroundPlaneMethod method, const msg::Header& header) {
  msg::GroundPlane m{};
  m.header = header;
  const std::optional<Plane> current = currentPlane(result);
  const Plane plane = current.value_or(Plane{});
  m.normal[0] = plane.normal_base.x();
  m.normal[1] = plane.normal_base.y();
  m.normal[2] = plane.normal_base.z();
  m.offset_m = plane.offset_m;
  m.method = method == GroundPlaneMethod::kHough ? farsight_msg_GroundPlane_Constants_METHOD_HOUGH_LSQ
                                                 : farsight_msg_GroundPlane_Constants_METHOD_RANSAC_WEDGE;
  // Valid when this frame fitted one, or an earlier good plane is carried (its age says how old).
  m.valid = current.has_value();
  m.inlier_ratio = static_cast<float>(result.inlier_ratio);
  m.inlier_count = static_cast<std::uint32_t>(result.inlier_count);
  m.age_s = result.valid ? 0.0 : result.last_good_age_s;
  return m;
}

}  // namespace farsight::stereo
