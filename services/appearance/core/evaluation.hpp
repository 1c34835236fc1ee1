#pragma once
// Scoring per-pixel appearance predictions against per-pixel truth, per range
// band (issue #7 "Done when"):
//   - truth labels (HeightClass per pixel): from depth by the height rule
//     (obstacle = point > 0.3 m above the fitted ground, traversable = within
//     0.1 m, others ignored; classifyHeights) or from simulator ground truth;
//   - a prediction is "not traversable" when its cost >= kTraversableBelow;
//     kNoPrediction counts against coverage only, never as an error;
//   - balanced error = mean of the two classes' error rates over predicted
//     pixels (predicting one class everywhere scores 50 %);
//   - coverage = predicted labelled pixels / labelled pixels.
// Bands are half-open [min_m, max_m) of depth along the optical axis.
// Not thread safe (accumulates).

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "common/core/result.hpp"

namespace farsight::appearance {

struct RangeBand {
  double min_m = 0.0;
  double max_m = 0.0;
  std::string name() const;  // "20-30"
};

// "20-30,30-45" -> bands; errors name the bad item.
Result<std::vector<RangeBand>> parseBands(const std::string& text);

struct BandStats {
  RangeBand band;
  std::int64_t traversable = 0;        // labelled traversable pixels
  std::int64_t obstacle = 0;           // labelled obstacle pixels
  std::int64_t traversable_predicted = 0;
  std::int64_t obstacle_predicted = 0;
  std::int64_t traversable_wrong = 0;  // predicted not traversable
  std::int64_t obstacle_wrong = 0;     // predicted traversable

  // NaN when the class has no predicted pixels.
  double traversableError() const;
  double obstacleError() const;
  // Mean of the two error rates; NaN unless both classes have predictions.
  double balancedError() const;
  double coverage() const;  // NaN without labelled pixels
  void add(const BandStats& other);
};

class BandedScore {
 public:
  explicit BandedScore(std::vector<RangeBand> bands);

  // truth: CV_8U HeightClass; depth_m: CV_32F depth of the truth [m];
  // predicted: CV_8U cost (0 = none). All the same size; errors say which differs.
  Status add(const cv::Mat& truth, const cv::Mat& depth_m, const cv::Mat& predicted);

  const std::vector<BandStats>& bands() const { return stats_; }
  // The union of the bands within [min_m, max_m] (e.g. 20-45 from 20-30 and 30-45).
  BandStats combined(double min_m, double max_m) const;

 private:
  std::vector<BandStats> stats_;
};

// How a frame's predictions agree with the frame's own near-range labels,
// the only truth a robot has online. label_cost: CV_8U, the H cost of the
// pixel's geometry cell, 0 = unlabelled (not traversable from
// kTraversableBelow, as predictions); predicted: CV_8U, 0 = none. The
// counts go into a BandStats whose band is unset. Errors: a type or size
// that differs.
Result<BandStats> scoreAgainstLabels(const cv::Mat& label_cost, const cv::Mat& predicted);

// Mean absolute difference of predicted costs from reference costs (H
// Table II: "mean absolute difference from baseline cost", the baseline
// being the geometry MLP's cost of the pixel's cell).
struct CostDifference {
  std::int64_t samples = 0;  // pixels compared
  double sum_abs = 0.0;      // sum of |predicted - reference| (H cost units)
  double sum_signed = 0.0;   // sum of predicted - reference
  double mean() const;       // NaN without samples
  double bias() const;       // mean signed difference; NaN without samples
};

// Adds |predicted - reference| over the pixels where mask != 0 (an empty
// mask: every pixel), reference != 0 and predicted != kNoPrediction. All
// CV_8U of one size; errors say which is not.
Status addCostDifference(const cv::Mat& reference, const cv::Mat& predicted, const cv::Mat& mask, CostDifference& out);

// One key=value line per band:
// "<prefix> band=20-30 balanced_error=0.1234 coverage=0.9876 traversable_error=..
//  obstacle_error=.. labelled=.. obstacle_share=.."
void printBandStats(std::ostream& out, const std::string& prefix, const BandStats& stats);

}  // namespace farsight::appearance
