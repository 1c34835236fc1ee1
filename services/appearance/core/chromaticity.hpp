#pragma once
// The J learners' appearance feature and the pieces both share: per-pixel
// intensity-normalised colour (r, g) = (R, G) / (R + G + B) (J §4: "the
// average R, G, B colour ... normalized to sum to unity, leaving two degrees
// of freedom"), labelled-sample collection, and a look-up table over (r, g)
// that turns a fitted model into a per-pixel cost in one read per pixel
// (J §3 compiles its SVM into a LUT the same way). Not thread safe
// (ChromaLut holds its table; the functions are).

#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "services/appearance/core/appearance_learner.hpp"

namespace farsight::appearance {

using Chroma = Eigen::Vector2d;  // (r, g), each in [0, 1], r + g <= 1

struct ChromaOptions {
  // Box filter of this radius [px] on the image before normalising (0 = none):
  // a pixel's colour averaged over its neighbourhood, as J averages a cell's.
  int blur_radius_px = 0;
  // Pixels with R + G + B below this have no reliable chromaticity and get
  // none (NaN), hence no prediction. 0..765.
  int min_intensity_sum = 1;
};

// BGR CV_8UC3 -> CV_32FC2 (r, g), NaN where R + G + B < min_intensity_sum.
// Empty for an image that is not CV_8UC3.
cv::Mat chromaticityImage(const cv::Mat& bgr, const ChromaOptions& options);

struct LabelledSamples {
  std::vector<Chroma> chroma;
  std::vector<std::uint8_t> cost;  // label_cost of the pixel, 1-255
};

// Up to max_samples pixels with a label and a chromaticity, chosen uniformly
// (seeded by rng) when there are more.
LabelledSamples sampleLabelledPixels(const cv::Mat& chroma, const cv::Mat& label_cost, int max_samples,
                                     std::mt19937& rng);

// Root-mean-square distance of the samples from their mean (0 for one colour).
double chromaSpread(const std::vector<Chroma>& samples);

// Why learn() cannot use this frame ("" if it can): no image, labels of the
// wrong type or size, no ground plane (AppearanceLearner::learn contract).
std::string frameSkipReason(const AppearanceFrame& frame);

// Cost on H's scale from a signed margin (> 0: not traversable): 128..255
// for margin > 0, 1..127 otherwise, saturating smoothly at |margin| >> scale.
std::uint8_t costFromMargin(double margin, double scale);

class ChromaLut {
 public:
  static constexpr int kBins = 256;  // per axis over [0, 1]: 0.004, finer than any model spread (>= 0.01)

  // Fills the table with cost_of(bin centre) for every bin.
  void build(const std::function<std::uint8_t(const Chroma&)>& cost_of);
  // CV_8U cost per pixel of a chromaticityImage; kNoPrediction where the
  // chromaticity is NaN or the table is empty.
  cv::Mat apply(const cv::Mat& chroma) const;
  std::uint8_t lookup(const Chroma& c) const;
  bool empty() const { return table_.empty(); }
  void clear() { table_.clear(); }

 private:
  std::vector<std::uint8_t> table_;
};

}  // namespace farsight::appearance
