// `farsight predict appearance` (near-to-far learning on depth frames, the
// last frame's per-pixel cost as a PNG) and `farsight eval appearance`
// (every learner's balanced error and coverage per range band after online
// learning over an ORFD-style sequence or a simulator run; issue #7).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

// GCC 12 reports a false -Wnull-dereference inside CLI11's inlined string
// splitting (CLI/StringTools.hpp); it is not this file's code.
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <CLI/CLI.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <yaml-cpp/yaml.h>

#include "common/config/config_reader.hpp"
#include "services/appearance/core/evaluation.hpp"
#include "services/appearance/core/frame_io.hpp"
#include "services/appearance/core/ground_fit.hpp"
#include "services/appearance/core/learner_factory.hpp"
#include "services/appearance/core/near_range_labeler.hpp"
#include "services/sim/core/scenario.hpp"
#include "tools/farsight/appearance_sim_frames.hpp"
#include "tools/farsight/commands.hpp"

namespace farsight::cli {

namespace {

namespace fs = std::filesystem;
using appearance::AppearanceFrame;
using appearance::AppearanceLearner;

[[noreturn]] void fail(const std::string& message) {
  std::cerr << "error: " << message << "\n";
  throw CLI::RuntimeError(1);
}

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// Learner settings: a YAML file with one mapping per learner name, then each
// --set learner.key=value on top.
struct ConfigOptions {
  std::string path;
  std::vector<std::string> overrides;
};

void addConfigOptions(CLI::App& cmd, ConfigOptions& options) {
  cmd.add_option("--config", options.path, "YAML with a section per learner (j-kmeans: {...}, j-mog: {...})")
      ->check(CLI::ExistingFile);
  cmd.add_option("--set", options.overrides, "override one learner key, e.g. --set j-mog.components=3 --set j-kmeans.chroma.blur_radius_px=2")->expected(1, -1);
}

config::ConfigReader loadConfig(const ConfigOptions& options) {
  YAML::Node root(YAML::NodeType::Map);
  try {
    if (!options.path.empty()) root = YAML::LoadFile(options.path);
  } catch (const YAML::Exception& e) {
    fail("--config " + options.path + ": " + e.what());
  }
  for (const std::string& item : options.overrides) {
    const auto eq = item.find('=');
    const auto dot = item.find('.');
    if (eq == std::string::npos || dot == std::string::npos || dot > eq) fail("--set " + item + ": expected learner.key=value");
    // learner.section.key=value: walk (and create) the mappings along the dotted path.
    std::vector<std::string> path;
    std::stringstream keys(item.substr(0, eq));
    for (std::string key; std::getline(keys, key, '.');) path.push_back(key);
    std::vector<YAML::Node> nodes{root};
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      YAML::Node child = nodes.back()[path[i]];
      if (!child.IsMap()) child = YAML::Node(YAML::NodeType::Map);
      nodes.back()[path[i]] = child;
      nodes.push_back(child);
    }
    nodes.back()[path.back()] = YAML::Load(item.substr(eq + 1));
  }
  auto reader = config::ConfigReader::fromString(YAML::Dump(root), options.path.empty() ? "--set" : options.path);
  if (!reader) fail(reader.error().message);
  return std::move(*reader);
}

// A learner label is NAME or NAME@VARIANT: the learner NAME configured from
// the section named by the whole label, so one run can compare settings
// (--learner j-mog j-mog@wide --set j-mog@wide.regularisation=1e-4).
struct NamedLearner {
  std::string label;
  std::unique_ptr<AppearanceLearner> learner;
};

// skip_unavailable: a learner that cannot be built (e.g. n-cnn without its
// model file) is reported and left out instead of stopping the run.
std::vector<NamedLearner> makeLearners(const std::vector<std::string>& labels, const config::ConfigReader& config,
                                       bool skip_unavailable = false) {
  std::vector<NamedLearner> learners;
  for (const std::string& label : labels) {
    auto learner = appearance::makeAppearanceLearner(label.substr(0, label.find('@')), config.section(label));
    if (!learner && skip_unavailable) {
      std::cout << "learner=" << label << " skipped=\"" << learner.error().message << "\"\n";
      continue;
    }
    if (!learner) fail(label + ": " + learner.error().message);
    learners.push_back({label, std::move(*learner)});
  }
  if (Status s = config.finish(); !s) fail(s.error().message);
  return learners;
}

// ORFD names frames by their millisecond timestamp.
double stampOf(const std::string& stem) {
  try {
    return std::stod(stem) * 1e-3;
  } catch (const std::exception&) {
    return 0.0;
  }
}

// One file-based frame with its near-range labels: calibration (per-frame
// file if the sequence has one, else the given one), ground plane fitted from
// the near depth when the calibration has none.
AppearanceFrame loadLabelledFrame(const std::string& image, const std::string& depth, const std::string& calib_path,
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
  appearance::NearRangeLabelerConfig label;
  label.near_range_m = near_range_m;
  auto labeler = appearance::NearRangeLabeler::create(label);
  if (!labeler) fail("--near-range: " + labeler.error().message);
  labeler->apply(*frame);
  return std::move(*frame);
}

// Sequence folders under `dataset`: itself if it holds frames, else every
// sub-folder that does (ORFD: y0613_1242/), by name.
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

struct LearnerScore {
  std::string label;
  std::unique_ptr<AppearanceLearner> learner;
  appearance::BandedScore score;
  double learn_ms = 0.0, predict_ms = 0.0;
  int frames = 0;
};

// Frame images for inspection: <dir>/<index>_{image,labels,truth}.png and
// <index>_<learner>.png (labels and costs on H's scale, truth 1 = traversable, 2 = obstacle, scaled x100).
void dumpFrame(const std::string& dir, int index, const AppearanceFrame& frame, const cv::Mat& truth) {
  if (dir.empty()) return;
  const std::string base = (fs::path(dir) / std::to_string(index)).string();
  cv::imwrite(base + "_image.png", frame.image_bgr);
  cv::imwrite(base + "_labels.png", frame.label_cost);
  cv::imwrite(base + "_truth.png", truth * 100);
}

void learnAndScore(LearnerScore& s, const AppearanceFrame& frame, const cv::Mat& truth, const cv::Mat& truth_depth,
                   const std::string& dump_dir, int index) {
  const auto t0 = Clock::now();
  s.learner->learn(frame);
  const auto t1 = Clock::now();
  const cv::Mat predicted = s.learner->predict(frame);
  s.predict_ms += msSince(t1);
  s.learn_ms += std::chrono::duration<double, std::milli>(t1 - t0).count();
  ++s.frames;
  if (Status st = s.score.add(truth, truth_depth, predicted); !st) fail(s.label + ": " + st.error().message);
  if (!dump_dir.empty()) {
    cv::imwrite((fs::path(dump_dir) / (std::to_string(index) + "_" + s.label + ".png")).string(),
                predicted);
  }
}

void printScores(std::vector<LearnerScore>& scores, const std::string& source, double target_min_m, double target_max_m) {
  const LearnerScore* best = nullptr;
  double best_error = 2.0;
  for (LearnerScore& s : scores) {
    const std::string prefix = "source=" + source + " learner=" + s.label;
    for (const appearance::BandStats& b : s.score.bands()) appearance::printBandStats(std::cout, prefix, b);
    const appearance::BandStats target = s.score.combined(target_min_m, target_max_m);
    appearance::printBandStats(std::cout, prefix, target);
    std::cout << prefix << " frames=" << s.frames << " learn_ms_per_frame=" << s.learn_ms / std::max(s.frames, 1)
              << " predict_ms_per_frame=" << s.predict_ms / std::max(s.frames, 1) << "\n";
    const double e = target.balancedError();
    if (std::isfinite(e) && target.coverage() >= 0.8 && e < best_error) {
      best_error = e;
      best = &s;
    }
  }
  const std::string band = appearance::RangeBand{target_min_m, target_max_m}.name();
  if (best) {
    std::cout << "source=" << source << " best=" << best->label << " band=" << band
              << " balanced_error=" << best_error << " target_met=" << (best_error <= 0.15 ? "true" : "false") << "\n";
  } else {
    std::cout << "source=" << source << " best=none band=" << band << " target_met=false (no learner with coverage >= 0.8)\n";
  }
}

}  // namespace

