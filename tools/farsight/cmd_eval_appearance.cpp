// `farsight eval appearance`: every appearance learner's balanced error and
// coverage per range band after online learning over an ORFD-style sequence
// or a simulator run. Each learner runs in its own AppearancePipeline, the
// code farsight-appearance runs: the cost image scored is the one the
// service publishes (with the horizon prior), and the cells scored are the
// ones it places (after its far-field trust check, fusion and lethal flag).
// The frames' near-range cells come from the geometry core in-process
// (NearRangeGeometry), as farsight-geometry would give them.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "services/appearance/core/frame_io.hpp"
#include "services/appearance/core/histogram_learner.hpp"
#include "services/appearance/core/near_range_labeler.hpp"
#include "services/appearance/core/superpixel_smoothing.hpp"
#include "services/sim/core/scenario.hpp"
#include "tools/farsight/appearance_report.hpp"
#include "tools/farsight/appearance_run.hpp"
#include "tools/farsight/appearance_sim_frames.hpp"
#include "tools/farsight/cli_options.hpp"
#include "tools/farsight/commands.hpp"

namespace farsight::cli {
namespace {

namespace fs = std::filesystem;
using appearance::AppearanceFrame;

struct EvalArgs {
  std::string dataset, sim, dump_dir;
  std::vector<std::string> learners;  // empty: every learner the build has
  double near_range_m = 0.0;          // 0: the source's default (ORFD 20 m, simulator 12 m)
  std::string bands;
  double seconds = 30.0, rate_hz = 2.0, speed_mps = 1.0;
  int width = 640, height = 480, head = 0;
  std::string labels = "service";
  bool compare_h = false, timeline = false, place_truth = false;
  TimelineOptions timeline_options;
  ConfigOptions config;
};

// One run of the command: the learners' pipelines, the near-range geometry,
// the supervision's own scores, and what is printed at the end.
class AppearanceEvaluation {
 public:
  explicit AppearanceEvaluation(const EvalArgs& a) : a_(a) {}
  void run();

 private:
  void setUp(const std::vector<appearance::RangeBand>& bands);
  // One frame through every learner (frame: points, ground, the height rule's labels).
  void process(const AppearanceFrame& frame, const cv::Mat& truth, const cv::Mat& truth_depth, int index,
               const SimFrame* sim_frame);
  void runSim(const std::vector<appearance::RangeBand>& bands);
  void runDataset();
  void print() const;

