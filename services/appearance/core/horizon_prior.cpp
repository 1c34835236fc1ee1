#include "services/appearance/core/horizon_prior.hpp"

namespace farsight::appearance {

int markAboveHorizon(const AppearanceFrame& frame, cv::Mat& cost) {
  if (!frame.ground.valid || cost.type() != CV_8UC1 || cost.size() != frame.image_bgr.size()) return 0;
  if (!(frame.camera.fx > 0.0 && frame.camera.fy > 0.0)) return 0;
  const Eigen::Vector3d& n = frame.ground.normal;
  // The ray (x, y, 1) rises when n . ray > 0; along a row, n . ray is linear in x.
  int marked = 0;
  for (int r = 0; r < cost.rows; ++r) {
    const double row_term = n.y() * (r - frame.camera.cy) / frame.camera.fy + n.z();
    auto* k = cost.ptr<std::uint8_t>(r);
    for (int c = 0; c < cost.cols; ++c) {
      if (n.x() * (c - frame.camera.cx) / frame.camera.fx + row_term <= 0.0) continue;
      k[c] = kAboveHorizonCost;
      ++marked;
    }
  }
  return marked;
}

cv::Mat withHorizonPrior(const AppearanceFrame& frame, const cv::Mat& cost) {
  if (cost.type() != CV_8UC1 || cv::countNonZero(cost) == 0) return cost;
  cv::Mat out = cost.clone();
  markAboveHorizon(frame, out);
  return out;
}

}  // namespace farsight::appearance
