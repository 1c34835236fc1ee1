#include "tools/farsight/stereo_truth_score.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "services/appearance/core/appearance_learner.hpp"
#include "services/appearance/core/near_range_labeler.hpp"

namespace farsight::cli {

namespace {

double share(std::int64_t part, std::int64_t whole) {
  return whole > 0 ? static_cast<double>(part) / static_cast<double>(whole) : -1.0;
}

// The value below which `fraction` of the histogram's mass lies (bin centre).
double histogramQuantile(const std::vector<std::int64_t>& h, double fraction, double first_centre, double bin) {
  std::int64_t total = 0;
  for (const std::int64_t n : h) total += n;
  if (total == 0) return std::numeric_limits<double>::quiet_NaN();
  const auto target = static_cast<std::int64_t>(std::ceil(fraction * static_cast<double>(total)));
  std::int64_t seen = 0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    seen += h[i];
    if (seen >= std::max<std::int64_t>(target, 1)) return first_centre + bin * static_cast<double>(i);
  }
  return first_centre + bin * static_cast<double>(h.size() - 1);
}

}  // namespace

double StereoTruthScore::Band::density() const { return share(pointed_px, truth_px); }
double StereoTruthScore::Band::rangeBad10() const { return share(range_bad10_px, pointed_px); }
double StereoTruthScore::Band::falseObstacle() const { return share(ground_false_obstacle_px, ground_labelled_px); }
double StereoTruthScore::Band::missedObstacle() const { return share(obstacle_missed_px, obstacle_labelled_px); }

double StereoTruthScore::Band::medianErrorPx() const {
  return histogramQuantile(error_histogram, 0.5, -kMaxErrorPx + 0.5 * kBinPx, kBinPx);
}

double StereoTruthScore::Band::medianAbsErrorPx() const {
  // Fold the signed histogram onto |error|: bins i and kBins-1-i are mirror images.
  std::vector<std::int64_t> folded(kBins / 2, 0);
  for (int i = 0; i < kBins; ++i) folded[static_cast<std::size_t>(i < kBins / 2 ? kBins / 2 - 1 - i : i - kBins / 2)] += error_histogram[static_cast<std::size_t>(i)];
  return histogramQuantile(folded, 0.5, 0.5 * kBinPx, kBinPx);
}

StereoTruthScore::StereoTruthScore(std::vector<appearance::RangeBand> bands, double fb_px_m) : fb_px_m_(fb_px_m) {
  for (const appearance::RangeBand& b : bands) bands_.push_back(Band{.band = b});
}

Status StereoTruthScore::add(const cv::Mat& points_camera, const cv::Mat& label_cost, const cv::Mat& truth,
                             const cv::Mat& truth_depth_m) {
  if (points_camera.type() != CV_32FC3) return makeError("stereo score: points must be CV_32FC3");
  if (truth.type() != CV_8UC1 || truth.size() != points_camera.size()) {
    return makeError("stereo score: truth classes must be CV_8U of the points' size");
  }
  if (truth_depth_m.type() != CV_32FC1 || truth_depth_m.size() != points_camera.size()) {
    return makeError("stereo score: truth depth must be CV_32F of the points' size");
  }
  const bool labels = !label_cost.empty();
  if (labels && (label_cost.type() != CV_8UC1 || label_cost.size() != points_camera.size())) {
    return makeError("stereo score: labels must be CV_8U of the points' size");
  }
  using appearance::HeightClass;
  for (int r = 0; r < truth.rows; ++r) {
    const auto* pt = points_camera.ptr<cv::Vec3f>(r);
    const auto* cls = truth.ptr<std::uint8_t>(r);
    const auto* depth = truth_depth_m.ptr<float>(r);
    const std::uint8_t* label = labels ? label_cost.ptr<std::uint8_t>(r) : nullptr;
    for (int c = 0; c < truth.cols; ++c) {
      const auto truth_class = static_cast<HeightClass>(cls[c]);
      const double z_true = depth[c];
      if (truth_class == HeightClass::kNone || !(z_true > 0.0)) continue;
      const auto band = std::find_if(bands_.begin(), bands_.end(),
                                     [&](const Band& b) { return z_true >= b.band.min_m && z_true < b.band.max_m; });
      if (band == bands_.end()) continue;
      ++band->truth_px;
      const double z = pt[c][2];
      if (std::isfinite(z) && z > 0.0) {
        ++band->pointed_px;
        if (std::abs(z - z_true) > 0.1 * z_true) ++band->range_bad10_px;
        const double error_px = fb_px_m_ / z - fb_px_m_ / z_true;
        const int bin = std::clamp(static_cast<int>(std::floor((error_px + kMaxErrorPx) / kBinPx)), 0, kBins - 1);
        ++band->error_histogram[static_cast<std::size_t>(bin)];
      }
      if (label == nullptr || label[c] == 0) continue;
      const bool says_obstacle = label[c] >= appearance::kTraversableBelow;
      if (truth_class == HeightClass::kTraversable) {
        ++band->ground_labelled_px;
        band->ground_false_obstacle_px += says_obstacle ? 1 : 0;
      } else {
        ++band->obstacle_labelled_px;
        band->obstacle_missed_px += says_obstacle ? 0 : 1;
      }
    }
  }
  return okStatus();
}

std::string stereoTruthKeyValues(const std::vector<StereoTruthScore::Band>& bands) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  for (const StereoTruthScore::Band& b : bands) {
    out.precision(3);
    out << "band=" << b.band.name() << " truth_px=" << b.truth_px << " density=" << b.density()
        << " disparity_bias_px=" << b.medianErrorPx() << " disparity_abs_median_px=" << b.medianAbsErrorPx()
        << " range_bad10=" << b.rangeBad10();
    out.precision(4);
    out << " ground_labels=" << b.ground_labelled_px << " false_obstacle=" << b.falseObstacle()
        << " obstacle_labels=" << b.obstacle_labelled_px << " missed_obstacle=" << b.missedObstacle() << "\n";
  }
  return out.str();
}

}  // namespace farsight::cli
