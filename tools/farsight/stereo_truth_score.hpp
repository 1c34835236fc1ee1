#pragma once
// StereoTruthScore: a simulated head's stereo points and near-range labels
// against the simulator's truth, per band of true depth (`farsight eval
// stereo-sim`). Everything the appearance learners are taught stands on
// stereo's range: a ground pixel placed nearer than it is rises above the
// ground plane and is labelled an obstacle. This says how often, and where.
//
// Per band of the truth's depth along the optical axis:
// - density: share of the truth's labelled pixels (ground or solid) with a
//   stereo point;
// - disparity error [px] of those points, signed (measured - true: > 0 is
//   nearer than the truth) as a median, and its median absolute value;
// - range_bad10: share of points more than 10 % off the true depth;
// - false_obstacle: share of the near-range labels on true ground that say
//   obstacle; missed_obstacle: share of labels on true obstacles that say
//   traversable.
// Not thread safe.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "services/appearance/core/evaluation.hpp"

namespace farsight::cli {

class StereoTruthScore {
 public:
  // Signed disparity errors are kept as a histogram of this resolution over
  // +-kMaxErrorPx (beyond: the end bins), so medians cost no memory per frame.
  static constexpr double kBinPx = 0.02;
  static constexpr double kMaxErrorPx = 20.0;
  static constexpr int kBins = static_cast<int>(2.0 * kMaxErrorPx / kBinPx);

  struct Band {
    appearance::RangeBand band;
    std::int64_t truth_px = 0;    // pixels the truth labels (ground or solid)
    std::int64_t pointed_px = 0;  // of which with a stereo point
    std::int64_t range_bad10_px = 0;
    std::int64_t ground_labelled_px = 0, ground_false_obstacle_px = 0;
    std::int64_t obstacle_labelled_px = 0, obstacle_missed_px = 0;
    std::vector<std::int64_t> error_histogram = std::vector<std::int64_t>(kBins, 0);

    double density() const;
    double rangeBad10() const;
    double falseObstacle() const;   // -1 without ground labels
    double missedObstacle() const;  // -1 without obstacle labels
    double medianErrorPx() const;     // signed; NaN without points
    double medianAbsErrorPx() const;  // NaN without points
  };

  // fb_px_m: focal length [px] x baseline [m], which turns depth into disparity.
  StereoTruthScore(std::vector<appearance::RangeBand> bands, double fb_px_m);

  // One frame. points_camera: CV_32FC3 stereo points in the optical frame
  // (NaN where none); label_cost: CV_8U near-range labels (0 none, >= 128
  // obstacle); truth: CV_8U appearance::HeightClass; truth_depth_m: CV_32F
  // (NaN where unlabelled). All of one size; an empty label_cost scores
  // points only. Error: a size or type that does not match, naming the image.
  Status add(const cv::Mat& points_camera, const cv::Mat& label_cost, const cv::Mat& truth, const cv::Mat& truth_depth_m);

  const std::vector<Band>& bands() const { return bands_; }

 private:
  std::vector<Band> bands_;
  double fb_px_m_;
};

// key=value lines, one per band: "band=4-8 truth_px=... density=0.93 disparity_bias_px=...
// disparity_abs_median_px=... range_bad10=... ground_labels=... false_obstacle=...
// obstacle_labels=... missed_obstacle=..." (-1 where a share has no pixels).
std::string stereoTruthKeyValues(const std::vector<StereoTruthScore::Band>& bands);

}  // namespace farsight::cli
