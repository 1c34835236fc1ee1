#include "services/appearance/core/label_certainty.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace farsight::appearance {

Status LabelCertaintyConfig::validate() const {
  if (!(disparity_sigma_px >= 0.0 && std::isfinite(disparity_sigma_px))) return makeError("disparity_sigma_px: must be >= 0");
  if (!(obstacle_height_m > 0.0 && std::isfinite(obstacle_height_m))) return makeError("obstacle_height_m: must be > 0");
  return okStatus();
}

void LabelCertaintyConfig::read(const config::ConfigReader& section) {
  section.readInRange("disparity_sigma_px", disparity_sigma_px, 0.0, 100.0);
  section.readInRange("obstacle_height_m", obstacle_height_m, 0.01, 10.0);
}

int dropUncertainObstacleLabels(AppearanceFrame& frame, const LabelCertaintyConfig& config) {
  const double fb = frame.camera.fx * frame.stereo_baseline_m;
  if (!(config.disparity_sigma_px > 0.0) || !(fb > 0.0) || !frame.ground.valid) return 0;
  if (frame.label_cost.empty() || frame.label_cost.type() != CV_8UC1 || frame.points_camera.type() != CV_32FC3 ||
      frame.label_cost.size() != frame.points_camera.size()) {
    return 0;
  }
  // The height of the point p moved along its ray to depth z' is n.(p z'/z) + offset.
  const auto heightAtDepth = [&](const Eigen::Vector3d& p, double z_new) {
    return frame.ground.heightOf(p * (z_new / p.z()));
  };
  int dropped = 0;
  for (int r = 0; r < frame.label_cost.rows; ++r) {
    auto* label = frame.label_cost.ptr<std::uint8_t>(r);
    const auto* pt = frame.points_camera.ptr<cv::Vec3f>(r);
    for (int c = 0; c < frame.label_cost.cols; ++c) {
      if (label[c] < kTraversableBelow) continue;
      const Eigen::Vector3d p(pt[c][0], pt[c][1], pt[c][2]);
      bool certain = p.allFinite() && p.z() > 0.0;
      // Only a point that looks elevated can be elevated by its range error;
      // a cell's label on a pixel whose own point is low (the ground at an
      // obstacle's foot) came from other points.
      if (certain && frame.ground.heightOf(p) > config.obstacle_height_m) {
        const double d = fb / p.z();
        const double d_far = d - config.disparity_sigma_px;
        // A disparity interval that reaches 0 puts the far end at infinity:
        // a falling ray ends below any ground there, a rising one above it.
        const double h_far = d_far > 0.0 ? heightAtDepth(p, fb / d_far)
                                         : (frame.ground.normal.dot(p) > 0.0 ? std::numeric_limits<double>::infinity()
                                                                             : -std::numeric_limits<double>::infinity());
        const double h_near = heightAtDepth(p, fb / (d + config.disparity_sigma_px));
        certain = std::min(h_far, h_near) > config.obstacle_height_m;
      }
      if (!certain) {
        label[c] = 0;
        ++dropped;
      }
    }
  }
  return dropped;
}

CertainLabelsLearner::CertainLabelsLearner(std::unique_ptr<AppearanceLearner> learner, const LabelCertaintyConfig& config)
    : RelabellingLearner(std::move(learner)), config_(config) {}

void CertainLabelsLearner::relabel(AppearanceFrame& frame) const {
  if (!frame.label_cost.empty()) frame.label_cost = frame.label_cost.clone();  // the rule edits it in place
  dropUncertainObstacleLabels(frame, config_);
}

}  // namespace farsight::appearance
