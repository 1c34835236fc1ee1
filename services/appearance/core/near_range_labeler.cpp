#include "services/appearance/core/near_range_labeler.hpp"

#include <cmath>

#include "common/grid/cost.hpp"

namespace farsight::appearance {

Status HeightRule::validate() const {
  if (!(ground_tolerance_m > 0.0)) return makeError("ground_tolerance_m: must be > 0");
  if (!(obstacle_height_m >= ground_tolerance_m)) return makeError("obstacle_height_m: must be >= ground_tolerance_m");
  return okStatus();
}

Status NearRangeLabelerConfig::validate() const {
  if (!(near_range_m > 0.0)) return makeError("near_range_m: must be > 0");
  return rule.validate();
}

void NearRangeLabelerConfig::read(const config::ConfigReader& section) {
  section.readInRange("near_range_m", near_range_m, 0.1, 100.0);
  section.readInRange("obstacle_height_m", rule.obstacle_height_m, 0.01, 10.0);
  section.readInRange("ground_tolerance_m", rule.ground_tolerance_m, 0.001, 10.0);
}

cv::Mat classifyHeights(const cv::Mat& points_camera, const CameraGroundPlane& ground, const HeightRule& rule,
                        double min_depth_m, double max_depth_m) {
  if (points_camera.empty()) return {};
  cv::Mat out(points_camera.size(), CV_8UC1, cv::Scalar(0));
  if (points_camera.type() != CV_32FC3 || !ground.valid) return out;
  for (int r = 0; r < points_camera.rows; ++r) {
    const auto* p = points_camera.ptr<cv::Vec3f>(r);
    auto* o = out.ptr<std::uint8_t>(r);
    for (int c = 0; c < points_camera.cols; ++c) {
      const double z = p[c][2];
      if (!(z >= min_depth_m && z < max_depth_m)) continue;  // also rejects NaN
      const double h = ground.heightOf(Eigen::Vector3d(p[c][0], p[c][1], z));
      o[c] = static_cast<std::uint8_t>(rule.classify(h));
    }
  }
  return out;
}

Result<NearRangeLabeler> NearRangeLabeler::create(const NearRangeLabelerConfig& config) {
  if (Status s = config.validate(); !s) return makeError("labels." + s.error().message);
  return NearRangeLabeler(config);
}

cv::Mat NearRangeLabeler::label(const AppearanceFrame& frame) const {
  const cv::Mat classes = classifyHeights(frame.points_camera, frame.ground, config_.rule, 0.0, config_.near_range_m);
  if (classes.empty()) return cv::Mat(frame.image_bgr.size(), CV_8UC1, cv::Scalar(0));
  cv::Mat cost(classes.size(), CV_8UC1, cv::Scalar(0));
  for (int r = 0; r < classes.rows; ++r) {
    const auto* k = classes.ptr<std::uint8_t>(r);
    auto* o = cost.ptr<std::uint8_t>(r);
    for (int c = 0; c < classes.cols; ++c) {
      const auto cls = static_cast<HeightClass>(k[c]);
      if (cls == HeightClass::kObstacle) o[c] = grid::kCostLethal;
      if (cls == HeightClass::kTraversable) o[c] = grid::kCostLow;
    }
  }
  return cost;
}

int NearRangeLabeler::apply(AppearanceFrame& frame) const {
  frame.label_cost = label(frame);
  return frame.label_cost.empty() ? 0 : cv::countNonZero(frame.label_cost);
}

StereoLabelsLearner::StereoLabelsLearner(std::unique_ptr<AppearanceLearner> learner, NearRangeLabeler labeler)
    : RelabellingLearner(std::move(learner)), labeler_(labeler) {}

}  // namespace farsight::appearance
