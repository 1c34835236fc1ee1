#pragma once
// `farsight eval appearance`'s scores and reports: per learner, the cost
// image against the truth per range band, the placed cells against the
// simulator's world, H Table II's comparison, the timeline around a change,
// and the key=value lines that print them.

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "common/learn/mlp_model.hpp"
#include "services/appearance/core/appearance_pipeline.hpp"
#include "services/appearance/core/evaluation.hpp"
#include "tools/farsight/appearance_sim_frames.hpp"
#include "tools/farsight/layer_score.hpp"

namespace farsight::cli {

// One learner's run: its pipeline (none for truth-pixels, the perfect
// per-pixel classifier of --place-truth) and what it scored.
struct LearnerScore {
  LearnerScore(std::string label_, std::optional<appearance::AppearancePipeline> pipeline_, appearance::BandedScore score_)
      : label(std::move(label_)), pipeline(std::move(pipeline_)), score(std::move(score_)) {}
  std::string label;
  std::optional<appearance::AppearancePipeline> pipeline;
  appearance::BandedScore score;  // the cost image (the service's published one) against the truth
  bool from_cells = false;        // learns from the near range's cells (--labels height, truth: the H learners)
  double learn_ms = 0.0, predict_ms = 0.0;
  int frames = 0;
  // --timeline: the target band of each frame, by stamp.
  std::vector<std::pair<double, appearance::BandStats>> timeline;
  // Simulator runs: the cells the pipeline placed, against the world's
  // truth; one per band, then the target band.
  std::vector<LayerScore> placed;
};

// Scores placed cells (odom) in the map frame without odometry drift, per band.
void scorePlaced(LearnerScore& s, const std::vector<appearance::PlacedCell>& cells, const SimFrame& sim_frame,
                 double cell_size_m);
// A cost image placed as the pipeline places (without trust check or
// fusion), then scored: --place-truth's perfect classifier.
void scorePlaced(LearnerScore& s, const appearance::AppearanceFrame& frame, const cv::Mat& cost, const SimFrame& sim_frame,
                 const appearance::PlacementConfig& placement);

// source=... learner=... placed_band=A-B balanced_error= miss= false_alarm= cells= (fractions, like the pixel
// lines); with --dump, <dir>/placed_<learner>.png: every placed cell's last verdict in the target band.
void printPlaced(const LearnerScore& s, const std::string& source, const std::string& dump_dir);

// Frame images for inspection: <dir>/<index>_{image,labels,truth}.png
// (labels on H's scale, truth 1 = traversable, 2 = obstacle, scaled x100).
void dumpFrame(const std::string& dir, int index, const appearance::AppearanceFrame& frame, const cv::Mat& truth);

// The truth's own pixels as costs on H's scale (obstacle 255, traversable 25,
// elsewhere no prediction), where `where` is non-zero.
cv::Mat truthCosts(const cv::Mat& truth, const cv::Mat& where);

// "h-direct" -> "h_direct" (key=value keys).
std::string keyOf(const std::string& label);

// H Table II: every H learner's cost for the frame, predicted before it
// learns the frame, against the geometric cost of the pixel's cell (the
// geometry MLP on the cell's measured features), over the pixels that have
// one and that every H learner predicts: all of them, and (as H: "we look
// strictly at points lying above the ground plane") those whose point is at
// least above_ground_m above the frame's plane.
//
// Why one wins: the same over pixels whose reference is < 128 and >= 128,
// with each learner's mean signed difference (bias), and the "mixture
// response": the MLP's cost of the mean feature vector of a colour whose
// pixels are a share w of clearly lethal cells (reference >= 200) and 1 - w
// of clearly low-cost ones (<= 40) - which is what "h" predicts for such a
// colour - beside what "h-direct" predicts for it (the mean of the costs).
class HComparison {
 public:
  HComparison(std::vector<LearnerScore*> learners, double above_ground_m, const learn::MlpModel& model);
  // cells_frame: label_cost = geometric cost (NearRangeGeometry::apply). Call before the learners learn it.
  void add(const appearance::AppearanceFrame& cells_frame);
  void print(const std::string& source) const;

 private:
  static constexpr std::uint8_t kLowCost = 40, kLethalCost = 200;
  struct Pure {
    Eigen::VectorXd features = Eigen::VectorXd::Zero(8);
    double cost = 0.0;
    std::int64_t count = 0;
    };
  std::vector<LearnerScore*> learners_;
  const learn::MlpModel& model_;
  double above_ground_m_;
  Pure low_, lethal_;
  std::vector<appearance::CostDifference> all_, above_, above_low_, above_high_;
  std::int64_t reference_all_ = 0, reference_above_ = 0;
  int frames_ = 0;
};

// Every learner's band lines, its target band, timings, and the best learner
// (coverage >= 0.8) against the 15 % target.
void printScores(const std::vector<LearnerScore>& scores, const std::string& source, double target_min_m,
                 double target_max_m);

struct TimelineOptions {
  double change_at_s = -1.0;   // < 0: no change to recover from
  double useful_error = 0.25;  // a frame's predictions are useful at or below this balanced error ...
  double useful_coverage = 0.5;  // ... with at least this coverage
  double before_s = 5.0;       // "before": the pooled error of this long before the change
  double window_s = 1.0;       // recovery is judged on the pooled error of this long from each frame
  double tolerance = 0.02;     // "within 2 points of before" (issue #7)
};

// --timeline: per second of the run, each learner's target-band balanced
// error and coverage (the frames of [k, k + 1) s pooled), then
//   time_to_useful_s: the first frame's time whose own error <= useful_error
//     at coverage >= useful_coverage (H: "a couple of seconds");
//   with a change at T: before_error (pooled over [T - before_s, T)),
//     peak_error (the worst second in [T, T + 5)), recovery_s: the first
//     frame time t >= T, minus T, from which the pooled error of [t, t +
//     window_s) is within `tolerance` of before_error (issue #7: within 5 s).
void printTimeline(const std::vector<LearnerScore>& scores, const std::string& source, const TimelineOptions& o);

}  // namespace farsight::cli
