#include "tools/farsight/appearance_run.hpp"

#include <algorithm>
#include <filesystem>
#include <iostream>

#include <opencv2/imgcodecs.hpp>

#include "services/appearance/core/appearance_service_config.hpp"
#include "services/appearance/core/combined_learner.hpp"
#include "services/appearance/core/frame_io.hpp"
#include "services/appearance/core/ground_fit.hpp"
#include "services/appearance/core/histogram_learner.hpp"
#include "services/appearance/core/near_range_labeler.hpp"
#include "services/appearance/core/superpixel_smoothing.hpp"
#include "tools/farsight/cli_options.hpp"

namespace farsight::cli {

namespace fs = std::filesystem;

appearance::AppearancePipelineConfig readPipelineConfig(const config::ConfigReader& config, double near_range_m) {
  appearance::AppearanceServiceConfig service;  // the whole service file, so its adapter keys are known too
  service.read(config);
  int health_period_ms = 0;  // the runtime's key every service file may carry
  config.section("runtime").read("health_period_ms", health_period_ms);
  appearance::AppearancePipelineConfig c = service.pipeline;
  if (near_range_m > 0.0) c.near_range_m = near_range_m;
  if (Status s = c.validate(); !s) fail(s.error().message);
  return c;
}

offline::NearRangeGeometryConfig readNearGeometryConfig(const config::ConfigReader& config, double near_range_m) {
  offline::NearRangeGeometryConfig c;
  c.near_range_m = near_range_m;
  const config::ConfigReader s = config.section("near-geometry");
  s.read("near_range_m", c.near_range_m);
  s.read("min_points_per_cell", c.min_points_per_cell);
  s.read("model_path", c.model_path);
  s.read("reference_focal_px", c.reference_focal_px);
  c.geometry.read(s.section("geometry"));
  return c;
}

offline::NearRangeGeometry makeNearGeometry(const offline::NearRangeGeometryConfig& config) {
  auto made = offline::NearRangeGeometry::create(config);
  if (!made) fail("near-geometry." + made.error().message);
  return std::move(*made);
}

std::vector<NamedPipeline> makePipelines(const std::vector<std::string>& labels, const config::ConfigReader& config,
                                         const appearance::AppearancePipelineConfig& pipeline,
                                         const appearance::LearnerContext& context, bool skip_unavailable) {
  std::vector<NamedPipeline> pipelines;
  for (const std::string& label : labels) {
    auto learner = appearance::makeAppearanceLearner(label.substr(0, label.find('@')), config.section(label), context);
    if (!learner && skip_unavailable) {
      std::cout << "learner=" << label << " skipped=\"" << learner.error().message << "\"\n";
      continue;
    }
    if (!learner) fail(label + ": " + learner.error().message);
    appearance::AppearancePipelineConfig named = pipeline;
    named.learner = label;
    auto made = appearance::AppearancePipeline::create(named, std::move(*learner));
    if (!made) fail(label + ": " + made.error().message);
    pipelines.push_back({label, std::move(*made)});
  }
  if (Status s = config.finish(); !s) fail(s.error().message);
  return pipelines;
}

bool learnsFromCells(const appearance::AppearanceLearner& learner) {
  const appearance::AppearanceLearner& kind = appearance::unsmoothed(learner);
  if (const auto* combined = dynamic_cast<const appearance::CombinedLearner*>(&kind)) {
    return std::any_of(combined->members().begin(), combined->members().end(),
                       [](const auto& m) { return learnsFromCells(*m); });
  }
  return dynamic_cast<const appearance::HistogramLearner*>(&kind) != nullptr;
}

appearance::AppearanceFrame loadDepthFrame(const std::string& image, const std::string& depth, const std::string& calib_path,
                                           double stamp_s, double near_range_m) {
  const cv::Mat bgr = cv::imread(image, cv::IMREAD_COLOR);
  if (bgr.empty()) fail(image + ": cannot read image");
  auto calib = appearance::loadCalibration(calib_path, bgr.cols, bgr.rows);  // ORFD's txt has no image size
  if (!calib) fail(calib.error().message);
  auto depth_m = appearance::readDepthPng(depth);
  if (!depth_m) fail(depth_m.error().message);
  auto frame = appearance::makeAppearanceFrame(bgr, *depth_m, *calib, stamp_s);
  if (!frame) fail(image + ": " + frame.error().message);
  appearance::GroundFitConfig fit;
  fit.max_depth_m = near_range_m;
  auto fitter = appearance::GroundPlaneFitter::create(fit);
  if (!fitter) fail("--near-range: " + fitter.error().message);
  fitter->fitIfMissing(*frame);
  return std::move(*frame);
}

void labelByHeight(appearance::AppearanceFrame& frame, double near_range_m) {
  appearance::NearRangeLabelerConfig label;
  label.near_range_m = near_range_m;
  auto labeler = appearance::NearRangeLabeler::create(label);
  if (!labeler) fail("--near-range: " + labeler.error().message);
  labeler->apply(frame);
}

double stampOf(const std::string& stem) {
  try {
    return std::stod(stem) * 1e-3;
  } catch (const std::exception&) {
    return 0.0;
  }
}

std::vector<std::string> sequenceDirs(const std::string& dataset) {
  if (appearance::listSequence(dataset).ok()) return {dataset};
  std::vector<std::string> dirs;
  std::error_code ec;
  for (const auto& item : fs::directory_iterator(dataset, ec)) {
    if (item.is_directory() && appearance::listSequence(item.path().string()).ok()) dirs.push_back(item.path().string());
  }
  if (ec) fail(dataset + ": " + ec.message());
  if (dirs.empty()) fail(dataset + ": no sequence folders (image_data/ + dense_depth/)");
  std::sort(dirs.begin(), dirs.end());
  return dirs;
}

}  // namespace farsight::cli
