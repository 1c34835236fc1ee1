// `farsight predict appearance`: frames through the appearance service's
// pipeline (AppearancePipeline) in order, the last frame's cost image as a
// PNG - the image farsight-appearance publishes for the same frames and
// config. Frames are either files of what the service received
// (--frame, StereoFrameInput: image, disparity, camera, pose, ground plane,
// geometry cells) or image + depth + calibration files, whose near-range
// cells come from the geometry core in-process (NearRangeGeometry), as
// farsight-geometry would give them.

#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "services/appearance/core/frame_assembly.hpp"
#include "services/appearance/core/frame_io.hpp"
#include "tools/farsight/appearance_run.hpp"
#include "tools/farsight/cli_options.hpp"
#include "tools/farsight/commands.hpp"

namespace farsight::cli {
namespace {

namespace fs = std::filesystem;
using appearance::AppearanceFrame;

struct PredictArgs {
  std::vector<std::string> frames;  // --frame files, in order
  std::string image, depth, calib, sequence, out, labels_out, learner;
  double near_range_m = 0.0;  // 0: the config's (the service's default 12 m)
  ConfigOptions config;
};

// The depth-file frames (--sequence first, then --image), labelled as the
// service's are: label_cost and cell_features from the near range's cells.
std::vector<AppearanceFrame> depthFrames(const PredictArgs& a, double near_range_m, offline::NearRangeGeometry& geometry) {
  std::vector<AppearanceFrame> frames;
  const auto labelled = [&](AppearanceFrame frame) {
    geometry.apply(frame);
    frames.push_back(std::move(frame));
  };
  if (!a.sequence.empty()) {
    auto entries = appearance::listSequence(a.sequence);
    if (!entries) fail(entries.error().message);
    std::error_code ec;
    for (const auto& e : *entries) {
      if (fs::equivalent(e.image_path, a.image, ec)) continue;  // the last frame comes below
      labelled(loadDepthFrame(e.image_path, e.depth_path, e.calib_path.empty() ? a.calib : e.calib_path, stampOf(e.stem),
                              near_range_m));
    }
  }
  labelled(loadDepthFrame(a.image, a.depth, a.calib, frames.empty() ? 0.0 : frames.back().stamp_s + 1.0, near_range_m));
  return frames;
}

void predict(const PredictArgs& a) {
  if (a.frames.empty() == a.image.empty()) fail("give --frame FILE..., or --image with --depth and --calib");
  if (!a.image.empty() && (a.depth.empty() || a.calib.empty())) fail("--image needs --depth and --calib");
  if (a.near_range_m < 0.0) fail("--near-range: must be > 0");
  const config::ConfigReader config = loadConfig(a.config);
  appearance::AppearancePipelineConfig pipeline_config = readPipelineConfig(config, a.near_range_m);
  if (!a.learner.empty()) pipeline_config.learner = a.learner;
  const double near = pipeline_config.near_range_m;
  std::optional<offline::NearRangeGeometry> geometry;
  if (!a.image.empty()) geometry.emplace(makeNearGeometry(readNearGeometryConfig(config, near)));
  auto pipelines = makePipelines({pipeline_config.learner}, config, pipeline_config, appearance::LearnerContext{near});
  appearance::AppearancePipeline& pipeline = pipelines.front().pipeline;

  std::vector<AppearanceFrame> frames;
  if (geometry) {
    frames = depthFrames(a, near, *geometry);
  } else {
    for (const std::string& path : a.frames) {
      auto input = appearance::loadStereoFrameInput(path);
      if (!input) fail(input.error().message);
      auto frame = appearance::assembleStereoFrame(*input, near);
      if (!frame) fail(path + ": " + frame.error().message);
      frames.push_back(std::move(*frame));
    }
  }
  std::optional<appearance::AppearanceResult> last;
  for (const AppearanceFrame& frame : frames) {
    auto result = pipeline.process("left", frame);
    if (!result) fail(result.error().message);
    last = std::move(*result);
  }
  const AppearanceFrame& frame = frames.back();
  if (!cv::imwrite(a.out, last->cost_image)) fail(a.out + ": cannot write");
  if (!a.labels_out.empty() && !cv::imwrite(a.labels_out, frame.label_cost)) fail(a.labels_out + ": cannot write");
  std::cout << "out=" << a.out << " learner=" << pipeline.learner().name() << " frames=" << frames.size()
            << " ground_plane=" << (frame.ground.valid ? "valid" : "none") << " ground_normal=" << frame.ground.normal.x()
            << "," << frame.ground.normal.y() << "," << frame.ground.normal.z() << " camera_height_m=" << frame.ground.offset_m
            << " labelled_px=" << cv::countNonZero(frame.label_cost) << " predicted_px=" << cv::countNonZero(last->cost_image)
            << " not_traversable_px=" << cv::countNonZero(last->cost_image >= appearance::kTraversableBelow)
            << " far_field_trusted=" << (last->far_field_trusted ? "true" : "false") << " cells=" << last->cells.size()
            << "\n";
}

}  // namespace

void addPredictAppearanceCommand(CLI::App& predict_group) {
  auto a = std::make_shared<PredictArgs>();
  CLI::App* pc = predict_group.add_subcommand(
      "appearance", "frames through the appearance service's pipeline; write the last frame's cost image (PNG)");
  pc->add_option("--frame", a->frames,
                 "frame files of what the service receives (image, disparity, camera, pose, ground plane, cells; "
                 ".yml/.yml.gz, saveStereoFrameInput), learnt in order")
      ->expected(1, -1)
      ->check(CLI::ExistingFile);
  pc->add_option("--image", a->image, "RGB image of the (last) depth frame")->check(CLI::ExistingFile);
  pc->add_option("--depth", a->depth, "depth PNG: uint16, metres * 256, 0 = none")->check(CLI::ExistingFile);
  pc->add_option("--calib", a->calib, "calibration: YAML (fx, fy, cx, cy, width, height[, ground_plane]) or ORFD txt")
      ->check(CLI::ExistingFile);
  pc->add_option("--sequence", a->sequence, "with --image: learn over this folder's frames in order first (ORFD layout or <t>.png + <t>_depth.png)")
      ->check(CLI::ExistingDirectory);
  pc->add_option("--near-range", a->near_range_m, "near range [m] (default: the config's near_range_m, 12)");
  pc->add_option("--learner", a->learner, "learner (default: the config's learner, h+n-cnn)");
  pc->add_option("--out", a->out, "output PNG: uint8, 0 = no prediction, 1-255 H cost, >= 128 not traversable")->required();
  pc->add_option("--labels-out", a->labels_out, "also write the last frame's near-range labels (label_cost) as PNG");
  addConfigOptions(*pc, a->config, "a farsight-appearance YAML (learner, its section, placement, horizon_prior, ...; "
                                   "near-geometry: {...} for depth frames)",
                   "horizon_prior.enabled=false");
  pc->callback([a] { predict(*a); });
}

}  // namespace farsight::cli