void addAppearanceCommands(CLI::App& predict, CLI::App& eval) {
  // ---- farsight predict appearance -------------------------------------------------
  struct PredictArgs {
    std::string image, depth, calib, out, sequence, labels_out;
    std::string learner = "j-mog";
    double near_range_m = 12.0;
    ConfigOptions config;
  };
  auto p = std::make_shared<PredictArgs>();
  CLI::App* pc = predict.add_subcommand("appearance", "learn near-to-far from depth, write the last frame's cost PNG");
  pc->add_option("--image", p->image, "RGB image of the (last) frame")->required()->check(CLI::ExistingFile);
  pc->add_option("--depth", p->depth, "depth PNG: uint16, metres * 256, 0 = none")->required()->check(CLI::ExistingFile);
  pc->add_option("--calib", p->calib, "calibration: YAML (fx, fy, cx, cy, width, height[, ground_plane]) or ORFD txt")
      ->required()
      ->check(CLI::ExistingFile);
  pc->add_option("--near-range", p->near_range_m, "depth below this [m] acts as stereo range")->capture_default_str();
  pc->add_option("--out", p->out, "output PNG: uint8, 0 = no prediction, 1-255 H cost, >= 128 not traversable")->required();
  pc->add_option("--learner", p->learner, "learner name (" + [] {
    std::string s;
    for (const auto& n : appearance::appearanceLearnerNames()) s += (s.empty() ? "" : ", ") + n;
    return s;
  }() + ")")->capture_default_str();
  pc->add_option("--sequence", p->sequence, "learn over this folder's frames in order first (ORFD layout or <t>.png + <t>_depth.png)")
      ->check(CLI::ExistingDirectory);
  pc->add_option("--labels-out", p->labels_out, "also write the last frame's near-range labels (label_cost) as PNG");
  addConfigOptions(*pc, p->config);
  pc->callback([p] {
    if (!(p->near_range_m > 0.0)) fail("--near-range: must be > 0");
    auto learners = makeLearners({p->learner}, loadConfig(p->config));
    AppearanceLearner& learner = *learners.front().learner;
    int frames = 0;
    if (!p->sequence.empty()) {
      auto entries = appearance::listSequence(p->sequence);
      if (!entries) fail(entries.error().message);
      std::error_code ec;
      for (const auto& e : *entries) {
        if (fs::equivalent(e.image_path, p->image, ec)) continue;  // the last frame comes below
        learner.learn(loadLabelledFrame(e.image_path, e.depth_path, e.calib_path.empty() ? p->calib : e.calib_path,
                                        stampOf(e.stem), p->near_range_m));
        ++frames;
      }
    }
    const AppearanceFrame frame = loadLabelledFrame(p->image, p->depth, p->calib, 0.0, p->near_range_m);
    learner.learn(frame);
    const cv::Mat cost = learner.predict(frame);
    ++frames;
    if (!cv::imwrite(p->out, cost)) fail(p->out + ": cannot write");
    if (!p->labels_out.empty() && !cv::imwrite(p->labels_out, frame.label_cost)) fail(p->labels_out + ": cannot write");
    std::cout << "out=" << p->out << " learner=" << learner.name() << " frames=" << frames
              << " ground_plane=" << (frame.ground.valid ? "valid" : "none") << " ground_normal="
              << frame.ground.normal.x() << "," << frame.ground.normal.y() << "," << frame.ground.normal.z()
              << " camera_height_m=" << frame.ground.offset_m
              << " labelled_px=" << cv::countNonZero(frame.label_cost) << " predicted_px=" << cv::countNonZero(cost)
              << " not_traversable_px=" << cv::countNonZero(cost >= appearance::kTraversableBelow) << "\n";
  });

  // ---- farsight eval appearance ----------------------------------------------------
  struct EvalArgs {
    std::string dataset, sim, dump_dir;
    std::vector<std::string> learners;  // empty: every learner the build has
    double near_range_m = 0.0;  // 0: the source's default (ORFD 20 m, simulator 12 m)
    std::string bands;
    double seconds = 30.0, rate_hz = 2.0, speed_mps = 1.0;
    int width = 640, height = 480;
    ConfigOptions config;
  };
  auto a = std::make_shared<EvalArgs>();
  CLI::App* ec = eval.add_subcommand("appearance", "balanced error and coverage per range band of every appearance learner");
  auto* dataset_opt = ec->add_option("--dataset", a->dataset, "ORFD-style folder (e.g. ../shared/data/orfd)")
                          ->check(CLI::ExistingDirectory);
  ec->add_option("--sim", a->sim, "simulator scenario name or YAML, scored against ground truth")->excludes(dataset_opt);
  ec->add_option("--learner", a->learners, "learners to score, NAME or NAME@VARIANT (default: all)")->expected(1, -1);
  ec->add_option("--near-range", a->near_range_m, "near range [m] (default ORFD 20, simulator 12)");
  ec->add_option("--bands", a->bands, "range bands MIN-MAX,... [m] (default ORFD 20-30,30-45,45-70; sim 12-25,25-40,40-70)");
  ec->add_option("--seconds", a->seconds, "simulated run length [s]")->capture_default_str();
  ec->add_option("--rate", a->rate_hz, "simulator frames per second")->capture_default_str();
  ec->add_option("--speed", a->speed_mps, "simulated driving speed [m/s]")->capture_default_str();
  ec->add_option("--width", a->width, "simulator image width")->capture_default_str();
  ec->add_option("--height", a->height, "simulator image height")->capture_default_str();
  ec->add_option("--dump", a->dump_dir, "write every frame's image, labels, truth and predictions here (created)");
  addConfigOptions(*ec, a->config);
  ec->callback([a] {
    if (!a->dump_dir.empty()) {
      std::error_code mk;
      fs::create_directories(a->dump_dir, mk);
      if (mk) fail("--dump " + a->dump_dir + ": " + mk.message());
    }
    if (a->dataset.empty() == a->sim.empty()) fail("give one of --dataset or --sim");
    const bool sim = !a->sim.empty();
    const double near = a->near_range_m > 0.0 ? a->near_range_m : (sim ? 12.0 : 20.0);
    auto bands = appearance::parseBands(!a->bands.empty() ? a->bands : (sim ? "12-25,25-40,40-70" : "20-30,30-45,45-70"));
    if (!bands) fail(bands.error().message);
    // The target bands: 20-45 m on ORFD, 12-40 m in the simulator.
    const double target_min = sim ? 12.0 : 20.0, target_max = sim ? 40.0 : 45.0;

    const config::ConfigReader config = loadConfig(a->config);
    std::vector<LearnerScore> scores;
    // The near-range supervision itself against the truth (inside the near range only).
    appearance::BandedScore supervision({appearance::RangeBand{0.0, near}});
    const bool all = a->learners.empty();
    for (auto& [label, learner] : makeLearners(all ? appearance::appearanceLearnerNames() : a->learners, config, all)) {
      scores.push_back({label, std::move(learner), appearance::BandedScore(*bands)});
    }

    std::string source;
    if (sim) {
      auto scenario = sim::loadScenarioByNameOrPath(a->sim);
      if (!scenario) fail(scenario.error().message);
      source = "sim:" + scenario->name;
      SimFrameSource::Options options;
      options.width = a->width;
      options.height = a->height;
      options.rate_hz = a->rate_hz;
      options.speed_mps = a->speed_mps;
      options.near_range_m = near;
      auto frames = SimFrameSource::create(*scenario, options);
      if (!frames) fail(frames.error().message);
      const int count = std::max(1, static_cast<int>(std::lround(a->seconds * a->rate_hz)));
      for (int i = 0; i < count; ++i) {
        auto f = (*frames)->next();
        if (!f) fail(f.error().message);
        dumpFrame(a->dump_dir, i, f->frame, f->truth);
        if (Status st = supervision.add(f->truth, f->truth_depth_m, f->frame.label_cost); !st) fail(st.error().message);
        for (LearnerScore& s : scores) learnAndScore(s, f->frame, f->truth, f->truth_depth_m, a->dump_dir, i);
      }
    } else {
      source = "dataset:" + fs::path(a->dataset).lexically_normal().filename().string();
      if (source == "dataset:") source = "dataset:" + fs::path(a->dataset).lexically_normal().parent_path().filename().string();
      int index = 0;
      for (const std::string& dir : sequenceDirs(a->dataset)) {
        auto entries = appearance::listSequence(dir);
        if (!entries) fail(entries.error().message);
        for (auto& s : scores) s.learner->reset();  // each sequence is its own run
        for (const auto& e : *entries) {
          if (e.calib_path.empty()) fail(dir + ": frame " + e.stem + " has no calib/" + e.stem + ".txt");
          const AppearanceFrame frame = loadLabelledFrame(e.image_path, e.depth_path, e.calib_path, stampOf(e.stem), near);
          const cv::Mat truth = appearance::classifyHeights(frame.points_camera, frame.ground, appearance::HeightRule{},
                                                            0.0, std::numeric_limits<double>::infinity());
          cv::Mat depth;
          cv::extractChannel(frame.points_camera, depth, 2);
          dumpFrame(a->dump_dir, index, frame, truth);
          if (Status st = supervision.add(truth, depth, frame.label_cost); !st) fail(st.error().message);
          for (LearnerScore& s : scores) learnAndScore(s, frame, truth, depth, a->dump_dir, index);
          ++index;
        }
      }
    }
    std::cout << "source=" << source << " near_range_m=" << near << " learners=" << scores.size() << "\n";
    appearance::printBandStats(std::cout, "source=" + source + " supervision=near-range-labels", supervision.bands().front());
    printScores(scores, source, target_min, target_max);
  });
}

}  // namespace farsight::cli