  const EvalArgs& a_;
  bool sim_ = false;
  double near_ = 0.0, target_min_ = 0.0, target_max_ = 0.0;
  std::optional<config::ConfigReader> config_;
  appearance::AppearancePipelineConfig pipeline_config_;
  offline::NearRangeGeometryConfig geometry_config_;
  std::optional<offline::NearRangeGeometry> geometry_;
  std::vector<LearnerScore> scores_;
  // The near-range supervision itself against the truth (inside the near range only): the
  // height rule's labels and the cells' geometric costs (>= 128: not traversable).
  std::optional<appearance::BandedScore> supervision_, cell_supervision_;
  std::optional<HComparison> comparison_;
  std::optional<LearnerScore> truth_pixels_;  // --place-truth
  double cells_ms_ = 0.0;
  int cell_pixels_ = 0, frames_seen_ = 0;
  std::string source_;
};

void AppearanceEvaluation::setUp(const std::vector<appearance::RangeBand>& bands) {
  config_.emplace(loadConfig(a_.config));
  pipeline_config_ = readPipelineConfig(*config_, near_);
  geometry_config_ = readNearGeometryConfig(*config_, near_);
  supervision_.emplace(std::vector<appearance::RangeBand>{{0.0, near_}});
  cell_supervision_.emplace(std::vector<appearance::RangeBand>{{0.0, near_}});
  const bool all = a_.learners.empty() && !a_.compare_h;
  std::vector<std::string> labels = a_.learners;
  if (labels.empty()) labels = a_.compare_h ? std::vector<std::string>{"h", "h-direct"} : appearance::appearanceLearnerNames();
  // --labels geometry | truth: the N learners learn the labels this command makes (supervision: cells).
  const appearance::LearnerContext context{near_, a_.labels == "geometry" || a_.labels == "truth"};
  for (auto& [label, pipeline] : makePipelines(labels, *config_, pipeline_config_, context, all)) {
    LearnerScore& s = scores_.emplace_back(label, std::move(pipeline), appearance::BandedScore(bands));
    s.from_cells = a_.labels == "service" || a_.labels == "geometry" || learnsFromCells(s.pipeline->learner());
  }
  geometry_.emplace(makeNearGeometry(geometry_config_));
  if (a_.compare_h) {
    std::vector<LearnerScore*> h_learners;
    for (LearnerScore& s : scores_) {
      const auto& kind = appearance::unsmoothed(s.pipeline->learner());
      if (dynamic_cast<const appearance::HistogramLearner*>(&kind) != nullptr) h_learners.push_back(&s);
    }
    if (h_learners.empty()) fail("--compare-h: no h learner among --learner");
    comparison_.emplace(std::move(h_learners), geometry_config_.geometry.above_ground_m, geometry_->model());
  }
  if (a_.place_truth) {
    if (!sim_) fail("--place-truth needs --sim (the placed cells are scored against the simulator's world)");
    truth_pixels_.emplace("truth-pixels", std::nullopt, appearance::BandedScore(bands));
  }
}

void AppearanceEvaluation::process(const AppearanceFrame& frame, const cv::Mat& truth, const cv::Mat& truth_depth,
                                   int index, const SimFrame* sim_frame) {
  // --labels truth: the truth inside the near range replaces the height
  // rule's labels (a perfect supervisor: what is left is the learner's own error).
  AppearanceFrame labelled = frame;
  if (a_.labels == "truth") labelled.label_cost = truthCosts(truth, truth_depth < near_);
  dumpFrame(a_.dump_dir, index, labelled, truth);
  if (Status st = supervision_->add(truth, truth_depth, labelled.label_cost); !st) fail(st.error().message);
  // The frame as the service gets it: label_cost and cell_features from the near range's cells.
  AppearanceFrame cells_frame = frame;  // shares the image and points; apply() replaces label_cost and cell_features
  const auto t0 = std::chrono::steady_clock::now();
  cell_pixels_ += geometry_->apply(cells_frame).pixels;
  cells_ms_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (Status st = cell_supervision_->add(truth, truth_depth, cells_frame.label_cost); !st) fail(st.error().message);
  ++frames_seen_;
  if (comparison_) comparison_->add(cells_frame);
  if (truth_pixels_ && sim_frame) {
    const cv::Mat perfect = truthCosts(truth, cv::Mat(truth.size(), CV_8UC1, cv::Scalar(255)));
    scorePlaced(*truth_pixels_, frame, perfect, *sim_frame, pipeline_config_.placement);
  }
  const appearance::RangeBand target_band{target_min_, target_max_};
  for (LearnerScore& s : scores_) {
    auto result = s.pipeline->process("left", s.from_cells ? cells_frame : labelled);
    if (!result) fail(s.label + ": " + result.error().message);
    s.learn_ms += result->learn_ms;
    s.predict_ms += result->predict_ms;
    ++s.frames;
    if (Status st = s.score.add(truth, truth_depth, result->cost_image); !st) fail(s.label + ": " + st.error().message);
    if (!a_.dump_dir.empty()) {
      cv::imwrite((fs::path(a_.dump_dir) / (std::to_string(index) + "_" + s.label + ".png")).string(), result->cost_image);
    }
    if (sim_frame) scorePlaced(s, result->cells, *sim_frame, pipeline_config_.placement.cell_size_m);
    if (a_.timeline) {
      appearance::BandedScore one({target_band});
      if (Status st = one.add(truth, truth_depth, result->cost_image); !st) fail(st.error().message);
      s.timeline.emplace_back(frame.stamp_s, one.bands().front());
    }
  }
}

void AppearanceEvaluation::runSim(const std::vector<appearance::RangeBand>& bands) {
  auto scenario = sim::loadScenarioByNameOrPath(a_.sim);
  if (!scenario) fail(scenario.error().message);
  source_ = "sim:" + scenario->name;
  SimFrameSource::Options options;
  options.width = a_.width;
  options.height = a_.height;
  options.rate_hz = a_.rate_hz;
  options.speed_mps = a_.speed_mps;
  options.head = a_.head;
  options.near_range_m = near_;
  auto frames = SimFrameSource::create(*scenario, options);
  if (!frames) fail(frames.error().message);
  const auto score_placed = [&](LearnerScore& s) {
    for (const appearance::RangeBand& b : bands) s.placed.emplace_back((*frames)->world(), std::vector<double>{b.min_m, b.max_m});
    s.placed.emplace_back((*frames)->world(), std::vector<double>{target_min_, target_max_});
  };
  for (LearnerScore& s : scores_) score_placed(s);
  if (truth_pixels_) score_placed(*truth_pixels_);
  const int count = std::max(1, static_cast<int>(std::lround(a_.seconds * a_.rate_hz)));
  for (int i = 0; i < count; ++i) {
    auto f = (*frames)->next();
    if (!f) fail(f.error().message);
    process(f->frame, f->truth, f->truth_depth_m, i, &*f);
  }
}

void AppearanceEvaluation::runDataset() {
  source_ = "dataset:" + fs::path(a_.dataset).lexically_normal().filename().string();
  if (source_ == "dataset:") source_ = "dataset:" + fs::path(a_.dataset).lexically_normal().parent_path().filename().string();
  int index = 0;
  for (const std::string& dir : sequenceDirs(a_.dataset)) {
    auto entries = appearance::listSequence(dir);
    if (!entries) fail(entries.error().message);
    for (auto& s : scores_) s.pipeline->reset();  // each sequence is its own run
    for (const auto& e : *entries) {
      if (e.calib_path.empty()) fail(dir + ": frame " + e.stem + " has no calib/" + e.stem + ".txt");
      AppearanceFrame frame = loadDepthFrame(e.image_path, e.depth_path, e.calib_path, stampOf(e.stem), near_);
      labelByHeight(frame, near_);
      const cv::Mat truth = appearance::classifyHeights(frame.points_camera, frame.ground, appearance::HeightRule{}, 0.0,
                                                        std::numeric_limits<double>::infinity());
      cv::Mat depth;
      cv::extractChannel(frame.points_camera, depth, 2);
      process(frame, truth, depth, index, nullptr);
      ++index;
    }
  }
}

void AppearanceEvaluation::run() {
  if (!a_.dump_dir.empty()) {
    std::error_code mk;
    fs::create_directories(a_.dump_dir, mk);
    if (mk) fail("--dump " + a_.dump_dir + ": " + mk.message());
  }
  if (a_.dataset.empty() == a_.sim.empty()) fail("give one of --dataset or --sim");
  sim_ = !a_.sim.empty();
  if (a_.labels == "truth" && !sim_) fail("--labels truth needs --sim (a dataset has no truth beyond its depth)");
  near_ = a_.near_range_m > 0.0 ? a_.near_range_m : (sim_ ? 12.0 : 20.0);
  auto bands = appearance::parseBands(!a_.bands.empty() ? a_.bands : (sim_ ? "12-25,25-40,40-70" : "20-30,30-45,45-70"));
  if (!bands) fail(bands.error().message);
  // The target bands: 20-45 m on ORFD, 12-40 m in the simulator.
  target_min_ = sim_ ? 12.0 : 20.0;
  target_max_ = sim_ ? 40.0 : 45.0;
  setUp(*bands);
  if (sim_) runSim(*bands);
  else runDataset();
  print();
}

void AppearanceEvaluation::print() const {
  const appearance::HorizonPriorConfig& horizon_prior = pipeline_config_.horizon_prior;
  std::cout << "source=" << source_ << " near_range_m=" << near_ << " learners=" << scores_.size()
            << " labels=" << a_.labels << " horizon_prior=" << (horizon_prior.enabled ? "on" : "off")
            << " horizon_min_elevation_deg=" << horizon_prior.min_elevation_deg << "\n";
  appearance::printBandStats(std::cout, "source=" + source_ + " supervision=near-range-labels", supervision_->bands().front());
  appearance::printBandStats(std::cout, "source=" + source_ + " supervision=near-range-cells", cell_supervision_->bands().front());
  std::cout << "source=" << source_ << " near_geometry_range_m=" << geometry_config_.near_range_m
            << " cell_px_per_frame=" << cell_pixels_ / std::max(frames_seen_, 1)
            << " cells_ms_per_frame=" << cells_ms_ / std::max(frames_seen_, 1) << "\n";
  printScores(scores_, source_, target_min_, target_max_);
  for (const LearnerScore& s : scores_) {
    printPlaced(s, source_, a_.dump_dir);
    std::cout << "source=" << source_ << " learner=" << s.label << " frames_withheld=" << s.pipeline->framesWithheld()
              << " frames_published=" << s.pipeline->framesPublished() << "\n";
  }
  if (truth_pixels_) printPlaced(*truth_pixels_, source_, a_.dump_dir);
  if (comparison_) comparison_->print(source_);
  if (a_.timeline) printTimeline(scores_, source_, a_.timeline_options);
}

}  // namespace

void addEvalAppearanceCommand(CLI::App& eval) {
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
  ec->add_option("--head", a->head, "with --sim: the robot's stereo head whose left camera is scored (0: the left head, which looks right)")->capture_default_str();
  ec->add_option("--dump", a->dump_dir, "write every frame's image, labels, truth and predictions here (created)");
  ec->add_option("--labels", a->labels,
                 "the learners' supervision: service (as farsight-appearance: every learner's frame carries the "
                 "near range's cells, the N learners teach themselves the height rule on the points), height (the "
                 "learners other than h / h-direct learn the near-range height rule), geometry (every learner, the N "
                 "ones too, learns the cells' geometric cost) or truth (with --sim: the learners other than h / "
                 "h-direct learn the truth itself inside the near range)")
      ->check(CLI::IsMember({"service", "height", "geometry", "truth"}))
      ->capture_default_str();
  ec->add_flag("--compare-h", a->compare_h,
               "H Table II: mean absolute difference of h's and h-direct's cost (predicted before learning each "
               "frame) from the geometric cost of the near range's cells (default learners: h h-direct)");
  ec->add_flag("--place-truth", a->place_truth,
               "with --sim: also place the truth's own pixels (obstacle 255, traversable 25) as the service places "
               "costs (placed_band lines of learner=truth-pixels): the error the placement alone adds");
  ec->add_flag("--timeline", a->timeline, "per second: each learner's target-band balanced error, time to useful predictions");
  ec->add_option("--change-at", a->timeline_options.change_at_s,
                 "with --timeline: time [s from the run's start] of a change (e.g. the scenario's lighting) to measure recovery from");
  ec->add_option("--useful-error", a->timeline_options.useful_error,
                 "with --timeline: a frame is useful at or below this balanced error")
      ->capture_default_str();
  addConfigOptions(*ec, a->config,
                   "a farsight-appearance YAML: learner sections (j-kmeans: {...}, h+n-cnn: {...}), placement, "
                   "horizon_prior, fusion, ...; near-geometry: {...}",
                   "j-mog.components=3 --set horizon_prior.enabled=false");
  ec->callback([a] { AppearanceEvaluation(*a).run(); });
}

}  // namespace farsight::cli
