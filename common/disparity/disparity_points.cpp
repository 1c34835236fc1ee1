#include "common/disparity/disparity_points.hpp"

#include <limits>

namespace farsight::disparity {

Status DisparityCamera::validate() const {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(fx_px)) return makeError("disparity camera: fx_px must be finite and > 0");
  if (!positive(fy_px)) return makeError("disparity camera: fy_px must be finite and > 0");
  if (!std::isfinite(cx_px) || !std::isfinite(cy_px)) return makeError("disparity camera: cx_px, cy_px must be finite");
  if (!positive(baseline_m)) return makeError("disparity camera: baseline_m must be finite and > 0");
  if (!std::isfinite(doffs_px)) return makeError("disparity camera: doffs_px must be finite");
  if (!std::isfinite(min_disparity_px) || min_disparity_px < 0.0) {
    return makeError("disparity camera: min_disparity_px must be finite and >= 0");
  }
  if (!std::isfinite(depth_focal_px) || depth_focal_px < 0.0) {
    return makeError("disparity camera: depth_focal_px must be finite and >= 0");
  }
  return okStatus();
}

Result<cv::Mat> disparityToOpticalPoints(const cv::Mat& disparity_px, const DisparityCamera& camera) {
  if (Status s = camera.validate(); !s) return s.error();
  if (disparity_px.empty()) return makeError("disparity: empty image");
  if (disparity_px.type() != CV_32FC1) {
    return makeError("disparity: expected CV_32FC1, got " + cv::typeToString(disparity_px.type()));
  }
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  const double fb = (camera.depth_focal_px > 0.0 ? camera.depth_focal_px : camera.fx_px) * camera.baseline_m;
  cv::Mat points(disparity_px.size(), CV_32FC3);
  for (int v = 0; v < disparity_px.rows; ++v) {
    const auto* d_row = disparity_px.ptr<float>(v);
    auto* p_row = points.ptr<cv::Vec3f>(v);
    for (int u = 0; u < disparity_px.cols; ++u) {
      double z = 0.0;
      if (!depthFromDisparity<double>(d_row[u], camera.doffs_px, camera.min_disparity_px, fb, z)) {
        p_row[u] = cv::Vec3f(kNaN, kNaN, kNaN);
        continue;
      }
      p_row[u] = cv::Vec3f(static_cast<float>((u - camera.cx_px) * z / camera.fx_px),
                           static_cast<float>((v - camera.cy_px) * z / camera.fy_px), static_cast<float>(z));
    }
  }
  return points;
}

}  // namespace farsight::disparity
