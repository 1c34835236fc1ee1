#pragma once
// AppearancePipeline: farsight-appearance's whole per-frame path, with no
// middleware, so that the service, `farsight predict appearance` and
// `farsight eval appearance` run the same code (what the evaluation prints
// is what the service publishes). For each head's frame, in time order:
//
//   1. the learner learns the frame's near-range labels (H §II.B, J, N §3);
//   2. it predicts a cost for every pixel it can judge;
//   3. the cost image: the prediction with the horizon prior (every pixel
//      above the ground plane's horizon not traversable; horizon_prior.hpp);
//   4. the far-field trust check: the prediction against the frame's own
//      traversable near-range labels; a frame whose prediction calls too many
//      of them not traversable places nothing (the map keeps what it had);
//   5. placement of the learner's own costs into odom cells out to
//      placement.max_range_m (H §II.B, with shadow trimming; placement.hpp);
//   6. fusion of each cell's views (cell_fusion.hpp; off by default);
//   7. the lethal flag: a cell at or above the lethal threshold is lethal,
//      every other cell tops out at 254 (cost 255 reads lethal on H's scale).
//
// Frames come from assembleStereoFrame (frame_assembly.hpp) in the service,
// or from files and the simulator in the tools. One learner serves every
// head; the trust check's state is per head. Deterministic (the learners are
// seeded). Not thread safe: one caller at a time.

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "common/config/config_reader.hpp"
#include "common/core/result.hpp"
#include "common/grid/cell_index.hpp"
#include "common/grid/cost.hpp"
#include "services/appearance/core/appearance_learner.hpp"
#include "services/appearance/core/cell_fusion.hpp"
#include "services/appearance/core/evaluation.hpp"
#include "services/appearance/core/horizon_prior.hpp"
#include "services/appearance/core/learner_factory.hpp"
#include "services/appearance/core/placement.hpp"

namespace farsight::appearance {

// The pipeline's keys of the service's YAML (every key optional):
//   learner: h+n-cnn              h | h-direct | j-kmeans | j-mog | n-rbf | n-cnn, or names
//                                 joined by '+' (learner_factory.hpp); its own keys in the
//                                 section of its name (h+n-cnn: {combine: min, h: {...}, n-cnn: {...}})
//   near_range_m: 12              the cells label the points this close to the camera [m]; the
//                                 N learners' stereo labels end here too unless their section says
//   placement: {...}              PlacementConfig (max_range_m: 40, aggregate: max, ...)
//   fusion: {...}                 CellFusionConfig (enabled: false, ...)
//   horizon_prior: {...}          HorizonPriorConfig (enabled: true, min_elevation_deg: 1)
//   lethal_from_geometry: false   cells lethal at farsight-geometry's threshold (setLethalThreshold)
//   lethal_from_cost: 255         the threshold otherwise, and until geometry publishes one; 0: never
//   max_near_false_alarm_pct: 35  step 4's limit [%] (100: never withhold)
//   near_min_pixels: 1000         traversable near-range labels a frame needs for step 4
struct AppearancePipelineConfig {
  std::string learner{kDefaultAppearanceLearner};
  double near_range_m = 12.0;
  PlacementConfig placement;
  CellFusionConfig fusion;
  HorizonPriorConfig horizon_prior;
  // The map and a Nav2 planner only refuse to cross lethal cells: anything
  // cheaper is a price, and a thin wall of cost-230 cells is cheaper than a
  // detour. lethal_from_geometry applies H's rule: a predicted cost is lethal
  // at the geometry classifier's lethal threshold (which bumper hits lower),
  // as for the cells stereo sees. Off by default: on culdesac the far
  // field's false alarms then wall the robot in at the start (docs/decisions.md).
  bool lethal_from_geometry = false;
  int lethal_from_cost = grid::kCostLethal;
  // Step 4. A learner that cannot tell its own labelled surroundings apart -
  // untrained at the start, or poisoned by a colour that is both - calls the
  // whole image not traversable, and shadow trimming would place that as a
  // disk of high cost round the robot. Missed near obstacles do not count: a
  // few hundred pixels of a bale at the image's edge are missed in normal
  // running, and they do not wall the robot in.
  double max_near_false_alarm_pct = 35.0;
  int near_min_pixels = 1000;

