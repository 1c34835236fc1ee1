// `farsight eval stereo` (one pair -> PFM disparity),
// `farsight eval stereo-middlebury` (accuracy of the stereo pipeline against
// plain SGBM on the Middlebury scenes in shared/data) and
// `farsight eval stereo-sim` (the pipeline on simulator frames against the
// world's truth, per band of depth, with the near-range labels built on it).

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "common/config/config_reader.hpp"
#include "services/stereo/core/middlebury_eval.hpp"
#include "services/stereo/core/pfm_io.hpp"
#include "services/stereo/core/stereo_config.hpp"
#include "services/sim/core/scenario.hpp"
#include "services/stereo/core/stereo_pipeline.hpp"
#include "tools/farsight/appearance_sim_frames.hpp"
#include "tools/farsight/cli_options.hpp"
#include "tools/farsight/commands.hpp"
#include "tools/farsight/stereo_truth_score.hpp"

namespace farsight::cli {

namespace {

void addPipelineOptions(CLI::App& cmd, ConfigOptions& options) {
  addConfigOptions(cmd, options, "stereo pipeline YAML (keys sgbm, lr_check, speckle, hole_fill, median)",
                   "median.method=none or --set preset=quality");
}

// The pipeline config: defaults, then the file with each --set laid over it,
// read as one document so that a preset (from either) applies before the
// other keys. Errors end the command (fail()).
stereo::StereoPipelineConfig buildConfig(const ConfigOptions& options) {
  config::ConfigReader reader = loadConfig(options);
  stereo::StereoPipelineConfig config;
  stereo::readPipelineConfig(reader, config);
  if (Status s = reader.finish(); !s) fail(s.error().message);
  return config;
}

}  // namespace

void addEvalStereoCommands(CLI::App& eval) {
  struct PairArgs {
    std::string left, right, calib, out;
    ConfigOptions pipeline;
  };
  auto pair = std::make_shared<PairArgs>();
  CLI::App* stereo_cmd = eval.add_subcommand("stereo", "disparity of one rectified pair, written as float PFM");
  stereo_cmd->add_option("--left", pair->left, "rectified left image")->required()->check(CLI::ExistingFile);
  stereo_cmd->add_option("--right", pair->right, "rectified right image")->required()->check(CLI::ExistingFile);
  stereo_cmd->add_option("--calib", pair->calib, "YAML: fx, fy, cx, cy, baseline [m], doffs, min/max_disparity")
      ->required()
      ->check(CLI::ExistingFile);
  stereo_cmd->add_option("--out", pair->out, "output PFM (left reference, inf = no disparity)")->required();
  addPipelineOptions(*stereo_cmd, pair->pipeline);
  stereo_cmd->callback([pair] {
    const stereo::StereoPipelineConfig config = buildConfig(pair->pipeline);
    auto calibration = stereo::loadCalibrationFile(pair->calib);
    if (!calibration) fail(calibration.error().message);
    const cv::Mat left = cv::imread(pair->left, cv::IMREAD_UNCHANGED);
    const cv::Mat right = cv::imread(pair->right, cv::IMREAD_UNCHANGED);
    if (left.empty()) fail("cannot decode " + pair->left);
    if (right.empty()) fail("cannot decode " + pair->right);
    auto pipeline = stereo::StereoPipeline::create(config);
    if (!pipeline) fail(pipeline.error().message);
    auto disparity = pipeline->compute(left, right, *calibration);
    if (!disparity) fail(disparity.error().message);
    if (auto st = stereo::writePfm(pair->out, disparity->disparity_px); !st) fail(st.error().message);
    std::cout << "out=" << pair->out << " width=" << left.cols << " height=" << left.rows
              << " time_ms=" << disparity->timings.total_ms << "\n";
  });

  struct MiddleburyArgs {
    std::string data_dir = stereo::defaultDataDir();
    ConfigOptions pipeline;
  };
  auto mb = std::make_shared<MiddleburyArgs>();
  CLI::App* mb_cmd =
      eval.add_subcommand("stereo-middlebury", "bad-1/2/4, error and density of the pipeline and plain SGBM");
  mb_cmd->add_option("--data", mb->data_dir, "data folder holding middlebury2003/ and middlebury2014/")
      ->capture_default_str();
  addPipelineOptions(*mb_cmd, mb->pipeline);
  mb_cmd->callback([mb] {
    const stereo::StereoPipelineConfig config = buildConfig(mb->pipeline);
    auto scenes = stereo::loadMiddleburyScenes(mb->data_dir);
    if (!scenes) fail(scenes.error().message);
    auto evaluation = stereo::evaluateMiddlebury(*scenes, config);
    if (!evaluation) fail(evaluation.error().message);
    stereo::printEvaluation(*evaluation, std::cout);
  });

  struct SimArgs {
    std::string scenario = "open_field";
    double seconds = 20.0;
    int width = 320;
    int height = 240;
    double rate_hz = 2.0;
    std::string bands = "0-4,4-8,8-12,12-16,16-25";
    ConfigOptions pipeline;
  };
  auto sa = std::make_shared<SimArgs>();
  CLI::App* sim_cmd = eval.add_subcommand(
      "stereo-sim", "stereo on simulator frames against the truth per depth band: density, disparity error, false obstacles");
  sim_cmd->add_option("--sim", sa->scenario, "scenario name or YAML")->capture_default_str();
  sim_cmd->add_option("--seconds", sa->seconds, "simulated seconds driven towards the goal")->capture_default_str();
  sim_cmd->add_option("--width", sa->width, "image width [px]")->capture_default_str()->check(CLI::Range(64, 4096));
  sim_cmd->add_option("--height", sa->height, "image height [px]")->capture_default_str()->check(CLI::Range(48, 4096));
  sim_cmd->add_option("--rate", sa->rate_hz, "frames per simulated second")->capture_default_str();
  sim_cmd->add_option("--bands", sa->bands, "bands of true depth MIN-MAX,... [m]")->capture_default_str();
  addPipelineOptions(*sim_cmd, sa->pipeline);
  sim_cmd->callback([sa] {
    const stereo::StereoPipelineConfig config = buildConfig(sa->pipeline);
    auto bands = appearance::parseBands(sa->bands);
    if (!bands) fail("--bands: " + bands.error().message);
    auto scenario = sim::loadScenarioByNameOrPath(sa->scenario);
    if (!scenario) fail(scenario.error().message);
    SimFrameSource::Options options;
    options.frames = SimFrameSource::Options::Frames::kMeasuredCloud;  // what farsight-geometry receives
    options.width = sa->width;
    options.height = sa->height;
    options.rate_hz = sa->rate_hz;
    options.disparity = config;
    auto frames = SimFrameSource::create(*scenario, options);
    if (!frames) fail(frames.error().message);
    std::unique_ptr<StereoTruthScore> score;
    const int count = std::max(1, static_cast<int>(std::lround(sa->seconds * sa->rate_hz)));
    for (int i = 0; i < count; ++i) {
      auto f = (*frames)->next();
      if (!f) fail(f.error().message);
      if (!score) score = std::make_unique<StereoTruthScore>(*bands, f->frame.camera.fx * f->frame.stereo_baseline_m);
      if (Status st = score->add(f->frame.points_camera, f->frame.label_cost, f->truth, f->truth_depth_m); !st) {
        fail(st.error().message);
      }
    }
    std::cout << "source=sim:" << scenario->name << " frames=" << count << " width=" << sa->width
              << " height=" << sa->height << "\n"
              << stereoTruthKeyValues(score->bands());
  });
}

}  // namespace farsight::cli
