#include "services/appearance/core/appearance_pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

namespace farsight::appearance {
namespace {

using Clock = std::chrono::steady_clock;
double msBetween(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

}  // namespace

void AppearancePipelineConfig::read(const config::ConfigReader& c) {
  c.read("learner", learner);
  c.readInRange("near_range_m", near_range_m, 1.0, 100.0);
  c.read("lethal_from_geometry", lethal_from_geometry);
  c.readInRange("lethal_from_cost", lethal_from_cost, 0, 255);
  c.readInRange("max_near_false_alarm_pct", max_near_false_alarm_pct, 0.0, 100.0);
  c.readInRange("near_min_pixels", near_min_pixels, 1, 10'000'000);
  horizon_prior.read(c.section("horizon_prior"));
  placement.read(c.section("placement"));
  fusion.read(c.section("fusion"));
  if (Status s = placement.validate(); !s) c.fail("placement", s.error().message);
  if (Status s = fusion.validate(); !s) c.fail("fusion", s.error().message);
  if (Status s = horizon_prior.validate(); !s) c.fail("horizon_prior", s.error().message);
}

Status AppearancePipelineConfig::validate() const {
  if (learner.empty()) return makeError("learner: must name a learner");
  if (!(near_range_m >= 1.0 && near_range_m <= 100.0)) return makeError("near_range_m: must be in 1-100");
  if (lethal_from_cost < 0 || lethal_from_cost > 255) return makeError("lethal_from_cost: must be in 0-255");
  if (!(max_near_false_alarm_pct >= 0.0 && max_near_false_alarm_pct <= 100.0)) {
    return makeError("max_near_false_alarm_pct: must be in 0-100");
  }
  if (near_min_pixels < 1) return makeError("near_min_pixels: must be >= 1");
  if (Status s = placement.validate(); !s) return makeError("placement." + s.error().message);
  if (Status s = fusion.validate(); !s) return makeError("fusion." + s.error().message);
  if (Status s = horizon_prior.validate(); !s) return makeError("horizon_prior." + s.error().message);
  return okStatus();
}

Result<AppearancePipeline> AppearancePipeline::create(const AppearancePipelineConfig& config,
                                                      const config::ConfigReader& learner_section) {
  return create(config, learner_section, LearnerContext{config.near_range_m});
}

Result<AppearancePipeline> AppearancePipeline::create(const AppearancePipelineConfig& config,
                                                      const config::ConfigReader& learner_section,
                                                      const LearnerContext& context) {
  if (Status s = config.validate(); !s) return s.error();
  auto learner = makeAppearanceLearner(config.learner, learner_section, context);
  if (!learner) return makeError("learner: " + learner.error().message);
  return AppearancePipeline(config, std::move(*learner));
}

Result<AppearancePipeline> AppearancePipeline::create(const AppearancePipelineConfig& config,
                                                      std::unique_ptr<AppearanceLearner> learner) {
  if (Status s = config.validate(); !s) return s.error();
  if (!learner) return makeError("learner: none given");
  return AppearancePipeline(config, std::move(learner));
}

AppearancePipeline::AppearancePipeline(AppearancePipelineConfig config, std::unique_ptr<AppearanceLearner> learner)
    : config_(std::move(config)),
      learner_(std::move(learner)),
      fusion_(config_.fusion),
      lethal_threshold_(config_.lethal_from_cost) {}

Result<AppearanceResult> AppearancePipeline::process(const std::string& head, const AppearanceFrame& frame) {
  if (frame.image_bgr.empty() || frame.image_bgr.type() != CV_8UC3) return makeError("frame: the image must be CV_8UC3");
  if (!frame.label_cost.empty() && (frame.label_cost.size() != frame.image_bgr.size() || frame.label_cost.type() != CV_8U)) {
    return makeError("frame: label_cost must be CV_8U of the image's size");
  }
  AppearanceResult result;
  const auto t0 = Clock::now();
  learner_->learn(frame);  // step 1
  const auto t1 = Clock::now();
  result.learner_cost = learner_->predict(frame);  // step 2
  result.learn_ms = msBetween(t0, t1);
  result.predict_ms = msBetween(t1, Clock::now());
  result.cost_image = withHorizonPrior(frame, result.learner_cost, config_.horizon_prior);  // step 3

  auto trusted = farFieldTrusted(head, frame, result.learner_cost, result);  // step 4
  if (!trusted) return trusted.error();
  result.far_field_trusted = *trusted;
  if (*trusted) {
    auto cells = placeCells(frame, result.learner_cost);  // steps 5-7
    if (!cells) return cells.error();
    result.cells = std::move(*cells);
  }
  return result;
}

Result<bool> AppearancePipeline::farFieldTrusted(const std::string& head, const AppearanceFrame& frame,
                                                 const cv::Mat& cost, AppearanceResult& result) {
  // A frame without labels has no evidence against its far field.
  const cv::Mat labels = frame.label_cost.empty() ? cv::Mat::zeros(cost.size(), CV_8U) : frame.label_cost;
  auto near = scoreAgainstLabels(labels, cost);
  if (!near) return makeError("far-field check: " + near.error().message);
  result.near_check = *near;
  const double false_alarm_pct = 100.0 * near->traversableError();
  // Too few traversable labels (or none predicted): no evidence, publish.
  const bool withhold = near->traversable_predicted >= config_.near_min_pixels &&
                        false_alarm_pct > config_.max_near_false_alarm_pct;
  bool& was_withholding = withholding_[head];
  result.trust_changed = withhold != was_withholding;
  was_withholding = withhold;
  ++(withhold ? frames_withheld_ : frames_published_);
  return !withhold;
}

Result<std::vector<PlacedCell>> AppearancePipeline::placeCells(const AppearanceFrame& frame, const cv::Mat& cost) {
  auto placed = rasteriseCosts(frame, cost, config_.placement);
  if (!placed) return makeError("placement: " + placed.error().message);
  const std::vector<RasterCell> fused =
      fusion_.fuse(std::move(*placed), frame.T_odom_camera.translation().head<2>(), config_.placement.cell_size_m, frame.stamp_s);
  std::vector<PlacedCell> cells;
  cells.reserve(fused.size());
  for (const RasterCell& c : fused) {
    const bool lethal = lethal_threshold_ > 0.0 && c.cost >= lethal_threshold_;
    // Cost 255 is lethal on H's scale wherever it is read (the map does): a
    // cell not flagged lethal tops out at 254.
    const std::uint8_t published = lethal ? c.cost : std::min<std::uint8_t>(c.cost, grid::kCostLethal - 1);
    cells.push_back({c.index, published, lethal});
  }
  return cells;
}

bool AppearancePipeline::setLethalThreshold(double threshold) {
  if (!(threshold >= 1.0 && threshold <= 255.0)) return false;
  lethal_threshold_ = threshold;
  return true;
}

void AppearancePipeline::reset() {
  learner_->reset();
  fusion_ = CellFusion(config_.fusion);
  withholding_.clear();
  lethal_threshold_ = config_.lethal_from_cost;
  frames_withheld_ = frames_published_ = 0;
}

}  // namespace farsight::appearance
