#include "services/appearance/core/superpixel_smoothing.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc/slic.hpp>

namespace farsight::appearance {

Status SuperpixelSmoothingConfig::validate() const {
  if (!(size_fraction > 0.0 && size_fraction <= 0.5)) return makeError("size_fraction: must be in (0, 0.5]");
  if (!(ruler > 0.0)) return makeError("ruler: must be > 0");
  if (iterations < 1 || iterations > 50) return makeError("iterations: must be in [1, 50]");
  return okStatus();
}

void SuperpixelSmoothingConfig::read(const config::ConfigReader& section) {
  section.read("enabled", enabled);
  section.read("size_fraction", size_fraction);
  section.read("ruler", ruler);
  section.read("iterations", iterations);
}

int SuperpixelSmoothingConfig::regionSizePx(int image_width) const {
  return std::max(4, static_cast<int>(std::lround(size_fraction * image_width)));
}

cv::Mat smoothOverSuperpixels(const cv::Mat& image_bgr, const cv::Mat& cost, const SuperpixelSmoothingConfig& config) {
  if (image_bgr.empty() || image_bgr.type() != CV_8UC3 || cost.type() != CV_8UC1 || cost.size() != image_bgr.size()) return cost;
  // OpenCV's SLIC crashes on an image one pixel high or wide.
  if (image_bgr.rows < 2 || image_bgr.cols < 2 || cv::countNonZero(cost) == 0) return cost;

  // SLIC in CIE Lab, as Achanta et al.: its distance is perceptual there.
  cv::Mat lab;
  cv::cvtColor(image_bgr, lab, cv::COLOR_BGR2Lab);
  const auto slic = cv::ximgproc::createSuperpixelSLIC(lab, cv::ximgproc::SLIC, config.regionSizePx(image_bgr.cols),
                                                       static_cast<float>(config.ruler));
  slic->iterate(config.iterations);
  slic->enforceLabelConnectivity();
  cv::Mat labels;  // CV_32SC1
  slic->getLabels(labels);
  const int regions = slic->getNumberOfSuperpixels();

  std::vector<std::uint32_t> sum(static_cast<std::size_t>(regions), 0), count(static_cast<std::size_t>(regions), 0);
  for (int r = 0; r < cost.rows; ++r) {
    const auto* k = cost.ptr<std::uint8_t>(r);
    const auto* l = labels.ptr<int>(r);
    for (int c = 0; c < cost.cols; ++c) {
      if (k[c] == kNoPrediction || l[c] < 0 || l[c] >= regions) continue;
      sum[static_cast<std::size_t>(l[c])] += k[c];
      ++count[static_cast<std::size_t>(l[c])];
    }
  }
  cv::Mat out(cost.size(), CV_8UC1, cv::Scalar(kNoPrediction));
  for (int r = 0; r < out.rows; ++r) {
    auto* o = out.ptr<std::uint8_t>(r);
    const auto* l = labels.ptr<int>(r);
    const auto* k = cost.ptr<std::uint8_t>(r);
    for (int c = 0; c < out.cols; ++c) {
      if (l[c] < 0 || l[c] >= regions) {
        o[c] = k[c];
        continue;
      }
      const auto i = static_cast<std::size_t>(l[c]);
      if (count[i] == 0) continue;
      // Rounded mean, never 0 (0 is "no prediction").
      o[c] = static_cast<std::uint8_t>(std::max<std::uint32_t>(1, (sum[i] + count[i] / 2) / count[i]));
    }
  }
  return out;
}

SuperpixelSmoothedLearner::SuperpixelSmoothedLearner(std::unique_ptr<AppearanceLearner> learner,
                                                     const SuperpixelSmoothingConfig& config)
    : learner_(std::move(learner)), config_(config) {}

cv::Mat SuperpixelSmoothedLearner::predict(const AppearanceFrame& frame) {
  return smoothOverSuperpixels(frame.image_bgr, learner_->predict(frame), config_);
}

const AppearanceLearner& unsmoothed(const AppearanceLearner& learner) {
  const auto* smoothed = dynamic_cast<const SuperpixelSmoothedLearner*>(&learner);
  return smoothed != nullptr ? smoothed->wrapped() : learner;
}

}  // namespace farsight::appearance
