#pragma once
// PixelScore: the live appearance service's per-pixel cost images
// (`appearance/<head>/cost_image`) against the simulator's truth, per band of
// depth, as `farsight eval appearance --sim` scores its frames offline.
// LayerScore scores the cells the map receives; the two side by side split
// the learner's error (pixels) from the placement's (cells) in the closed
// loop. Truth per pixel: pixelTruth() from the true pose at the image's
// stamp. Not thread safe.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "services/appearance/core/evaluation.hpp"
#include "services/sim/core/camera.hpp"
#include "services/sim/core/world.hpp"

namespace farsight::cli {

class PixelScore {
 public:
  // heads: the simulator's camera models, by head index; stride: every
  // stride-th pixel in u and v is scored (ray casting every pixel of every
  // frame would slow the harness down).
  PixelScore(const sim::World& world, std::vector<sim::CameraModel> heads, std::vector<appearance::RangeBand> bands,
             int stride);

  // The true pose of base_link at a stamp; the last 30 s are kept.
  void addTruthPose(double stamp_s, const Eigen::Isometry3d& T_map_base);
  // One cost image (CV_8U, 0 = no prediction) of a head at a stamp. Images
  // without a true pose at their stamp or of the wrong size are counted in
  // skipped() and not scored.
  void add(int head_index, double stamp_s, const cv::Mat& cost);

  const std::vector<appearance::BandStats>& bands() const { return score_.bands(); }
  int scored() const { return scored_; }
  int skipped() const { return skipped_; }

 private:
  const sim::World& world_;
  std::vector<sim::CameraModel> heads_;
  appearance::BandedScore score_;
  int stride_;
  std::map<double, Eigen::Isometry3d> truth_;
  int scored_ = 0, skipped_ = 0;
};

// key=value lines per band, summed over runs:
// <prefix>_balanced_error_pct_<from>_<to>=, _miss_pct_ (obstacle pixels called
// traversable), _false_alarm_pct_ (traversable pixels called not), _coverage_pct_,
// _labelled_; -1 where a class had no predicted pixel.
std::string pixelBandKeyValues(const std::string& prefix, const std::vector<appearance::BandStats>& bands);

}  // namespace farsight::cli