  // The keys above (not the learner's own section); range and validation
  // errors are recorded in the reader, named by key.
  void read(const config::ConfigReader& reader);
  Status validate() const;  // names the bad field
};

// One placed cell as published: odom-aligned index at placement.cell_size_m.
struct PlacedCell {
  grid::CellIndex index;
  std::uint8_t cost = 0;  // 1-255; 255 only when lethal
  bool lethal = false;
};

struct AppearanceResult {
  cv::Mat learner_cost;  // CV_8U, the learner's own prediction (0 = none): what placement takes
  cv::Mat cost_image;    // CV_8U, what the service publishes: learner_cost with the horizon prior
  BandStats near_check;  // step 4: the prediction against the frame's own labels
  bool far_field_trusted = true;
  bool trust_changed = false;     // this head's trust differs from its previous frame's (for a log line)
  std::vector<PlacedCell> cells;  // steps 5-7, empty when not trusted
  double learn_ms = 0.0, predict_ms = 0.0;  // wall time of steps 1 and 2
};

class AppearancePipeline {
 public:
  // The learner built from config.learner and `learner_section` (the YAML
  // section of that name), with the N learners' stereo labels ending at
  // config.near_range_m unless `context` is given. Errors: an invalid config
  // or learner (named). Type errors and unknown keys are recorded in the
  // reader: call ConfigReader::finish() after.
  static Result<AppearancePipeline> create(const AppearancePipelineConfig& config,
                                           const config::ConfigReader& learner_section);
  static Result<AppearancePipeline> create(const AppearancePipelineConfig& config,
                                           const config::ConfigReader& learner_section, const LearnerContext& context);
  // With a learner built by the caller (`farsight eval appearance`'s NAME@VARIANT labels).
  static Result<AppearancePipeline> create(const AppearancePipelineConfig& config,
                                           std::unique_ptr<AppearanceLearner> learner);

  // Steps 1-7 for one head's frame. Errors: a frame whose Mats disagree in
  // size or type with its image (named); the pipeline's state is then as
  // before the call, but for what the learner learnt.
  Result<AppearanceResult> process(const std::string& head, const AppearanceFrame& frame);

  // Step 7's threshold (1-255, H's scale), e.g. farsight-geometry's lethal
  // threshold; returns false (and keeps the old one) outside 1-255.
  bool setLethalThreshold(double threshold);
  double lethalThreshold() const { return lethal_threshold_; }

  // Forgets what was learnt, fused and trusted (a new run).
  void reset();

  const AppearancePipelineConfig& config() const { return config_; }
  AppearanceLearner& learner() { return *learner_; }
  const AppearanceLearner& learner() const { return *learner_; }
  std::uint64_t framesWithheld() const { return frames_withheld_; }
  std::uint64_t framesPublished() const { return frames_published_; }

 private:
  AppearancePipeline(AppearancePipelineConfig config, std::unique_ptr<AppearanceLearner> learner);
  Result<bool> farFieldTrusted(const std::string& head, const AppearanceFrame& frame, const cv::Mat& cost,
                               AppearanceResult& result);
  Result<std::vector<PlacedCell>> placeCells(const AppearanceFrame& frame, const cv::Mat& cost);

  AppearancePipelineConfig config_;
  std::unique_ptr<AppearanceLearner> learner_;
  CellFusion fusion_;  // every head's cells, in one grid
  std::map<std::string, bool> withholding_;  // per head: its last frame was not trusted
  double lethal_threshold_ = grid::kCostLethal;
  std::uint64_t frames_withheld_ = 0, frames_published_ = 0;
};

}  // namespace farsight::appearance
