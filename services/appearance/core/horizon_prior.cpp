#include "services/appearance/core/horizon_prior.hpp"

#include <cmath>
#include <numbers>

namespace farsight::appearance {

Status HorizonPriorConfig::validate() const {
  if (!(min_elevation_deg >= 0.0 && min_elevation_deg < 90.0)) return makeError("min_elevation_deg: must be in [0, 90)");
  return okStatus();
}

void HorizonPriorConfig::read(const config::ConfigReader& section) {
  section.read("enabled", enabled);
  section.readInRange("min_elevation_deg", min_elevation_deg, 0.0, 89.0);
}

int markAboveHorizon(const AppearanceFrame& frame, cv::Mat& cost, const HorizonPriorConfig& config) {
  if (!config.enabled || !frame.ground.valid || cost.type() != CV_8UC1 || cost.size() != frame.image_bgr.size()) return 0;
  if (!(frame.camera.fx > 0.0 && frame.camera.fy > 0.0)) return 0;
  const double sin_min = std::sin(config.min_elevation_deg * std::numbers::pi / 180.0);
  int marked = 0;
  for (int r = 0; r < cost.rows; ++r) {
    auto* k = cost.ptr<std::uint8_t>(r);
    for (int c = 0; c < cost.cols; ++c) {
      const double rises = frame.ground.sinElevation(frame.camera.ray(c, r));
      if (!(rises > 0.0) || rises < sin_min) continue;
      k[c] = kAboveHorizonCost;
      ++marked;
    }
  }
  return marked;
}

cv::Mat withHorizonPrior(const AppearanceFrame& frame, const cv::Mat& cost, const HorizonPriorConfig& config) {
  if (!config.enabled || cost.type() != CV_8UC1 || cv::countNonZero(cost) == 0) return cost;
  cv::Mat out = cost.clone();
  markAboveHorizon(frame, out, config);
  return out;
}

}  // namespace farsight::appearance
